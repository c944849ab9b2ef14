"""The Arnold-Beltrami-Childress flow in 3-D (cases/abc_flow.yaml): an exact solution of the Navier-Stokes
equations, so its SPH rates at t = 0 are the exact material acceleration, and its run follows the exact decay."""

import numpy as np
import pytest

from taichi_sph.case import load as load_case
from taichi_sph.initial import abc_flow
from taichi_sph.particles import FLUID
from taichi_sph.runner import make_solver

from conftest import CASES
from helpers import run_case


def rate_error(nx: int) -> float:
    """The largest |dv/dt - Dv/Dt exact| of the SPH rates at t = 0, over the largest exact |Dv/Dt|."""
    cfg = load_case(CASES / "abc_flow.yaml", [f"params.nx={nx}"])
    _, solver = make_solver(cfg)
    state = solver.arrays()
    fluid = state["kind"] == FLUID
    k, (a, b, c) = 2.0 * np.pi / cfg.params["L"], abc_flow.coefficients(cfg)
    x, y, z = (state["pos"][fluid, d] for d in range(3))
    u = abc_flow.velocity(state["pos"][fluid], k, (a, b, c))
    grad = k * np.stack(  # grad |u|^2 / 2 = (u . grad) u for a Beltrami field
        [
            u[:, 1] * b * np.cos(k * x) - u[:, 2] * b * np.sin(k * x),
            -u[:, 0] * c * np.sin(k * y) + u[:, 2] * c * np.cos(k * y),
            u[:, 0] * a * np.cos(k * z) - u[:, 1] * a * np.sin(k * z),
        ],
        axis=1,
    )
    exact = grad - solver.physics.effective.nu * k**2 * u
    return float(np.linalg.norm(state["acc"][fluid] - exact, axis=1).max() / np.linalg.norm(exact, axis=1).max())


def test_abc_rates_converge_to_the_exact_material_acceleration():
    """Dv/Dt = -nu k^2 u + grad(|u|^2 / 2): the pressure gradient of p = p0 - rho |u|^2 / 2 and the viscous term
    of a Beltrami field (lap u = -k^2 u, Morris), second order in h (|u|^2 holds wavenumbers up to 2 k: at nx = 12,
    2 k h = 2.1). Measured: 15.2 % and 5.8 % at nx = 12 and 20, order 1.87 (4.1 % at nx = 24)."""
    coarse, fine = rate_error(12), rate_error(20)
    assert np.log(coarse / fine) / np.log(20 / 12) > 1.7
    assert fine < 0.07


def test_abc_run_follows_the_exact_decay(tmp_path):
    """A short run at nx = 12 to t = 0.2 / (nu k^2): the velocity stays on the decaying exact field (measured: L1
    0.90 %; a field that did not decay would be off by e^0.2 - 1 = 22 % of its own speed everywhere)."""
    result = run_case("abc_flow", tmp_path, "params.nx=12", "time.end=0.2", "output.frame_interval=null")
    m = result.metrics
    assert m["decay_rate_exact"] == pytest.approx(1.0)  # nu k^2 at Re = 1
    assert m["l1_velocity_error"] < 0.02
