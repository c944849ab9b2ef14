"""The same code on a GPU backend: a 20-step dam break and a 20-step Taylor-Green on Vulkan (in CI Mesa's software
driver, which compiles the SPIR-V a GPU would get) agree with the CPU run to f32 round-off; f64 on a backend
without 64-bit floats is one clear line."""
import os
import subprocess
import sys

import numpy as np
import pytest

from taichi_sph import backend, config
from taichi_sph.runner import make_solver

from conftest import CASES, ROOT


def twenty_steps(case, overrides, arch):
    cfg = config.load(CASES / f"{case}.yaml", overrides + [f"arch={arch}"])
    _, solver = make_solver(cfg)
    for _ in range(20):
        solver.step()
    return solver.checkpoint(), solver.diagnostics()


def vulkan_or_skip():
    try:
        backend.init("vulkan", "f32")
    except backend.BackendError as err:
        if os.environ.get("TAICHI_SPH_REQUIRE_VULKAN"):
            raise
        pytest.skip(str(err))


@pytest.mark.parametrize("case, overrides", [("dam_break", ["params.a_over_dx=12"]),
                                             ("taylor_green", ["params.nx=20"])])
def test_vulkan_run_agrees_with_the_cpu_run(case, overrides):
    vulkan_or_skip()
    (cpu, row_cpu), (gpu, row_gpu) = (twenty_steps(case, overrides, arch) for arch in ("cpu", "vulkan"))
    assert row_gpu["step"] == row_cpu["step"] == 20
    # f32 round-off, summed in another order, grows over 20 steps to ~1e-7 of the extent in position, ~1e-5 of
    # the top speed in velocity (measured 5e-8 and 1.5e-5); a missing or wrong term is O(1) off
    assert row_gpu["t"] == pytest.approx(row_cpu["t"], rel=1e-6)
    extent = np.ptp(cpu["pos"], axis=0).max()
    assert np.abs(gpu["pos"] - cpu["pos"]).max() < 1e-6 * extent
    assert np.abs(gpu["vel"] - cpu["vel"]).max() < 1e-4 * np.abs(cpu["vel"]).max()
    assert np.abs(gpu["rho"] - cpu["rho"]).max() < 1e-6 * np.abs(cpu["rho"]).max()
    for key in ("kinetic", "internal", "budget"):  # compensated f32 sums on Vulkan, f64 on the CPU
        assert row_gpu[key] == pytest.approx(row_cpu[key], rel=1e-5, abs=1e-6 * abs(row_cpu["budget"])), key


def test_f64_on_a_backend_without_it_is_one_clear_line(tmp_path):
    vulkan_or_skip()
    res = subprocess.run([sys.executable, "-m", "taichi_sph", "run", str(CASES / "dam_break.yaml"), "--arch", "vulkan",
                          "--set", "precision=f64", "--out", str(tmp_path / "run")],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert res.returncode == 1
    assert "Traceback" not in res.stderr
    assert res.stderr.strip().splitlines() == ["taichi-sph: error: precision f64: the vulkan backend has no 64-bit "
                                               "floats; use precision: f32 (or arch: cpu)"]
    assert not (tmp_path / "run").exists()
