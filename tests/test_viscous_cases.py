"""The seed's two discriminating experiments as shipped cases: the free extensional patch (MG's dissipation
converges to the exact one, Morris's to half of it; the surface force grows like 1/h) and the acoustic decay
rate Gamma = (lambda + 2 mu) k^2 / (2 rho0), which tells the second viscosities apart."""

import pytest

from helpers import run_case


def patch(tmp_path, model, n):
    result = run_case(
        "extensional_patch",
        tmp_path / f"{model}{n}",
        f"params.n={n}",
        f"viscosity.model={model}",
        "time.end=0.001",
        "output.frame_interval=null",
    )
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


@pytest.mark.parametrize(
    "viscosity",
    [
        "{model: monaghan_gingold, nu: 0.01}",
        "{model: morris, nu: 0.01}",
        "{model: monaghan_gingold, nu: 0.01, bulk: {kappa: 0.03}}",
        "{model: monaghan_gingold, nu: 0.01, bulk: {kappa: 0.1}}",
    ],
)
def test_acoustic_decay_rate_within_5_percent(tmp_path, viscosity):
    result = run_case(
        "acoustic_decay", tmp_path, f"viscosity={viscosity}", "time.end=1.0", "output.frame_interval=null"
    )
    assert result.metrics["gamma_relative_error"] < 0.05, result.metrics


ACOUSTIC_WALLS = [
    "domain={lo: [-4 * L / nx, 0.0], hi: [L + 4 * L / nx, 12 * L / nx], periodic: [false, true]}",
    "geometry.walls=[{lo: [-4 * L / nx, 0.0], hi: [0.0, 12 * L / nx]}, "
    "{lo: [L, 0.0], hi: [L + 4 * L / nx, 12 * L / nx]}]",
    "walls.slip=no_slip",
    "viscosity.bulk={kappa: 0.1}",
    "time.end=1.0",
    "output.frame_interval=null",
    "output.snapshot_interval=null",
]


@pytest.mark.parametrize("slip", ["no_slip", "free_slip"])
def test_bulk_term_next_to_walls_keeps_the_acoustic_decay_rate(tmp_path, slip):
    """A standing acoustic wave between two walls (u = 0 there, an antinode of div v), MG + bulk (lambda = 0.09):
    the wall particle takes the fluid particle's s (a zero normal gradient of div v), and its dummy velocity mirrors
    the normal velocity at either kind of wall (an impermeable wall's condition). The decay rate converges to
    (lambda + 2 mu) k^2 / (2 rho0): 16 %, 6.8 %, 3.4 % off at nx = 25, 50, 100, free-slip as no-slip (the wave has
    no tangential velocity). Without the free-slip mirror it stayed 7 % low at every nx."""
    from helpers import run_case

    sets = [s for s in ACOUSTIC_WALLS if not s.startswith("walls.slip")] + [f"walls.slip={slip}"]
    errors = {
        nx: run_case("acoustic_decay", tmp_path / f"nx{nx}", *sets, f"params.nx={nx}").metrics["gamma_relative_error"]
        for nx in (50, 100)
    }
    assert errors[100] < 0.05 and errors[100] < 0.6 * errors[50], errors
