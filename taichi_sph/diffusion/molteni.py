"""Molteni & Colagrossi 2009 (Comput. Phys. Commun. 180, 861):

    D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,   psi_ij = 2 (rho_j - rho_i) r_ji / r^2,

i.e. with grad_i W_ij = -r_ij F: psi_ij . grad_i W_ij = 2 (rho_j - rho_i) F(r). Fluid pairs only.
"""

import taichi as ti

from .base import ByDelta, Row

ROW = Row(
    "`delta h c0 sum_j 2 (rho_j - rho_i) F V_j`: smooths the density; at a free surface not zero for a "
    "hydrostatic density",
    "Molteni & Colagrossi 2009",
)

READS_DELTA = True  # base.py


@ti.data_oriented
class Model(ByDelta):
    def accumulator(self) -> dict:
        return dict(D=self.p.dtype)

    @ti.func
    def pair(self, i, j, dr, r, vf, acc: ti.template()):
        acc.D += 2.0 * (self.p.rho[j] - acc.rho_i) * vf

    @ti.func
    def total(self, i, acc: ti.template()):
        return self.coef[None] * acc.D
