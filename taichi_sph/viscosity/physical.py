"""Physical viscosity given as either ``nu`` (m^2/s) or ``mu`` (Pa s), never both: shared by Morris and MG."""
from dataclasses import dataclass
from typing import Annotated as A
from typing import Optional

from .base import Effective

SAMPLE = {"nu": 0.01}


@dataclass
class ShearViscosity:
    nu: A[Optional[float], "kinematic shear viscosity (m^2/s); give nu or mu"] = None
    mu: A[Optional[float], "dynamic shear viscosity (Pa s), mu = rho0 nu"] = None

    def kinematic(self, rho0: float) -> float:
        return self.nu if self.nu is not None else self.mu / rho0


def check_shear(params: ShearViscosity, path: str) -> None:
    if (params.nu is None) == (params.mu is None):
        raise ValueError(f"{path}: give exactly one of nu (m^2/s) or mu (Pa s)")
    value, key = (params.nu, "nu") if params.nu is not None else (params.mu, "mu")
    if value < 0:
        raise ValueError(f"{path}.{key}: expected a number >= 0, got {value}")


def at_nu(nu: float, ctx) -> ShearViscosity:
    return ShearViscosity(nu=nu)


def shear_effective(params: ShearViscosity, ctx, lam_over_mu: float) -> Effective:
    return Effective.from_nu(params.kinematic(ctx.rho0), lam_over_mu, ctx)
