"""The symmetric pressure gradient (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, 543):

    a_i = -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij,

fluid and wall neighbours alike (a wall particle's p from walls.py). Momentum-conserving; with the continuity
form of the density it leaves an O(Mach^2) imbalance of the energy budget.
"""

import taichi as ti

from .base import Row, Term

ROW = Row("p_i / rho_i^2 + p_j / rho_j^2", "Monaghan 1992")


@ti.data_oriented
class Model(Term):
    def __init__(self, ctx):
        self.p, self.eos = ctx.particles, ctx.eos
        self.p_over_rho2 = ti.field(self.p.dtype, self.p.n)  # p / rho^2 of each particle, once per pass

    def accumulator(self) -> dict:
        return dict(p_over_rho2_i=self.p.dtype)

    @ti.func
    def factors(self, i, inv_rho):
        self.p_over_rho2[i] = self.eos.pressure(self.p.rho[i]) * inv_rho * inv_rho

    @ti.func
    def start(self, i, acc: ti.template()):
        acc.p_over_rho2_i = self.p_over_rho2[i]

    @ti.func
    def pair(self, i, j, dr, r, f, acc: ti.template()):
        grad = -dr * f
        pair = acc.p_over_rho2_i + self.p_over_rho2[j]
        acc.a -= self.p.mass[j] * pair * grad
