"""Bad input: one clear line naming the file, the line, the key path, the value and what was expected."""

import subprocess
import sys

import pytest
import yaml

from taichi_sph.case import load as load_case
from taichi_sph import case, config
from taichi_sph.config import ConfigError
from taichi_sph.viscosity import REGISTRY as VISCOSITY_MODELS

from conftest import CASES, ROOT

DAM = (CASES / "dam_break.yaml").read_text()


def set_key(text: str, path: str, value) -> str:
    raw = yaml.safe_load(text)
    config.apply_override(raw, f"{path}={yaml.safe_dump(value, default_flow_style=True).strip()}")
    return yaml.safe_dump(raw, sort_keys=False)


def drop_key(text: str, path: str) -> str:
    raw = yaml.safe_load(text)
    *parents, last = path.split(".")
    node = raw
    for key in parents:
        node = node[key]
    del node[last]
    return yaml.safe_dump(raw, sort_keys=False)


BAD = [  # (case text, fragments the message must contain)
    (set_key(DAM, "viscosty", {"model": "morris"}), ["viscosty: unknown key (did you mean 'viscosity'?)"]),
    (set_key(DAM, "time.ennd", 1.0), ["time.ennd: unknown key (did you mean 'end'?)"]),
    (set_key(DAM, "time.end", "soon"), ["time.end", "'soon' is not a number"]),
    (set_key(DAM, "time.end", -1.0), ["time.end: expected a positive number, got -1.0"]),
    (set_key(DAM, "viscosity", {"model": "morris", "nu": -1.0}), ["viscosity.nu: expected a number >= 0, got -1.0"]),
    (set_key(DAM, "viscosity.alpha", -0.5), ["viscosity.alpha: expected a number >= 0, got -0.5"]),
    (set_key(DAM, "dx", 1.0), ["dx: 1 is larger than geometry.fluid.0", "expected dx <="]),
    (drop_key(DAM, "fluid.c0"), ["fluid.c0: missing required key (a number)"]),
    (drop_key(DAM, "geometry"), ["geometry: missing required key"]),
    (set_key(DAM, "geometry.fluid", []), ["geometry.fluid: the case has no fluid block"]),
    (set_key(DAM, "geometry.fluid.0.hi", [1.0, 0.2]), ["geometry.fluid.0: block", "lies outside geometry.tank"]),
    (
        set_key(DAM, "viscosity.model", "moris"),
        ["unknown viscous model 'moris' (did you mean 'morris'?)", f"known models: {', '.join(VISCOSITY_MODELS)}"],
    ),
    (set_key(DAM, "viscosity", {"model": "none", "bulk": {"kappa": 1.0}}), ["viscosity.bulk", "monaghan_gingold"]),
    (set_key(DAM, "viscosity", {"model": "morris", "nu": 1e-6, "mu": 1e-3}), ["exactly one of nu (m^2/s) or mu"]),
    (set_key(DAM, "kernel.type", "wendland"), ["kernel.type: expected one of 'wendland_c2'", "got 'wendland'"]),
    (set_key(DAM, "dim", 4), ["dim: expected 2 or 3, got 4"]),
    (set_key(DAM, "gravity", [0.0, -9.81, 0.0]), ["gravity: expected 2 components (dim = 2), got 3"]),
    (set_key(DAM, "domain", {"periodic": [True, False]}), ["domain.periodic: a periodic axis needs domain.lo"]),
    (set_key(DAM, "geometry.tank.hi", [0.0, 0.4]), ["geometry.tank: hi[0] = 0.0 must exceed lo[0] = 0.0"]),
    ("name: x\ndim: 2\n  dx: 0.1\n", [":3: malformed YAML"]),
    ("- just\n- a list\n", ["a case file must be a mapping of sections"]),
    (set_key(DAM, "precision", "f16"), ["precision: expected one of 'f32', 'f64', got 'f16'"]),
    (set_key(DAM, "output.color_range", [0, 1, 2]), ["output.color_range: expected [low, high]"]),
    (
        set_key(DAM, "output.color_by", "velocity_z"),
        ["output.color_by: velocity_z is a 3-D field, the case has dim = 2"],
    ),
    (set_key(DAM, "gravity", None), ["initial.type: 'hydrostatic' needs gravity"]),
    (set_key(DAM, "kernel.h_over_dx", 0.5), ["kernel.h_over_dx: expected a number >= 1", "got 0.5"]),
    (set_key(DAM, "params.a_over_dx", "9**9**9"), ["params.a_over_dx: '9**9**9' is too large a number"]),
    (set_key(DAM, "params.a_over_dx", "1e300 * 1e300"), ["params.a_over_dx", "is not a finite number"]),
    (set_key(DAM, "output.diagnostics_every", 0), ["output.diagnostics_every: expected an integer >= 1, got 0"]),
    (set_key(DAM, "output.diagnostics_every", 2.5), ["output.diagnostics_every: expected an integer, got 2.5"]),
    (set_key(DAM, "dx", "a / b"), ["dx: 'a / b' is not a number, and 'b' is not a name in params"]),
    (
        set_key(DAM, "walls.slip", "sticky"),
        ["walls.slip: expected one of 'no_slip', 'free_slip', 'no_slip_extrapolated', got 'sticky'"],
    ),
]


