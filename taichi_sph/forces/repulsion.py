"""Short-range repulsion of fluid particles by wall particles, for where pressure cannot hold fluid off a wall
(thin jets and films at p ~ 0; ``walls.repulsion`` > 0). Pair potential per unit mass of the fluid particle
(Monaghan 1994's repulsive boundary force in a soft, compact form):
    phi(r) = K (1 - r / r0)^2 for r < r0 = dx, else 0;   K = strength c0^2,
    a_f = sum_w 2 K / r0 (1 - r / r0) r_fw / r.
Fluid at rest sits dx from the nearest wall particles (dx/2 from the surface), where phi = 0. The force is
conservative for fixed wall particles: E_wall = sum_f m_f sum_w phi(r_fw) enters the energy budget.
Stiffness 2 K / r0^2: omega dt = 2 C_cfl sqrt(2 strength) (h = 2 dx), far below 2 for strength < 1.
"""

import taichi as ti

from .base import Term


def make(ctx):
    if not ctx.physics.has("wall_repulsion"):
        return None
    return Model(ctx.cfg.walls.repulsion, ctx.cfg.fluid.c0, ctx.cfg.dx, ctx.particles, ctx.real)


@ti.data_oriented
class Model(Term):
    def __init__(self, strength: float, c0: float, dx: float, particles, real):
        self.K, self.r0, self.p = strength * c0**2, dx, particles
        self.real = real
        self.energy = ti.field(real, ())  # E_wall at the last force pass

    def accumulator(self) -> dict:
        return dict(phi=self.p.dtype)

    @property
    def readouts(self) -> dict:
        return {"wall_energy": self.energy}

    @ti.func
    def wall_pair(self, i, j, dr, r, f, acc: ti.template()):
        if r < self.r0:
            gap = 1.0 - r / self.r0
            acc.a += 2.0 * self.K / self.r0 * gap * dr / ti.max(r, 1e-6 * self.r0)
            acc.phi += self.K * gap**2

    @ti.func
    def reset(self):
        self.energy[None] = 0.0

    @ti.func
    def gather(self, i, acc: ti.template()):
        energy = ti.cast(self.p.mass[i] * acc.phi, self.real)
        if energy > 0.0:
            self.energy[None] += energy
