"""Running a shipped case from a test, quietly, in a temporary folder."""

import numpy as np

from taichi_sph.case import load as load_case
from taichi_sph.runner import run

from conftest import CASES


def run_case(name: str, tmp_path, *overrides):
    cfg = load_case(CASES / f"{name}.yaml", list(overrides))
    return run(cfg, tmp_path / name, echo=lambda *a: None)


def final_state(result):
    return dict(np.load(result.folder / "snapshots" / "final.npz"))
