"""Dam break: the surge front against Martin & Moyce 1952, and a 3-D dam break that writes frames."""

import json

import numpy as np
import pytest

from taichi_sph.kernels import softened_share
from taichi_sph.output import read_csv
from taichi_sph.references import front_reference

from helpers import run_case
from png import read_png


def test_front_at_T2_within_10_percent_of_martin_moyce(tmp_path):
    # coarse: a / dx = 20, to T = t sqrt(2 g / a) = 2.2
    result = run_case("dam_break", tmp_path, "params.a_over_dx=20", "time.end=0.19", "output.frame_interval=null")
    front = read_csv(result.folder / "front.csv")
    assert front["T"].max() > 2.0
    T_ref, Z_ref = front_reference()
    z_sim = np.interp(2.0, front["T"], front["Z"])
    z_ref = np.interp(2.0, T_ref, Z_ref)
    assert abs(z_sim - z_ref) < 0.10 * z_ref
    metrics = json.loads((result.folder / "metrics.json").read_text())
    assert metrics["front_error_mean"] < 0.10  # over T <= 2.2 (measured 0.056)
    alpha, c0, a = 0.02, 25.0, 0.146  # dam_break.yaml: nu = s alpha h c0 / (2 (n + 2)), Re = sqrt(4 g a) a / nu
    assert metrics["nu"] == pytest.approx(softened_share("wendland_c2", 2, 0.01) * alpha * metrics["h"] * c0 / 8)
    assert metrics["Re"] == pytest.approx(np.sqrt(4 * 9.81 * a) * a / metrics["nu"])


def test_dam_break_3d_runs_and_writes_frames(tmp_path):
    result = run_case("dam_break_3d", tmp_path, "time.end=0.03", "output.frame_interval=0.01")
    frames = sorted((result.folder / "frames").glob("frame_*.png"))
    assert len(frames) >= 3
    assert result.metrics["status"] == "ok" and result.metrics["dim"] == 3
    diag = read_csv(result.folder / "diagnostics.csv")
    img = read_png(frames[-1]).astype(int)
    fluid = (img.max(axis=-1) - img.min(axis=-1)) > 40  # viridis; walls are grey, background white, text black
    assert fluid[: int(0.9 * img.shape[0])].mean() > 0.03  # the fluid shows (no wall drawn in front of it)
    released = diag["potential"][0] - diag["potential"][-1]  # the column has started to fall ...
    assert released > 0.01 * diag["potential"][0]
    assert diag["kinetic"][-1] == pytest.approx(released, rel=0.1)  # ... and its potential energy became motion


@pytest.mark.parametrize(
    "viscosity",
    [
        "{model: artificial, alpha: 0.02}",
        "{model: morris, nu: 1.0e-6}",
        "{model: monaghan_gingold, nu: 1.0e-6}",
        "{model: monaghan_gingold, nu: 1.0e-6, bulk: {kappa: 0.01}}",
    ],
)
def test_every_viscous_model_runs_the_dam_break_to_the_end(tmp_path, viscosity):
    # through the impact on the far wall and the run-up (t = 0.5 s, t sqrt(g/a) = 4.1), coarse a/dx = 20, in a
    # tank with 8a walls (the near-inviscid run-up jets reach 5.9a by t = 0.45 s and may tip over the 6a walls of
    # stress_dam_break_alpha.yaml, or into their top corner)
    result = run_case(
        "stress_dam_break_alpha",
        tmp_path,
        "params.a_over_dx=20",
        f"viscosity={viscosity}",
        "time.end=0.5",
        "output.frame_interval=null",
        "geometry.tank.hi=[4 * a, 8 * a]",
    )
    assert result.metrics["status"] == "ok" and result.metrics["t_end"] == pytest.approx(0.5)
    diag = read_csv(result.folder / "diagnostics.csv")
    assert np.all(diag["dissipated"] >= 0)  # viscous forces only remove energy
    assert diag["dissipated"][-1] > 0
    stored = diag["kinetic"] + diag["potential"] + diag["internal"] + diag["wall_energy"]
    np.testing.assert_allclose(diag["budget"], stored + diag["dissipated"] - diag["diffused"], rtol=1e-9)
    # weakly compressible: impacts and lone splash droplets spike single particles (up to 0.15 with Morris,
    # within the case's stop band of 0.3), but in 90 % of the rows every particle is within 5 % of rho0
    assert np.percentile(diag["max_density_deviation"], 90) < 0.05


def test_front_time_scale_takes_n_from_the_column(tmp_path):
    """T = n t sqrt(g / a), n^2 = height / a: a square column (n = 1) runs on t sqrt(g / a), and has no experiment
    to be scored against (the shipped ones are for n^2 = 2)."""
    result = run_case(
        "dam_break",
        tmp_path,
        "params.a_over_dx=10",
        "time.end=0.05",
        "output.frame_interval=null",
        "geometry.fluid.0.hi=[a, a]",
    )
    front = read_csv(result.folder / "front.csv")
    np.testing.assert_allclose(front["T"], front["t"] * np.sqrt(9.81 / 0.146), rtol=1e-9)
    assert result.metrics["front_n2"] == pytest.approx(1.0) and result.metrics["front_error_mean"] is None
