"""Antuono et al. 2010 (Comput. Phys. Commun. 181, 532), delta-SPH:

    D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,
    psi_ij = 2 (rho_j - rho_i) r_ji / r^2 - (<grad rho>_i^L + <grad rho>_j^L),

with the renormalised gradient <grad rho>_i^L = L_i^-1 sum_j (rho_j - rho_i) grad_i W_ij V_j,
L_i = sum_j r_ji (x) grad_i W_ij V_j, computed during the force pass of the previous step (at the positions the
next step starts from; at start-up by a step with dt = 0). With grad_i W_ij = -r_ij F the pair term is
psi_ij . grad_i W_ij = [2 (rho_j - rho_i) + (<grad rho>_i^L + <grad rho>_j^L) . r_ij] F(r); the <grad rho>_i^L
part factors out of the sum: D_i = coef (D + <grad rho>_i^L . m), m = sum_j r_ij F V_j. Fluid pairs only.
"""

import taichi as ti

from .base import ByDelta, Row

ROW = Row(
    "Molteni-Colagrossi's sum less the renormalised density gradients' part: zero for a linear density "
    "(a hydrostatic column), free surface included",
    "Antuono et al. 2010",
)

READS_DELTA = True  # base.py


@ti.data_oriented
class Model(ByDelta):
    def __init__(self, delta: float, ctx, particles):
        super().__init__(delta, ctx, particles)
        self.grad_rho = ti.Vector.field(particles.dim, particles.dtype, particles.n)
        self.carried = (("grad_rho", self.grad_rho),)

    def accumulator(self) -> dict:
        return dict(D=self.p.dtype, m=ti.types.vector(self.p.dim, self.p.dtype))

    @ti.func
    def pair(self, i, j, dr, r, vf, acc: ti.template()):
        psi = 2.0 * (self.p.rho[j] - acc.rho_i) + self.grad_rho[j].dot(dr)
        acc.m += dr * vf
        acc.D += psi * vf

    @ti.func
    def total(self, i, acc: ti.template()):
        return self.coef[None] * (acc.D + self.grad_rho[i].dot(acc.m))

    def force_accumulator(self) -> dict:
        return dict(
            L=ti.types.matrix(self.p.dim, self.p.dim, self.p.dtype), g=ti.types.vector(self.p.dim, self.p.dtype)
        )

    @ti.func
    def force_pair(self, i, j, dr, vf, acc: ti.template()):
        """The terms of L_i (acc.L) and of the unrenormalised gradient (acc.g)."""
        acc.L += dr.outer_product(dr) * vf
        acc.g -= (self.p.rho[j] - acc.rho_i) * dr * vf

    @ti.func
    def force_store(self, i, acc: ti.template()):
        g = acc.g
        if ti.abs(acc.L.determinant()) > 1e-3:
            g = acc.L.inverse() @ acc.g
        self.grad_rho[i] = g
