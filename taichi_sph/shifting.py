"""Particle shifting (Sun et al. 2017, J. Comput. Phys. 340, 439, the delta+-SPH shift; after Lind et al. 2012):

    dr_i = -CFL Ma (2h)^2 sum_j [1 + R (W_ij / W(dx))^n] grad_i W_ij V_j,   R = 0.2, n = 4,
    Ma = max |v| / c0, |dr_i| <= 0.25 dx,

applied after each step to fluid particles whose kernel support is full (sum_j V_j W_ij >= 0.95, so particles at
or near a free surface are not shifted: a simple free-surface guard). It moves particles towards uniform spacing,
which keeps the pressure and viscous operators accurate in long runs; the fields are not re-interpolated
(the shift is O(Ma h) per step)."""
import taichi as ti

from .particles import FLUID


@ti.data_oriented
class Shifting:
    def __init__(self, R: float, n: int, cfl: float, c0: float, dx: float, particles, grid, kernel):
        self.R, self.n, self.cfl, self.c0, self.dx = R, n, cfl, c0, dx
        self.p, self.grid, self.kernel = particles, grid, kernel
        self.w_dx = None  # W(dx), set once the kernel can be evaluated
        self.shift = ti.Vector.field(particles.dim, particles.dtype, particles.n)
        self.Sums = ti.types.struct(g=ti.types.vector(particles.dim, particles.dtype), w=particles.dtype)

    @ti.func
    def _terms(self, i, j, dr, r, acc: ti.template()):
        vol = self.p.mass[j] / self.p.rho[j]
        w = self.kernel.W(r)
        acc.g += (1.0 + self.R * (w / self.kernel.W(self.dx)) ** self.n) * self.kernel.grad(dr, r) * vol
        acc.w += w * vol

    @ti.func
    def _compute(self, scale):
        for i in self.p.pos:
            self.shift[i] = self.p.pos[i] * 0.0
            if self.p.kind[i] == FLUID:
                acc = self.Sums(g=self.p.pos[i] * 0.0, w=self.kernel.W(0.0) * self.p.mass[i] / self.p.rho[i])
                self.grid.for_each_neighbor(i, self.p.pos, self._terms, acc)
                if acc.w >= 0.95:
                    d = -scale * acc.g
                    length = d.norm()
                    if length > 0.25 * self.dx:
                        d *= 0.25 * self.dx / length
                    self.shift[i] = d

    @ti.func
    def _move(self):
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self.p.pos[i] = self.grid.wrap(self.p.pos[i] + self.shift[i])

    @ti.func
    def apply(self, max_speed):
        """Shift by the rule above (max_speed = 0: no shift); loops of the calling kernel."""
        self._compute(self.cfl * (max_speed / self.c0) * (2.0 * self.kernel.h) ** 2)
        self._move()
