"""The momentum part of the low-dissipation Riemann solver of Zhang, Hu & Adams 2017 (J. Comput. Phys. 335, 605).
Between particles a and b, along e_ab = r_ab / r, the linearised Riemann problem of the states (rho_a, v_a . e_ab,
p_a) and (rho_b, v_b . e_ab, p_b) has the interface pressure

    P* = (p_a + p_b) / 2 + rho_ab beta dU / 2,   dU = -v_ab . r_ab / r (> 0: the pair approaches),
    beta = min(eta max(dU, 0), c0) (their limiter, eta = 3), or beta = c0 (``limiter: false``),

in a_a = -sum_b 2 m_b P* / (rho_a rho_b) grad_a W_ab, rho_ab = (rho_a + rho_b) / 2. The first part is the
conjugate pressure gradient (``pressure_gradient: conjugate``); this term is the second, the dissipation:

    a_a = -sum_b m_b rho_ab beta (v_ab . r_ab) F(r) r_ab / (rho_a rho_b r).

Without the limiter it is the artificial viscosity's form (artificial.py) with 1 / r in place of alpha h / r^2: a
Newtonian viscosity, lambda = mu, with nu = c0 <r> / (2 (n + 2)), <r> the kernel's mean pair distance
(``kernels.mean_distance``; Wendland C2 in 2-D: h), the artificial viscosity at alpha = <r> / h. The limiter
scales it by min(eta dU / c0, 1) in compression and switches it off in expansion: the printed nu is its bound.
The continuity part is ``density_diffusion.type: riemann``.
"""

from dataclasses import dataclass
from typing import Annotated as A

import taichi as ti

from ..kernels import mean_distance
from ..live import Range
from .base import Effective, Row, Term

LIVE = {"eta": Range(0.5, 10.0)}  # read where the limiter is on
SAMPLE = {"limiter": False}  # the operator check needs the linear (unlimited) form
ROW = Row(
    "`limiter`, `eta`",
    "Zhang, Hu & Adams 2017's Riemann dissipation (with `density_diffusion.type: riemann` and "
    "`pressure_gradient: conjugate`); without the limiter a Newtonian viscosity with `nu = c0 <r> / (2 (n + 2))`, "
    "with it at most that (printed at start)",
    "mu",
    "linear and angular momentum",
)
# the fourth moments of V_b F / r: -0.9 / +1.6 % (axis / diagonal) at h = 2 dx, -0.1 / +0.2 % at 3 dx
H_OVER_DX = 3.0


@dataclass
class Params:
    limiter: A[bool, "beta = min(eta max(dU, 0), c0) (Zhang et al. 2017); false: beta = c0, a Newtonian viscosity"] = (
        True
    )
    eta: A[float, "the limiter's coefficient"] = 3.0


def check(params: Params, path: str) -> None:
    if not params.eta > 0:
        raise ValueError(f"{path}.eta: expected a positive number, got {params.eta}")


def effective(params: Params, ctx):
    mean_r = mean_distance(ctx.kernel, ctx.dim) * ctx.h
    return Effective.from_nu(ctx.c0 * mean_r / (2.0 * (ctx.dim + 2)), 1.0, ctx)


def bound(params: Params) -> str:
    """What the printed viscosity is, where the limiter makes it a bound (base.py: optional)."""
    if not params.limiter:
        return ""
    return f"limited: at most these; nu min({params.eta:g} dU / c0, 1) in compression, 0 in expansion"


def at_nu(nu: float, ctx) -> Params:
    return Params()  # no free coefficient: c0 and the kernel set its viscosity


def coefficients(params: Params, ctx, eff) -> dict:
    return {"eta": params.eta}


@ti.data_oriented
class Model(Term):
    at_free_slip_walls = True  # the artificial viscosity's form, its wall condition

    COEFFICIENTS = ("eta",)

    def __init__(self, params: Params, ctx, particles):
        self.c0, self.limiter = ctx.c0, params.limiter
        self.hold(particles.dtype)
        self.r_min = 1e-6 * ctx.h  # r = 0 only for a particle with itself, where v_ab . r_ab = 0
        self.p = particles

    @ti.func
    def pair(self, i, j, dr, r, f, vij):
        vr = vij.dot(dr)
        inv_r = 1.0 / ti.max(r, self.r_min)
        beta = self.c0
        if ti.static(self.limiter):
            beta = ti.min(self.eta[None] * ti.max(-vr * inv_r, 0.0), self.c0)
        rho_i, rho_j = self.p.rho[i], self.p.rho[j]
        return -0.5 * (rho_i + rho_j) * beta * self.p.mass[j] * vr * f * inv_r / (rho_i * rho_j) * dr
