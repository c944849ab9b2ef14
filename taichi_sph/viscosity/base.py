"""The contract of a viscous term, and what a term states about itself.

A viscous model is one module, registered by one line in ``viscosity/__init__.py`` (``REGISTRY``); a term that
completes a model (the bulk term) is registered in ``ADDONS`` and read from ``viscosity.<its key>``. The module has:

- ``Params``: a dataclass of its YAML keys (``typing.Annotated`` with the meaning of each: the README's key table);
- ``check(params, path)``: raises ValueError naming ``path.key`` for a value out of range;
- ``effective(params, ctx) -> Effective | None``: its continuum limit, ``rho a = mu lap(v) + (mu + lambda)
  grad(div v)``, proved by applying the operator to an analytic field (``taichi-sph verify``, tests);
- ``at_nu(nu, ctx) -> Params``: its keys for a given shear viscosity (the viewer's model switch);
- ``SAMPLE``: keys for the operator check (``taichi-sph verify``);
- ``ROW``: its line of the README's model table;
- ``H_OVER_DX``: the smoothing length it needs, the smallest h / dx (of 2, 2.5, 3, ...) at which its pair sum on a
  regular square lattice is within 0.5 % of its continuum limit for a long shear wave along an axis and along a
  diagonal (Wendland C2; None for no term): the sweeps use it, and a case below it is told so at start;
- optional ``bound(params) -> str``: where its continuum limit is a bound rather than its viscosity, what it is
  (printed beside the viscosities at start);
- ``Model``: None for no term, or a ``Term`` (below) made with ``(params, ctx, particles)`` (an addon: with
  ``(params, effective, ctx, particles)``), which allocates any per-particle field it needs;
- optional ``coefficients(params, ctx, effective) -> dict``: the values of its Term's ``COEFFICIENTS`` (0-d
  fields, so a running case changes them without a recompile: ``Solver.tune``), effective being the whole case's;
- optional ``LIVE``: key -> ``live.Range``, the keys of ``Params`` a running case may change (the viewer's
  sliders; a key read from ``COEFFICIENTS``).

An addon also states ``COMPLETES`` (the model it completes) and ``LABEL`` (its name in ``verify``).
"""

from dataclasses import dataclass, replace

import taichi as ti

from ..live import Held


@dataclass(frozen=True)
class Context:
    """What a model needs to know of the scene to state its viscosity."""

    dim: int
    h: float
    c0: float
    rho0: float
    kernel: str  # the smoothing kernel's type (kernels.py)


@dataclass(frozen=True)
class Effective:
    """Continuum-limit viscosities of a term, ``rho a = mu lap(v) + (mu + lambda) grad(div v)``: shear nu (m^2/s),
    mu = rho0 nu, second viscosity lambda and bulk viscosity kappa = lambda + 2 mu / n (Pa s).
    ``diffusivity`` = max(nu, (lambda + 2 mu) / rho0), the fastest (shear or longitudinal) viscous decay rate per
    k^2: it sets the viscous time-step limit dt <= C h^2 / diffusivity.
    ``irrotational_share``: the term's dissipation of an incompressible irrotational flow (a free-surface wave),
    over the Newtonian 2 mu int D:D = 2 mu int |grad v|^2: 1 for a Newtonian stress; Morris's mu lap(v) dissipates
    mu int |grad v|^2, half of it (its pair sum is -mu sum V |v_ab|^2 F; the extensional patch measures
    0.484 -> 1/2), so its waves decay at half the Newtonian rate.
    ``kinematic``: nu and lambda / rho are constant (mu_a = rho_a nu at each particle: ``rho_a a_a = rho_a nu
    lap(v) + ...``) rather than mu and lambda; mu and lambda above are then their values at rho0."""

    nu: float
    mu: float
    lam: float
    kappa: float
    diffusivity: float
    irrotational_share: float = 1.0
    kinematic: bool = False

    @classmethod
    def from_nu(cls, nu: float, lam_over_mu: float, ctx: Context) -> "Effective":
        mu = ctx.rho0 * nu
        return cls.of(mu, lam_over_mu * mu, ctx)

    @classmethod
    def of(cls, mu: float, lam: float, ctx: Context) -> "Effective":
        return cls(
            nu=mu / ctx.rho0,
            mu=mu,
            lam=lam,
            kappa=lam + 2.0 * mu / ctx.dim,
            diffusivity=max(mu, lam + 2.0 * mu) / ctx.rho0,
        )

    def with_lambda(self, lam: float, ctx: Context) -> "Effective":
        new = Effective.of(self.mu, lam, ctx)
        return replace(self, lam=new.lam, kappa=new.kappa, diffusivity=new.diffusivity)


@dataclass(frozen=True)
class Row:
    """A term's line of the README's model table."""

    keys: str
    computes: str
    lam: str
    conserves: str


@ti.data_oriented
class Term(Held):
    """The device side of a viscous term; its ``ti.func``s are fused into the solver's passes at compile time.

    ``pair(i, j, r_ij, |r_ij|, f, v_ij)``: the viscous acceleration of fluid particle i due to fluid particle j,
    with f = F(|r_ij|) of the smoothing kernel (grad_i W_ij = -r_ij f, computed once per pair); zero beyond the
    support, where f is (the force pass may call it there: ``forces/base.py``).
    ``wall_pair``: the same due to wall particle j, v_ij = v_i - the wall's dummy velocity (default: ``pair``);
    at no-slip walls always, at free-slip walls where ``at_free_slip_walls`` (their dummy velocity mirrors the
    normal component only, ``walls.py``).
    ``continuity(i, s_i)``: sees s_i = rhodot_i / rho_i of the density pass of the same step (default: nothing).
    ``kinematic``: the term's coefficient is already over rho0 (form: kinematic, ``physical.py``), so
    ``inv_rho_of(i)``, what a pair multiplies it by, is 1 instead of 1 / rho_i (needs ``self.p``, the particles;
    their ``inv_rho`` is current in every pass).
    """

    kinematic = False

    @ti.func
    def inv_rho_of(self, i):
        return 1.0 if ti.static(self.kinematic) else self.p.inv_rho[i]

    at_free_slip_walls = False

    @ti.func
    def wall_pair(self, i, j, dr, r, f, vij):
        return self.pair(i, j, dr, r, f, vij)

    @ti.func
    def continuity(self, i, s_i):
        pass
