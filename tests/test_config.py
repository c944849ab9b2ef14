"""Case loading: typed validation with key paths, did-you-mean, --set overrides, params expressions."""

import pytest

from taichi_sph.case import load as load_case
from taichi_sph import config
from taichi_sph.config import ConfigError

from conftest import CASES


def raw_dam_break():
    return config.load_raw(CASES / "dam_break.yaml")


def error_of(raw) -> str:
    with pytest.raises(ConfigError) as info:
        config.from_raw(raw)
    return str(info.value)


def test_every_shipped_case_loads():
    for path in sorted(CASES.glob("*.yaml")):
        cfg = load_case(path)
        assert cfg.name == path.stem


def test_params_expressions_and_overrides():
    cfg = load_case(CASES / "dam_break.yaml", ["params.a=0.0572", "time.end=0.1", "viscosity.alpha=0.01"])
    assert cfg.geometry.tank.hi == pytest.approx([4 * 0.0572, 4 * 0.0572])
    assert cfg.dx == pytest.approx(0.0572 / cfg.params["a_over_dx"])
    assert cfg.time.end == 0.1 and cfg.viscosity.params.alpha == 0.01


def test_resolved_config_round_trips():
    cfg = load_case(CASES / "dam_break.yaml")
    again = config.from_raw(config.to_dict(cfg))
    assert again == cfg


def test_unknown_key_suggests_spelling():
    raw = raw_dam_break()
    raw["time"]["ennd"] = 1.0
    assert "time.ennd: unknown key (did you mean 'end'?)" in error_of(raw)
    raw = raw_dam_break()
    raw["viscosity"]["alpah"] = 0.1
    assert "viscosity.alpah: unknown key (did you mean 'alpha'?)" in error_of(raw)


@pytest.mark.parametrize(
    "path, value, expected",
    [
        (("time", "end"), "soon", "time.end: 'soon' is not a number"),
        (("time", "end"), -1.0, "time.end: expected a positive number"),
        (("dim",), 4, "dim: expected 2 or 3"),
        (("kernel", "type"), "wendland", "kernel.type: expected one of"),
        (("viscosity", "model"), "morriss", "unknown viscous model 'morriss'"),
        (("viscosity", "alpha"), -0.1, "viscosity.alpha: expected a number >= 0"),
        (("gravity",), [0.0, -9.81, 0.0], "gravity: expected 2 components"),
        (("geometry", "fluid"), [], "geometry.fluid: the case has no fluid block"),
        (("walls", "slip"), True, "walls.slip: expected one of 'no_slip', 'free_slip'"),
        (("dx",), "a / b", "'b' is not a name in params"),
    ],
)
def test_bad_values_name_the_key_path(path, value, expected):
    raw = raw_dam_break()
    node = raw
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    assert expected in error_of(raw)


def test_missing_required_key():
    raw = raw_dam_break()
    del raw["fluid"]["c0"]
    assert "fluid.c0: missing required key" in error_of(raw)


def test_set_needs_key_value():
    with pytest.raises(ConfigError, match="expected KEY=VALUE"):
        config.apply_override({}, "time.end")
    with pytest.raises(ConfigError, match=r"--set viscosity: the value '\{model: morris' is not valid YAML"):
        config.apply_override({}, "viscosity={model: morris")


def test_the_docs_tables_are_generated_from_the_config_types_and_registries():
    import sys

    sys.path.insert(0, str(CASES.parent / "tools"))
    from config_reference import TABLES, with_tables

    for path in {where for where, _ in TABLES.values()}:
        text = (CASES.parent / path).read_text()
        assert text == with_tables(path, text), "run: python tools/config_reference.py --write"
    guide = (CASES.parent / "docs" / "guide.md").read_text()
    for key in ("fluid.c0", "viscosity.bulk.kappa", "viscosity (morris).nu", "output.vtk"):
        assert f"`{key}`" in guide


def test_extends_merges_over_the_base_case():
    cfg = load_case(CASES / "stress_dam_break_mg.yaml")
    assert cfg.viscosity.model == "monaghan_gingold" and cfg.viscosity.params.nu == 1e-6  # replaced, not merged
    base = load_case(CASES / "stress_dam_break_alpha.yaml")
    assert cfg.geometry.tank.hi == base.geometry.tank.hi and not cfg.geometry.tank.open_top  # merged key by key
    assert cfg.kernel == load_case(CASES / "dam_break.yaml").kernel  # inherited through two levels
    assert cfg.time.end == pytest.approx(8 / (9.81 / cfg.params["a"]) ** 0.5)  # t sqrt(g/a) = 8
