"""No input reaches a traceback: the shipped cases, each mutated at a random key (``tools/fuzz.py``: a key dropped,
an unknown key added, an item cut from a list, a value of another type, 0, -1, 1e300, inf, NaN, an empty list, a
mapping where a scalar goes, a 300-character string, at a key of the case or any key of the schema), go through
what ``taichi-sph check`` does before it compiles (the loader with its preconditions, the memory check, the scene).
Each either loads or ends in one clean ConfigError line that names the case file."""

import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taichi_sph.case import load as load_case
from taichi_sph.config import ConfigError

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))
from fuzz import mutate, outcome, shipped_folder  # noqa: E402


@st.composite
def mutated(draw):
    return mutate(lambda options: draw(st.sampled_from(options)))


@pytest.fixture(scope="module")
def folder():
    return shipped_folder()


@settings(
    max_examples=250, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(case=mutated())
def test_a_mutated_case_loads_or_says_what_is_wrong(case, folder):
    got = outcome(case[1], folder)  # raises where the loader does not know the problem
    if isinstance(got, str):
        assert "\n" not in got and got.startswith(str(folder / "mutated.yaml"))


def test_an_unreadable_base_case_is_a_clean_error(tmp_path):
    (tmp_path / "case.yaml").write_text(f"extends: {'x' * 300}.yaml\n")
    try:
        load_case(tmp_path / "case.yaml")
    except ConfigError as err:
        assert "extends: cannot read" in str(err) and "File name too long" in str(err)
    else:
        raise AssertionError("loaded")
