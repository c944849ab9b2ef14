"""Viscous-term registry: ``viscosity.model`` in a case names one module here.

Each module defines ``Params`` (a dataclass of its YAML keys), ``check(params, path)``,
``effective(params, ctx) -> Effective`` and ``Model`` (a Taichi data-oriented class whose
``pair(i, j, r_ij, |r_ij|, f, v_ij)`` returns the viscous acceleration of particle i due to j, with f = F(|r_ij|) of
the smoothing kernel, grad_i W_ij = -r_ij f, computed once per pair), or ``Model = None`` for no term.
"""
from . import artificial, monaghan_gingold, morris, none
from .base import Context, Effective

REGISTRY = {"none": none, "artificial": artificial, "morris": morris, "monaghan_gingold": monaghan_gingold}


def context(cfg) -> Context:
    return Context(dim=cfg.dim, h=cfg.h, c0=cfg.fluid.c0, rho0=cfg.fluid.rho0)


def effective(cfg) -> Effective | None:
    """The continuum viscosities (nu, mu, lambda, kappa) of a validated case: its model's, with the second
    viscosity of the bulk term where the case adds it; None for no viscous term."""
    ctx = context(cfg)
    eff = REGISTRY[cfg.viscosity.model].effective(cfg.viscosity.params, ctx)
    if cfg.viscosity.bulk is not None:
        eff = eff.with_lambda(cfg.viscosity.bulk.second_viscosity(eff.mu, cfg.dim), ctx)
    return eff
