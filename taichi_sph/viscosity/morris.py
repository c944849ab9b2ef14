"""Morris, Fox & Zhu 1997 (J. Comput. Phys. 136, 214), constant mu:

    a_a = sum_b m_b (mu_a + mu_b) / (rho_a rho_b) v_ab (r_ab . grad_a W_ab) / r_ab^2
        = sum_b m_b 2 mu / (rho_a rho_b) (v_b - v_a) F(r_ab)          (r . grad W = -r^2 F)

Continuum limit rho a = mu lap(v): behaves as a second viscosity lambda = -mu. Pair forces along v_ab, not
r_ab: linear momentum is conserved, angular momentum is not.
"""
from dataclasses import dataclass

import taichi as ti

from .base import Effective
from .physical import ShearViscosity, check_shear


@dataclass
class Params(ShearViscosity):
    pass


def check(params: Params, path: str) -> None:
    check_shear(params, path)


def effective(params: Params, ctx):
    return Effective.from_nu(params.kinematic(ctx.rho0), -1.0, ctx)


@ti.data_oriented
class Model:
    def __init__(self, params: Params, ctx, kernel, particles):
        self.two_mu = 2.0 * params.kinematic(ctx.rho0) * ctx.rho0
        self.kernel, self.p = kernel, particles

    @ti.func
    def pair(self, i, j, dr, r, vij):
        return -self.two_mu * self.p.mass[j] / (self.p.rho[i] * self.p.rho[j]) * self.kernel.F(r) * vij
