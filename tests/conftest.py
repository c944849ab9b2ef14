from pathlib import Path

import pytest
import taichi as ti

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


@pytest.fixture
def taichi_cpu():
    """A fresh Taichi runtime on the CPU (f64) for tests that drive kernels directly."""
    ti.init(arch=ti.cpu, default_fp=ti.f64, log_level=ti.WARN, offline_cache=True)
    yield
    ti.reset()
