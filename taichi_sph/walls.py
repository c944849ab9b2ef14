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

    @ti.func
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


@ti.data_oriented
class WallRepulsion:
    """Short-range repulsion of fluid particles by wall particles, for where pressure cannot hold fluid off a wall
    (thin jets and films at p ~ 0). Pair potential per unit mass of the fluid particle (Monaghan 1994's repulsive
    boundary force in a soft, compact form):
        phi(r) = K (1 - r / r0)^2 for r < r0 = dx, else 0;   K = strength c0^2,
        a_f = sum_w 2 K / r0 (1 - r / r0) r_fw / r.
    Fluid at rest sits dx from the nearest wall particles (dx/2 from the surface), where phi = 0. The force is
    conservative for fixed wall particles: E_wall = sum_f m_f sum_w phi(r_fw) enters the energy budget.
    Stiffness 2 K / r0^2: omega dt = 2 C_cfl sqrt(2 strength) (h = 2 dx), far below 2 for strength < 1.
    """

    def __init__(self, strength: float, c0: float, dx: float, sum_dtype):
        self.K, self.r0 = strength * c0**2, dx
        self.energy = ti.field(sum_dtype, ())  # E_wall at the last force pass

    @ti.func
    def pair(self, dr, r, acc: ti.template()):
        if r < self.r0:
            gap = 1.0 - r / self.r0
            acc.a += 2.0 * self.K / self.r0 * gap * dr / ti.max(r, 1e-6 * self.r0)
            acc.phi += self.K * gap**2


@ti.data_oriented
class WallCrossing:
    """Finds fluid particles inside wall material deeper than ``tolerance``.

    depth(x) = distance from x to the nearest surface of a solid (its box faces, and the hollow of a tank), taken
    per axis; faces on periodic axes do not count. Checked after every drift: a particle moves less than a wall's
    thickness in one step, so none can pass through unseen.
    """

    def __init__(self, particles, solids, periodic, tolerance: float):
        self.p = particles
        self.lo = tuple(tuple(map(float, s.lo)) for s in solids)
        self.hi = tuple(tuple(map(float, s.hi)) for s in solids)
        self.hollow = tuple(s.hollow_lo is not None for s in solids)
        self.hollow_lo = tuple(tuple(map(float, s.hollow_lo)) if s.hollow_lo else () for s in solids)
        self.hollow_hi = tuple(tuple(map(float, s.hollow_hi)) if s.hollow_hi else () for s in solids)
        self.periodic = tuple(periodic)
        self.tolerance = tolerance
        self.deepest = ti.field(particles.dtype, ())  # deepest penetration beyond the tolerance (> 0) seen, or 0
        self.found = ti.field(ti.i32, ())

    @ti.func
    def depth(self, x):
        deepest = -1.0
        for k in ti.static(range(len(self.lo))):
            lo, hi = ti.static(self.lo[k], self.hi[k])
            inside = True
            d = 1e30
            for a in ti.static(range(len(lo))):
                inside = inside and x[a] >= lo[a] and x[a] <= hi[a]
                if ti.static(not self.periodic[a]):
                    d = ti.min(d, x[a] - lo[a], hi[a] - x[a])
            if ti.static(self.hollow[k]):
                out = 0.0
                for a in ti.static(range(len(lo))):
                    out = ti.max(out, self.hollow_lo[k][a] - x[a], x[a] - self.hollow_hi[k][a])
                d = ti.min(d, out)
            if inside:
                deepest = ti.max(deepest, d)
        return deepest

    @ti.func
    def check(self, x):
        d = self.depth(x)
        if d > self.tolerance:
            ti.atomic_max(self.deepest[None], d)

    @ti.kernel
    def _locate(self):
        self.found[None] = -1
        for i in self.p.pos:
            if self.p.kind[i] == FLUID and self.depth(self.p.pos[i]) > self.tolerance:
                ti.atomic_max(self.found[None], i)

    def crossed(self):
        """None, or (particle inside a wall now or -1 when it has left again, deepest penetration seen)."""
        if self.deepest[None] <= 0.0:
            return None
        self._locate()
        return int(self.found[None]), float(self.deepest[None])
