"""The seed's two discriminating experiments as shipped cases: the free extensional patch (MG's dissipation
converges to the exact one, Morris's to half of it; the surface force grows like 1/h) and the acoustic decay
rate Gamma = (lambda + 2 mu) k^2 / (2 rho0), which tells the second viscosities apart."""
import pytest

from helpers import run_case


def patch(tmp_path, model, n):
    result = run_case("extensional_patch", tmp_path / f"{model}{n}", f"params.n={n}", f"viscosity.model={model}",
                      "time.end=0.001", "output.frame_interval=null")
    return result.metrics


@pytest.mark.parametrize("model, limit", [("monaghan_gingold", 1.0), ("morris", 0.5)])
def test_extensional_patch_dissipation_and_surface_force(tmp_path, model, limit):
    runs = [patch(tmp_path, model, n) for n in (20, 40, 80)]
    errors = [abs(m["dissipation_ratio"] - limit) for m in runs]
    # measured: MG 0.928, 0.983, 1.011; Morris 0.439, 0.469, 0.484
    assert errors[2] < errors[1] < errors[0] and errors[2] < 0.02
    # the exact force is 0, the SPH force at the free surface is O(mu A0 / h): max |a| h is the same at every h
    scaled = [m["max_viscous_acceleration_times_h"] for m in runs]
    assert max(scaled) < 1.01 * min(scaled) and min(scaled) > 1.0


@pytest.mark.parametrize("viscosity", [
    "{model: monaghan_gingold, nu: 0.01}",
    "{model: morris, nu: 0.01}",
    "{model: monaghan_gingold, nu: 0.01, bulk: {kappa: 0.03}}",
    "{model: monaghan_gingold, nu: 0.01, bulk: {kappa: 0.1}}",
])
def test_acoustic_decay_rate_within_5_percent(tmp_path, viscosity):
    result = run_case("acoustic_decay", tmp_path, f"viscosity={viscosity}", "time.end=1.0",
                      "output.frame_interval=null")
    assert result.metrics["gamma_relative_error"] < 0.05, result.metrics
