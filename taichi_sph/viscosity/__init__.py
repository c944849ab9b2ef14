"""Viscous-term registry: ``viscosity.model`` in a case names one module here.

Each module defines ``Params`` (a dataclass of its YAML keys), ``check(params, path)``,
``effective(params, ctx) -> Effective`` and ``Model`` (a Taichi data-oriented class whose
``pair(i, j, r_ij, |r_ij|, f, v_ij)`` returns the viscous acceleration of particle i due to j, with f = F(|r_ij|) of
the smoothing kernel, grad_i W_ij = -r_ij f, computed once per pair), or ``Model = None`` for no term.
"""
from . import artificial, monaghan_gingold, morris, none
from .base import Context, Effective

REGISTRY = {"none": none, "artificial": artificial, "morris": morris, "monaghan_gingold": monaghan_gingold}
