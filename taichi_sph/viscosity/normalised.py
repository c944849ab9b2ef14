"""Renormalised viscous pair sums (``renormalise: true`` of a model's keys): every viscous pair of particles a, b
is divided by (S_a + S_b) / 2, a wall pair by S_a, with

    S_a = (1 / n) sum_b V_b |r_ab|^2 F(r_ab),   (fluid and wall neighbours)

whose continuum value is 1 (int r (x) r F dV = I, as grad W = -r F and int r (x) grad W dV = -I). A pair sum's
continuum limit holds for the kernel's moments; the particles round a hold a share S_a of them, which depends on
their arrangement and not on the resolution (a flow that shifts its particles keeps them near, not on, a lattice:
Taylor-Green's decay stalls 0.5-1 % slow at h = 2 dx without it). S_a comes from the density pass of the same step
(at x^(n+1/2); the force pass is at x^(n+1)). The weights are symmetric in a, b: linear momentum (and with central
pair forces angular momentum) stay conserved, and a dissipative pair stays dissipative. Where a support is cut by a
free surface S_a < 1 and the weight raises the viscosity there: for confined flows.
"""

import taichi as ti

# S is 0 in the solver's first step, whose density pass has no neighbour lists yet (solver._rates), and for a
# particle that had no neighbour at x^(n+1/2) and has one at x^(n+1)
FLOOR = 1e-3


@ti.data_oriented
class Normalisation:
    def __init__(self, particles):
        self.p, self.dim = particles, particles.dim
        self.share = ti.field(particles.dtype, particles.n)  # S_a of the last density pass

    def accumulator(self) -> dict:
        return dict(moment=self.p.dtype)

    @ti.func
    def pair(self, vf, r, acc: ti.template()):
        """Neighbour b of the density pass: vf = V_b F(r_ab)."""
        acc.moment += vf * r * r

    @ti.func
    def store(self, i, acc: ti.template()):
        self.share[i] = acc.moment / self.dim

    @ti.func
    def weight(self, i, j):
        return 2.0 / ti.max(self.share[i] + self.share[j], FLOOR)

    @ti.func
    def wall_weight(self, i):
        return 1.0 / ti.max(self.share[i], FLOOR)


def make(cfg, particles):
    """The case's normalisation, where its viscous model's keys ask for it, else None."""
    return Normalisation(particles) if getattr(cfg.viscosity.params, "renormalise", False) else None
