"""A running solver takes new values of its live keys (the viscous coefficient, delta, cfl, gravity) without a
recompile (``Solver.tune``), and is then the solver those keys would have built: the same rates and the same steps,
bit for bit; a change that needs other code is refused."""

import math
from dataclasses import replace

import numpy as np
import pytest

from taichi_sph.case import load as load_case
from taichi_sph.runner import make_solver
from taichi_sph.viewer import Control, controls

from conftest import CASES

BASE = ["params.a_over_dx=8", "viscosity={model: monaghan_gingold, nu: 1.0e-3, bulk: {kappa: 0.002}}"]


def changed(cfg):
    """Every live key of the case moved, and gravity turned by 20 degrees."""
    for control in controls(cfg):
        cfg = control.set(cfg, 1.7 * control.value(cfg))
    c, s = math.cos(math.radians(20.0)), math.sin(math.radians(20.0))
    gx, gy = cfg.gravity
    return replace(cfg, gravity=[c * gx - s * gy, s * gx + c * gy])


def steps(solver, n: int):
    for _ in range(n):
        solver.step()
    return solver.checkpoint(), solver.clock(), solver.physics.effective, solver.diagnostics()


def test_a_tuned_solver_steps_as_the_one_its_keys_build():
    base = load_case(CASES / "dam_break.yaml", BASE)
    labels = [c.label for c in controls(base)]
    assert labels == ["viscosity.nu", "viscosity.bulk.kappa", "density_diffusion.delta", "time.cfl"]
    new = changed(base)
    _, solver = make_solver(base)  # (each make_solver starts a fresh Taichi runtime: one solver at a time)
    state, *_ = steps(solver, 5)
    solver.tune(new)
    solver.rates()  # the rates of the state under the new keys
    tuned = steps(solver, 10)
    runs = {}
    for name, cfg in (("built", new), ("untouched", base)):
        _, solver = make_solver(cfg)
        solver.restore(state)
        solver.rates()
        runs[name] = steps(solver, 10)
    (a, clock_a, eff_a, row_a), (b, clock_b, eff_b, row_b) = tuned, runs["built"]
    for key in ("pos", "vel", "rho", "acc", "drho"):
        assert np.array_equal(a[key], b[key]), key
    assert clock_a == clock_b and eff_a == eff_b
    assert row_a["potential"] == row_b["potential"] and row_a["dissipation_power"] == row_b["dissipation_power"]
    assert not np.array_equal(runs["untouched"][0]["vel"], a["vel"])  # and the change is real


def test_a_change_that_needs_other_code_is_refused():
    base = load_case(CASES / "dam_break.yaml", BASE)
    _, solver = make_solver(base)
    with pytest.raises(ValueError, match="restart"):
        solver.tune(replace(base, gravity=[0.0, 0.0]))  # no gravity: another feature set


def test_a_control_sets_one_key_and_reads_it_back():
    cfg = load_case(CASES / "decelerating_channel.yaml")  # MG + bulk, kinematic
    by_label = {c.label: c for c in controls(cfg)}
    kappa = by_label.get("viscosity.bulk.kappa") or by_label["viscosity.bulk.lambda"]
    moved = kappa.set(cfg, 0.123)
    assert kappa.value(moved) == 0.123 and moved.viscosity.params == cfg.viscosity.params
    assert Control("time.cfl", ("time", "cfl"), kappa.range).set(cfg, 0.2).time.cfl == 0.2
