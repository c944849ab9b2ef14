"""Solid walls by dummy particles, Adami, Hu & Adams 2012 (J. Comput. Phys. 231, 7057).

For a wall particle w with fluid neighbours f:
    p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf,   rho_w = rho(p_w) (state equation),
    v_w~ = 2 v_w - sum_f v_f W_wf / sum_f W_wf   (no-slip; used by the viscous term only).
The continuity equation sees the prescribed wall velocity v_w; free-slip walls exert no viscous force.
"""
import taichi as ti

from .particles import FLUID, WALL


@ti.data_oriented
class AdamiWalls:
    def __init__(self, particles, grid, kernel, eos, gravity, no_slip: bool):
        self.p, self.grid, self.kernel, self.eos = particles, grid, kernel, eos
        self.gravity = gravity  # BodyForce or None
        self.has_gravity = gravity is not None
        self.no_slip = no_slip
        dim, dtype = particles.dim, particles.dtype
        self.v_dummy = ti.Vector.field(dim, dtype, particles.n) if no_slip else None
        self.Sums = ti.types.struct(w=dtype, pw=dtype, rw=ti.types.vector(dim, dtype), vw=ti.types.vector(dim, dtype))

    @ti.func
    def _gather(self, i, j, dr, r, acc: ti.template()):
        if self.p.kind[j] == FLUID:
            w = self.kernel.W(r)
            acc.w += w
            acc.pw += self.eos.pressure(self.p.rho[j]) * w
            acc.rw += self.p.rho[j] * w * dr
            if ti.static(self.no_slip):
                acc.vw += self.p.vel[j] * w

    @ti.kernel
    def extrapolate(self):
        for i in self.p.pos:
            if self.p.kind[i] == WALL:
                zero = self.p.pos[i] * 0.0
                acc = self.Sums(w=0.0, pw=0.0, rw=zero, vw=zero)
                self.grid.for_each_neighbor(i, self.p.pos, self._gather, acc)
                rho_w = self.eos.rho0
                v_w = self.p.vel[i]
                if acc.w > 0.0:
                    p_w = acc.pw
                    if ti.static(self.has_gravity):
                        p_w += self.gravity.value().dot(acc.rw)
                    rho_w = self.eos.density(p_w / acc.w)
                    v_w = 2.0 * self.p.vel[i] - acc.vw / acc.w
                self.p.rho[i] = rho_w
                if ti.static(self.no_slip):
                    self.v_dummy[i] = v_w

    @ti.func
    def viscous_velocity(self, j):
        """Velocity of wall particle j seen by the viscous term (no-slip only)."""
        return self.v_dummy[j]
