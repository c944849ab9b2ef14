"""The conjugate pressure gradient (the delta-SPH pair, Antuono et al. 2010, Comput. Phys. Commun. 181, 532):

    a_i = -sum_j m_j (p_i + p_j) / (rho_i rho_j) grad_i W_ij,

the energy conjugate of the continuity form drho_i/dt = rho_i sum_j V_j v_ij . grad_i W_ij: the pressure work
equals minus the change of stored energy pair by pair, so the budget closes at the integrator's order.
"""

import taichi as ti

from .base import Row, Term

ROW = Row("(p_i + p_j) / (rho_i rho_j): the energy conjugate of the continuity form", "Antuono et al. 2010")


@ti.data_oriented
class Model(Term):
    def __init__(self, ctx):
        self.p, self.eos = ctx.particles, ctx.eos

    def accumulator(self) -> dict:
        return dict(p_i=self.p.dtype)

    @ti.func
    def start(self, i, acc: ti.template()):
        acc.p_i = self.eos.pressure(acc.rho_i)

    @ti.func
    def pair(self, i, j, dr, r, f, acc: ti.template()):
        inv_rho_j = self.p.inv_rho[j]
        acc.a -= self.p.mass[j] * ((acc.p_i + self.eos.pressure(self.p.rho[j])) * acc.inv_rho_i * inv_rho_j) * (-dr * f)
