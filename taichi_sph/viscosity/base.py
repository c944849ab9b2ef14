"""What a viscous model states about itself: the scene it sees and its continuum-limit viscosities."""
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class Context:
    """What a model needs to know of the scene to state its viscosity."""
    dim: int
    h: float
    c0: float
    rho0: float


@dataclass(frozen=True)
class Effective:
    """Continuum-limit viscosities of a term, ``rho a = mu lap(v) + (mu + lambda) grad(div v)``: shear nu (m^2/s),
    mu = rho0 nu, second viscosity lambda and bulk viscosity kappa = lambda + 2 mu / n (Pa s).
    ``diffusivity`` = max(nu, (lambda + 2 mu) / rho0), the fastest (shear or longitudinal) viscous decay rate per
    k^2: it sets the viscous time-step limit dt <= C h^2 / diffusivity."""
    nu: float
    mu: float
    lam: float
    kappa: float
    diffusivity: float

    @classmethod
    def from_nu(cls, nu: float, lam_over_mu: float, ctx: Context) -> "Effective":
        mu = ctx.rho0 * nu
        return cls.of(mu, lam_over_mu * mu, ctx)

    @classmethod
    def of(cls, mu: float, lam: float, ctx: Context) -> "Effective":
        return cls(nu=mu / ctx.rho0, mu=mu, lam=lam, kappa=lam + 2.0 * mu / ctx.dim,
                   diffusivity=max(mu, lam + 2.0 * mu) / ctx.rho0)

    def with_lambda(self, lam: float, ctx: Context) -> "Effective":
        return replace(self, **vars(Effective.of(self.mu, lam, ctx)))
