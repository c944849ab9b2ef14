"""What a viscous model states about itself: the scene it sees and its continuum-limit viscosities."""
from dataclasses import dataclass


@dataclass(frozen=True)
class Context:
    """What a model needs to know of the scene to state its viscosity."""
    dim: int
    h: float
    c0: float
    rho0: float


@dataclass(frozen=True)
class Effective:
    """Continuum-limit viscosities of a term: shear nu (m^2/s), mu = rho0 nu, second viscosity lambda and
    bulk viscosity kappa = lambda + 2 mu / n (Pa s)."""
    nu: float
    mu: float
    lam: float
    kappa: float

    @classmethod
    def from_nu(cls, nu: float, lam_over_mu: float, ctx: Context) -> "Effective":
        mu = ctx.rho0 * nu
        lam = lam_over_mu * mu
        return cls(nu=nu, mu=mu, lam=lam, kappa=lam + 2.0 * mu / ctx.dim)