@pytest.mark.parametrize("text, fragments", BAD, ids=[f"bad{k:02d}" for k in range(len(BAD))])
def test_bad_case_gives_one_clear_line(tmp_path, text, fragments):
    path = tmp_path / "case.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_case(path)
    message = str(info.value)
    assert message.startswith(f"{path}") and "\n" not in message
    for fragment in fragments:
        assert fragment in message


TG = (CASES / "taylor_green.yaml").read_text()
CHANNEL = (CASES / "decelerating_channel.yaml").read_text()


@pytest.mark.parametrize(
    "text, fragment",
    [
        (set_key(DAM, "probes.taylor_green", True), "probes.taylor_green: needs initial.type: taylor_green"),
        (set_key(DAM, "gravity", [0.0, 0.0]), "probes.front: the surge-front probe needs gravity"),
        (
            set_key(TG, "viscosity", {"model": "none"}),
            "probes.taylor_green: needs initial.type: taylor_green and a viscous model",
        ),
        (set_key(TG, "params.nx", 10), "domain.hi: periodic axis 0 is 1 long; the neighbour grid needs at least 1.025"),
        (
            set_key(DAM, "probes.pressure", [{"name": "P1", "position": [0.5]}]),
            "probes.pressure: 0.position: expected 2 coordinates (dim = 2), got 1",
        ),
        (
            set_key(DAM, "probes.height", [{"name": "t", "x": 0.1}]),
            "probes.height: gauge names must be distinct and not 't'",
        ),
        (set_key(CHANNEL, "body_force", None), "initial.type: needs body_force (type: decelerating_channel)"),
        (set_key(set_key(CHANNEL, "body_force", None), "initial.type", "rest"), "relaxation: needs body_force"),
        (
            set_key(set_key(set_key(CHANNEL, "body_force", None), "initial.type", "rest"), "relaxation", None),
            "probes.channel_decay: needs body_force",
        ),
        (
            set_key(CHANNEL, "relaxation.interior", ["-X + 0.05", "X - 0.05"]),
            "relaxation.interior: the buffers between it and the seam are 0.05 wide; expected at least one "
            "kernel support",
        ),
        (set_key(CHANNEL, "body_force.sigma", -3), "body_force.sigma: expected a number > -2"),
    ],
)
def test_check_rejects_what_run_would(tmp_path, text, fragment):
    """Preconditions of the probes and of the neighbour grid are checked when the case loads, with the line."""
    path = tmp_path / "case.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        case.load(path)
    assert fragment in str(info.value) and str(info.value).startswith(f"{path}:")
    assert str(info.value).split(":")[1].isdigit()  # FILE:LINE
    res = subprocess.run(
        [sys.executable, "-m", "taichi_sph", "check", str(path)], capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    assert res.returncode == 1 and fragment in res.stderr and "Traceback" not in res.stderr


def test_a_binary_file_is_not_a_case(tmp_path):
    path = tmp_path / "case.yaml"
    path.write_bytes(bytes(range(128, 256)) * 8)
    with pytest.raises(ConfigError, match=r"case.yaml: not a YAML case file \(not UTF-8 text"):
        load_case(path)


@pytest.mark.parametrize(
    "model, sets", [("morris", ["viscosity.nu=1e-6"]), ("none", []), ("monaghan_gingold", ["viscosity.mu=1e-3"])]
)
def test_the_viscous_model_switches_from_the_command_line(model, sets):
    # dam_break.yaml is artificial viscosity with alpha: the new model starts from its own keys, not alpha
    cfg = load_case(CASES / "dam_break.yaml", [f"viscosity.model={model}", *sets])
    assert cfg.viscosity.model == model
    for assignment in sets:
        key, value = assignment.split("=")
        assert getattr(cfg.viscosity.params, key.split(".")[1]) == float(value)


def test_a_switched_model_asks_for_its_required_keys_by_name():
    with pytest.raises(ConfigError, match=r"give exactly one of nu \(m\^2/s\) or mu .*--set viscosity.model=morris"):
        load_case(CASES / "dam_break.yaml", ["viscosity.model=morris"])


def test_error_names_the_line_of_the_key(tmp_path):
    path = tmp_path / "case.yaml"
    path.write_text(DAM.replace("time: {end: 0.5}", "time: {end: -0.5}"))
    line = 1 + DAM.splitlines().index("time: {end: 0.5}")
    with pytest.raises(ConfigError, match=rf"case.yaml:{line}: time.end: expected a positive number, got -0.5"):
        load_case(path)


@pytest.mark.parametrize(
    "args, fragment",
    [
        (
            ["--set", "geometry.fluid.3.lo=[0, 0]"],
            "--set geometry.fluid.3.lo: 'geometry.fluid.3' needs an index below 1",
        ),
        (["--set", "time.end"], "--set time.end: expected KEY=VALUE"),
        (["--set", "viscosity.alpha=-1"], "viscosity.alpha: expected a number >= 0, got -1.0"),
    ],
)
def test_cli_reports_bad_overrides_without_traceback(args, fragment):
    res = subprocess.run(
        [sys.executable, "-m", "taichi_sph", "check", str(CASES / "dam_break.yaml"), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert res.returncode == 1
    assert fragment in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_a_case_too_big_for_the_machine_stops_in_one_line_before_allocating(tmp_path):
    for command in (["check"], ["run", "--out", str(tmp_path / "run")]):
        res = subprocess.run(
            [
                sys.executable,
                "-m",
                "taichi_sph",
                *command,
                str(CASES / "dam_break.yaml"),
                "--set",
                "params.a_over_dx=1e6",
            ],
            capture_output=True,
            text=True,
            cwd=ROOT,
            timeout=120,
        )
        assert res.returncode == 1 and "Traceback" not in res.stderr
        assert len(res.stderr.strip().splitlines()) == 1
        assert "about 2e+12 particles" in res.stderr and "GiB available" in res.stderr
        assert all(line.startswith("[Taichi]") for line in res.stdout.splitlines())  # nothing before it
    assert not (tmp_path / "run").exists()


def test_unwritable_run_folder_is_an_error_before_the_run(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")  # a folder cannot be made below a file (even by root)
    res = subprocess.run(
        [sys.executable, "-m", "taichi_sph", "run", str(CASES / "dam_break.yaml"), "--out", str(blocker / "run")],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert res.returncode == 1 and "cannot write the run folder" in res.stderr and "Traceback" not in res.stderr
