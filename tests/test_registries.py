"""Probes, initial fields and wall conditions are complete plugins: each defined here, in the test alone, and
registered by one line, is checked by the loader and runs without another module changed. The toy field
is a shear wave u = U sin(k y) across the periodic box, an exact viscous flow whose amplitude decays as
exp(-nu k^2 t); the toy probe fits that decay from the particles' velocities. The toy wall condition is no-slip
written anew, so it must run Couette flow bit for bit as the built-in one."""

import math
import types
from typing import Annotated as A

import numpy as np
import pytest
import taichi as ti

from taichi_sph import initial, probes, slip
from taichi_sph.case import load as load_case
from taichi_sph.config import ConfigError, schema
from taichi_sph.particles import FLUID
from taichi_sph.runner import make_solver

from conftest import CASES
from helpers import run_case


def shear_fill(cfg, x, tops, box, eos):
    (lo, hi), vel = box, np.zeros_like(x)
    vel[:, 0] = cfg.initial.U * np.sin(2.0 * math.pi * (x[:, 1] - lo[1]) / (hi[1] - lo[1]))
    return np.full(len(x), cfg.fluid.p_b), vel


SHEAR = types.SimpleNamespace(
    MEANING="u = U sin(k y)",
    requires=lambda cfg: None if cfg.domain.periodic and all(cfg.domain.periodic) else "needs a periodic box",
    fill=shear_fill,
)


class ShearProbe:
    def __init__(self, cfg, solver, folder, resume):
        lo, hi = solver.domain
        self.k, self.lo = 2.0 * math.pi / (hi[1] - lo[1]), lo[1]
        self.nu = solver.physics.effective.nu
        self.t, self.amplitude = [], []

    def record(self, t, row, state):
        fluid = state["kind"] == FLUID
        y, u = state["pos"][fluid, 1] - self.lo, state["vel"][fluid, 0]
        self.t.append(t)
        self.amplitude.append(2.0 * np.mean(u * np.sin(self.k * y)))  # the projection on sin(k y)

    def finish(self):
        rate = -probes.growth_rate(np.array(self.t), np.array(self.amplitude))
        return {"shear_decay_rate": rate, "shear_decay_exact": self.nu * self.k**2, "shear_start": self.amplitude[0]}


SHEAR_PROBE = types.SimpleNamespace(
    KEY=A[bool, "shear-wave amplitude against exp(-nu k^2 t)"],
    DEFAULT=False,
    requires=lambda cfg, physics: None if physics.effective is not None else "needs a viscous model",
    Probe=ShearProbe,
)


@pytest.fixture
def registered(monkeypatch):
    monkeypatch.setitem(initial.REGISTRY, "shear", SHEAR)
    monkeypatch.setitem(probes.REGISTRY, "shear", SHEAR_PROBE)
    monkeypatch.setattr(schema, "ProbesConfig", probes.config_class())


CASE = ["initial.type=shear", "probes.taylor_green=false", "probes.shear=true", "params.nx=20"]


def test_the_loader_checks_a_registered_probe_and_field(registered):
    with pytest.raises(ConfigError, match="probes.shear: needs a viscous model"):
        load_case(CASES / "taylor_green.yaml", CASE + ["viscosity.model=none"])
    with pytest.raises(ConfigError, match="initial.type: needs a periodic box"):
        load_case(CASES / "taylor_green.yaml", CASE + ["domain.periodic=[true, false]"])
    assert "| `shear` | u = U sin(k y) |" in initial.field_table()


def test_without_the_registry_lines_the_keys_are_unknown():
    with pytest.raises(ConfigError, match="probes.shear: unknown key"):
        load_case(CASES / "taylor_green.yaml", CASE[1:])
    with pytest.raises(ConfigError, match="initial.type: expected one of 'rest'"):
        load_case(CASES / "taylor_green.yaml", CASE[:1])


def test_a_registered_field_and_probe_run_and_measure_the_shear_decay(registered, tmp_path):
    """The field starts at amplitude U (2 mean(sin^2) = 1 on the lattice), and decays at nu k^2: Monaghan-Gingold
    with shifting, h = 2 dx, measured 4.5 % slow at nx = 20 and 3.2 % at nx = 40."""
    result = run_case("taylor_green", tmp_path, *CASE, "time.end=0.5", "output.frame_interval=null")
    m = result.metrics
    assert m["status"] == "ok"
    assert m["shear_start"] == pytest.approx(1.0, rel=1e-6)
    assert m["shear_decay_rate"] == pytest.approx(m["shear_decay_exact"], rel=0.08)


@ti.func
def mirrored(v_wall, v_fluid, n, v_continued):
    return 2.0 * v_wall - v_fluid


STICKY = types.SimpleNamespace(
    MEANING="no-slip written anew", NORMALS=False, CONTINUED=False, sees=lambda term: True, dummy=mirrored
)


def couette_steps(slip: str, n: int = 30):
    _, solver = make_solver(load_case(CASES / "couette.yaml", ["params.ny=16", f"walls.slip={slip}"]))
    for _ in range(n):
        solver.step()
    return solver.checkpoint()


def test_a_registered_wall_condition_drives_couette_flow_as_the_built_in_one(monkeypatch):
    """The fluid starts at rest: only the moving plates' viscous wall force, through the dummy velocity, moves it."""
    monkeypatch.setitem(slip.REGISTRY, "sticky", STICKY)
    toy, built_in = couette_steps("sticky"), couette_steps("no_slip")
    for name in ("pos", "vel", "rho", "acc"):
        assert np.array_equal(toy[name], built_in[name]), name
    fluid = toy["kind"] == FLUID
    assert np.abs(toy["vel"][fluid, 0]).max() > 0.0
    assert "| `sticky` | no-slip written anew |" in slip.table()
