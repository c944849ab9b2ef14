"""No input reaches a traceback: the shipped cases, each mutated at a random key (a key dropped, an unknown key
added, an item cut from a list, a value of another type, 0, -1, 1e300, inf, NaN, an empty list, a mapping where a
scalar goes, a 300-character string), go through what ``taichi-sph check`` does before it compiles (the loader with
its preconditions, the memory check, the scene). Each either loads or ends in one clean ConfigError line."""

import copy

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taichi_sph.case import load as load_case
from taichi_sph.config import ConfigError
from taichi_sph.scene import build, check_memory

from conftest import CASES

SHIPPED = {path.name: yaml.safe_load(path.read_text()) for path in sorted(CASES.glob("*.yaml"))}
VALUES = [0, -1, 1e300, float("inf"), float("nan"), [], {}, "x" * 300, True, "abc", [1.0], [1e300, 1e300], {"a": 1}]


def key_paths(node, prefix=()):
    """Every key path of a raw case, mappings and lists alike."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        yield prefix + (key,)
        yield from key_paths(value, prefix + (key,))


@st.composite
def mutated(draw):
    name = draw(st.sampled_from(sorted(SHIPPED)))
    raw = copy.deepcopy(SHIPPED[name])
    path = draw(st.sampled_from(list(key_paths(raw))))
    parent = raw
    for key in path[:-1]:
        parent = parent[key]
    change = draw(st.sampled_from(["drop", "unknown", "value"]))
    if change == "drop":
        del parent[path[-1]]
    elif change == "unknown" and isinstance(parent, dict):
        parent[f"{path[-1]}x"] = 1
    else:
        parent[path[-1]] = copy.deepcopy(draw(st.sampled_from(VALUES)))
    return name, raw


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """The shipped cases, which a mutated one may extend."""
    path = tmp_path_factory.mktemp("cases")
    for name, raw in SHIPPED.items():
        (path / name).write_text(yaml.safe_dump(raw))
    return path


@settings(
    max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(case=mutated())
def test_a_mutated_case_loads_or_says_what_is_wrong(case, folder):
    path = folder / "mutated.yaml"
    path.write_text(yaml.safe_dump(case[1]))
    try:
        cfg = load_case(path)
        check_memory(cfg)
        build(cfg)
    except ConfigError as err:
        assert "\n" not in str(err) and str(err).startswith(str(path))


def test_an_unreadable_base_case_is_a_clean_error(tmp_path):
    (tmp_path / "case.yaml").write_text(f"extends: {'x' * 300}.yaml\n")
    try:
        load_case(tmp_path / "case.yaml")
    except ConfigError as err:
        assert "extends: cannot read" in str(err) and "File name too long" in str(err)
    else:
        raise AssertionError("loaded")
