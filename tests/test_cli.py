"""The command line: run writes a complete run folder and never overwrites one; check and list; clear errors."""

import subprocess
import sys

import yaml

from taichi_sph.case import load as load_case
from taichi_sph.output import read_csv

from conftest import CASES, ROOT

QUICK = [
    "--set",
    "params.a_over_dx=10",
    "--set",
    "time.end=0.02",
    "--set",
    "output.frame_interval=0.01",
    "--set",
    "output.snapshot_interval=0.01",
]


def cli(*args, cwd=ROOT):
    return subprocess.run(
        [sys.executable, "-m", "taichi_sph", *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=300
    )


def test_run_writes_the_run_folder_and_never_overwrites(tmp_path):
    out = tmp_path / "db"
    first = cli("run", CASES / "dam_break.yaml", "--out", out, *QUICK)
    assert first.returncode == 0, first.stderr
    assert "particle-steps/s" in first.stdout and "Re = U L / nu" in first.stdout
    for name in (
        "config.yaml",
        "diagnostics.csv",
        "front.csv",
        "metrics.json",
        "frames/frame_00000.png",
        "snapshots/snap_00000.npz",
        "snapshots/final.npz",
    ):
        assert (out / name).is_file(), name
    resolved = yaml.safe_load((out / "config.yaml").read_text())
    assert resolved["time"]["end"] == 0.02 and resolved["viscosity"]["model"] == "artificial"
    diag = read_csv(out / "diagnostics.csv")
    for column in ("t", "dt", "kinetic", "potential", "internal", "max_speed", "max_density_deviation"):
        assert column in diag
    stamp = (out / "metrics.json").read_text()
    second = cli("run", CASES / "dam_break.yaml", "--out", out, *QUICK)
    assert second.returncode == 0 and (tmp_path / "db.1" / "metrics.json").is_file()
    assert (out / "metrics.json").read_text() == stamp  # the first run is untouched


def test_check_prints_the_resolved_case():
    res = cli("check", CASES / "dam_break.yaml", "--set", "params.a_over_dx=10")
    assert res.returncode == 0, res.stderr
    assert "particles" in res.stdout and "time step" in res.stdout and "delta-SPH antuono" in res.stdout
    assert "nu = alpha h c0" not in res.stdout and "shear nu =" in res.stdout


def test_list_shows_the_cases():
    res = cli("list", CASES)
    assert res.returncode == 0
    lines = {line.split()[0]: line for line in res.stdout.splitlines() if line.strip()}
    for path in CASES.glob("*.yaml"):
        assert "INVALID" not in lines[path.stem]  # every shipped case loads
        assert f"-D  viscosity {load_case(path).viscosity.model}" in lines[path.stem]


def test_bad_input_is_one_clear_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((CASES / "dam_break.yaml").read_text().replace("end: 0.5", "ends: 0.5"))
    res = cli("run", bad)
    assert res.returncode == 1
    assert "time.ends: unknown key (did you mean 'end'?)" in res.stderr
    assert "Traceback" not in res.stderr
    res = cli("run", CASES / "dam_break.yaml", "--set", "viscosity.model=morris_typo")
    assert res.returncode == 1 and "known models" in res.stderr


def test_the_eta_leaves_out_the_start_up():
    from taichi_sph.runner import _progress
    from taichi_sph.clock import Clock

    cfg = load_case(CASES / "dam_break.yaml")  # time.end = 0.5
    clock = Clock(t=0.2, reached=False, steps=200, dt=1e-3, dt_limit="cfl", dt0=1e-3)
    assert "ETA" not in _progress(clock, cfg, 7032, 30.0, 200, None, 30.0)  # no pace measured yet
    # 25 s of compiling and a first batch to t = 0.1, then 5 s to t = 0.2: 0.3 s of simulated time left take 15 s
    line = _progress(clock, cfg, 7032, 30.0, 200, (25.0, 0.1), 30.0)
    assert line.endswith("ETA 15 s")


def test_verify_too_coarse_is_one_line():
    res = cli("verify", "--models", "morris", "--resolutions", "16")
    assert res.returncode == 1 and "Traceback" not in res.stderr
    assert "--resolutions 16 with --h-over-dx 4: domain.hi: periodic axis 0 is 1 long" in res.stderr
