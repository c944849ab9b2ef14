"""Physical viscosity given as either ``nu`` (m^2/s) or ``mu`` (Pa s), never both: shared by Morris and MG."""
from dataclasses import dataclass
from typing import Optional


@dataclass
class ShearViscosity:
    nu: Optional[float] = None
    mu: Optional[float] = None

    def kinematic(self, rho0: float) -> float:
        return self.nu if self.nu is not None else self.mu / rho0


def check_shear(params: ShearViscosity, path: str) -> None:
    if (params.nu is None) == (params.mu is None):
        raise ValueError(f"{path}: give exactly one of nu (m^2/s) or mu (Pa s)")
    value, key = (params.nu, "nu") if params.nu is not None else (params.mu, "mu")
    if value < 0:
        raise ValueError(f"{path}.{key}: expected a number >= 0, got {value}")
