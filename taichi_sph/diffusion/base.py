"""The contract of a density-diffusion term (delta-SPH), a term of the continuity equation of fluid particle i:

    drho_i/dt = rho_i sum_j V_j v_ij . grad_i W_ij + D_i.

A term is one module, registered by one line in ``diffusion/__init__.py`` (``REGISTRY``) and chosen by
``density_diffusion.type``; its coefficient is ``density_diffusion.delta``. The module has:

- ``ROW``: its line of the README's table of density-diffusion terms;
- ``READS_DELTA``: whether it reads ``density_diffusion.delta``;
- ``Model``: None for no term, or a ``Term`` (below) made with ``(delta, ctx, particles)``, which allocates any
  per-particle field it needs.

Its energy is the solver's, for every term: D_i changes the stored energy by m_i (p_i / rho_i^2) D_i.
"""

from dataclasses import dataclass

import taichi as ti

from ..live import Held, Range

LIVE = {"delta": Range(0.0, 0.5)}  # density_diffusion.delta, where the term reads it


@dataclass(frozen=True)
class Context:
    """What a term needs to know of the scene."""

    h: float
    c0: float


@dataclass(frozen=True)
class Row:
    """A term's line of the README's table."""

    computes: str
    source: str


@ti.data_oriented
class Term(Held):
    """The device side of a density-diffusion term; its ``ti.func``s are fused into the solver's passes.

    Continuity pass (fluid neighbours only), with vf = F(r_ij) V_j (grad_i W_ij V_j = -r_ij vf) and acc.rho_i:
    ``accumulator()``: the members it adds to the pass's accumulator (each starts at 0);
    ``pair(i, j, r_ij, |r_ij|, vf, acc)``: adds fluid neighbour j's part;  ``total(i, acc)``: D_i.
    Force pass (the positions the next step starts from), for a term that needs a field of the last state:
    ``force_accumulator()``, ``force_pair(i, j, r_ij, vf, acc)`` (fluid neighbours), ``force_store(i, acc)``;
    both pair functions add nothing beyond the support or at r_ij = 0 (``neighbors.everywhere``, ``vanishing``);
    ``carried``: (name, per-particle field) pairs it keeps from one step to the next (reordered with the particles,
    saved in snapshots).
    """

    carried = ()

    def coefficients(self, delta: float, ctx) -> dict:
        """The values of its ``COEFFICIENTS`` (0-d fields: a running case changes them without a recompile)."""
        return {}

    def force_accumulator(self) -> dict:
        return {}

    @ti.func
    def force_pair(self, i, j, dr, vf, acc: ti.template()):
        pass

    @ti.func
    def force_store(self, i, acc: ti.template()):
        pass


@ti.data_oriented
class ByDelta(Term):
    """A term whose coefficient is ``coef`` = delta h c0."""

    COEFFICIENTS = ("coef",)

    def __init__(self, delta: float, ctx, particles):
        self.p = particles
        self.hold(particles.dtype)

    def coefficients(self, delta: float, ctx) -> dict:
        return {"coef": delta * ctx.h * ctx.c0}
