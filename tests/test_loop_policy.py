"""The scans call a pair body marked ``everywhere`` for every candidate, with no branch on the distance; that is
right only where every term of the body vanishes beyond the kernel support and at r_ij = 0. Every such body of the
step (the continuity pass, with each density term of the registry inside it) is run here through the branching
scan too (``LoopPolicy.branchless = False``), on a wall case and on a periodic one: the rates must agree to
round-off. The wall case keeps the force pass's neighbours for the density pass, out to a skin beyond the support,
and the force pass calls its bodies (marked ``vanishing``) for the skin too: its accelerations, with each viscous
model and pressure form there, must agree as well. A toy term of either pass that breaks the rule is caught."""

import types

import numpy as np
import pytest
import taichi as ti

from taichi_sph.case import load as load_case
from taichi_sph import backend, diffusion, forces
from taichi_sph.diffusion.base import Row, Term
from taichi_sph.forces.base import Term as ForceTerm
from taichi_sph.runner import make_solver

from conftest import CASES


def solver_of(case, sets, branchless, monkeypatch):
    monkeypatch.setattr(backend, "POLICY", backend.LoopPolicy(branchless=branchless))
    return make_solver(load_case(CASES / case, ["precision=f64"] + sets))[1]


def disagree(case, sets, monkeypatch, steps=10) -> dict:
    """Of drho and acc, max |rate| of the branchless scans less the branching ones over max |rate|, at a state in
    motion."""
    solver = solver_of(case, sets, True, monkeypatch)
    for _ in range(steps):
        solver.step()
    state = solver.checkpoint()
    solver.rates()
    branchless = solver.arrays()
    solver = solver_of(case, sets, False, monkeypatch)
    solver.restore(state)
    solver.rates()
    branching = solver.arrays()
    return {k: np.abs(branchless[k] - branching[k]).max() / np.abs(branching[k]).max() for k in ("drho", "acc")}


TERMS = [name for name, module in diffusion.REGISTRY.items() if module.Model is not None]
SCENES = [("dam_break.yaml", ["params.a_over_dx=8"]), ("taylor_green.yaml", ["params.nx=16"])]  # walls; periodic
# the force terms of the wall case's runs: a viscous model and a pressure form each (the default: the artificial
# viscosity, the symmetric form and the wall repulsion); the density terms' wall runs take the first ones
FORCES = {
    "default": [],
    "mg+bulk/conjugate": [
        "viscosity={model: monaghan_gingold, nu: 1.0e-4, bulk: {kappa: 0.01}}",
        "pressure_gradient=conjugate",
    ],
    "morris/consistent": ["viscosity={model: morris, nu: 1.0e-4, renormalise: true, consistent: true}"],
    "riemann": ["viscosity={model: riemann}"],
}
ON_DENSITY_RUNS = list(FORCES.values())[: (len(TERMS) + 1) // len(SCENES)]


@pytest.mark.parametrize("k", range(len(TERMS)), ids=TERMS)
def test_every_density_term_vanishes_where_the_scan_does_not_look(k, monkeypatch):
    """Each term on a scene of its own in turn (a wall case with a list and force terms, a periodic one that
    shifts, so scans), so that both scans and the lists are covered."""
    case, sets = SCENES[k % len(SCENES)]
    more = ON_DENSITY_RUNS[k // len(SCENES)] if k % len(SCENES) == 0 else []
    assert max(disagree(case, sets + more + [f"density_diffusion.type={TERMS[k]}"], monkeypatch).values()) < 1e-12


@pytest.mark.parametrize("name", list(FORCES)[len(ON_DENSITY_RUNS) :])
def test_every_force_term_vanishes_beyond_the_support(name, monkeypatch):
    """The force terms the density terms' wall runs leave out, with the case's own density term."""
    assert max(disagree(SCENES[0][0], SCENES[0][1] + FORCES[name], monkeypatch).values()) < 1e-12


@ti.data_oriented
class Leaky(Term):
    """D_i = sum_j V_j: not zero beyond the support."""

    def __init__(self, delta, ctx, particles):
        self.p = particles

    def accumulator(self):
        return dict(D=self.p.dtype)

    @ti.func
    def pair(self, i, j, dr, r, vf, acc: ti.template()):
        acc.D += self.p.mass[j] * self.p.inv_rho[j]

    @ti.func
    def total(self, i, acc: ti.template()):
        return acc.D


@ti.data_oriented
class LeakyForce(ForceTerm):
    """a_i = sum_j V_j r_ij: not zero beyond the support."""

    def __init__(self, ctx):
        self.p = ctx.particles

    @ti.func
    def pair(self, i, j, dr, r, f, acc: ti.template()):
        acc.a += self.p.vol[j] * dr


@pytest.mark.parametrize("scene", range(len(SCENES)), ids=["lists", "scans"])
def test_a_term_that_breaks_the_rule_is_caught(scene, monkeypatch):
    """A leaky term of each pass in one run, each seen in its own rate (with dt = 0 the force pass does not read the
    density rate, nor the density pass the acceleration): on the wall case, whose lists both passes read beyond the
    support, both; on the periodic one, which shifts and so scans (the force pass only its neighbours), drho's."""
    monkeypatch.setitem(diffusion.REGISTRY, "leaky", types.SimpleNamespace(ROW=Row("", ""), Model=Leaky))
    monkeypatch.setattr(forces, "TERMS", forces.TERMS + (types.SimpleNamespace(make=LeakyForce),))
    case, sets = SCENES[scene]
    found = disagree(case, sets + ["density_diffusion.type=leaky"], monkeypatch)
    assert found["drho"] > 1e-9 and (found["acc"] > 1e-9) == (scene == 0), found
