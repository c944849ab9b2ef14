"""delta-SPH density diffusion, added to the continuity equation of fluid particle i:

    D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,
    psi_ij = 2 (rho_j - rho_i) r_ji / r^2                         (Molteni & Colagrossi 2009)
    psi_ij = 2 (rho_j - rho_i) r_ji / r^2 - (<grad rho>_i^L + <grad rho>_j^L)   (Antuono et al. 2010)

with the renormalised gradient <grad rho>_i^L = L_i^-1 sum_j (rho_j - rho_i) grad_i W_ij V_j,
L_i = sum_j r_ji (x) grad_i W_ij V_j, computed during the force pass of the previous step (at the positions the
next step starts from; at start-up by a step with dt = 0). With grad_i W_ij = -r_ij F the pair term is
psi_ij . grad_i W_ij = [2 (rho_j - rho_i) + (<grad rho>_i^L + <grad rho>_j^L) . r_ij] F(r). Fluid pairs only.
"""
import taichi as ti

from .particles import FLUID


@ti.data_oriented
class DensityDiffusion:
    def __init__(self, kind: str, delta: float, h: float, c0: float, particles, grid, kernel):
        self.coef = delta * h * c0
        self.renormalised = kind == "antuono"
        self.p, self.grid, self.kernel = particles, grid, kernel
        dim, dtype = particles.dim, particles.dtype
        self.grad_rho = ti.Vector.field(dim, dtype, particles.n) if self.renormalised else None

    def accumulator(self) -> dict:
        """Members of the continuity pass's accumulator: D (the pair sum) and m = sum_j r_ij F V_j (Antuono: the
        <grad rho>_i^L part factors out of the sum, D_i = coef (D + <grad rho>_i^L . m))."""
        return dict(D=self.p.dtype, **({"m": ti.types.vector(self.p.dim, self.p.dtype)} if self.renormalised else {}))

    @ti.func
    def pair(self, i, j, dr, vf, acc: ti.template()):
        """Add the pair sums of fluid neighbour j; vf = F(r_ij) V_j, acc.rho_i = rho_i."""
        psi = 2.0 * (self.p.rho[j] - acc.rho_i)
        if ti.static(self.renormalised):
            psi += self.grad_rho[j].dot(dr)
            acc.m += dr * vf
        acc.D += psi * vf

    @ti.func
    def total(self, i, acc: ti.template()):
        """D_i from the accumulated pair sums."""
        d = acc.D
        if ti.static(self.renormalised):
            d += self.grad_rho[i].dot(acc.m)
        return self.coef * d

    @ti.func
    def gradient_pair(self, i, j, dr, vf, acc: ti.template()):
        """The terms of L_i (acc.L) and of the unrenormalised gradient (acc.g) of fluid neighbour j; vf = F(r_ij) V_j,
        acc.rho_i = rho_i."""
        acc.L += dr.outer_product(dr) * vf
        acc.g -= (self.p.rho[j] - acc.rho_i) * dr * vf

    @ti.func
    def store_gradient(self, i, acc: ti.template()):
        g = acc.g
        if ti.abs(acc.L.determinant()) > 1e-3:
            g = acc.L.inverse() @ acc.g
        self.grad_rho[i] = g
