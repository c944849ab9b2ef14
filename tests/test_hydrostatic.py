"""Water at rest stays at rest: hydrostatic pressure, no spurious flow, no wall crossing (2 s of physical time)."""

import math

import numpy as np

from taichi_sph.case import load as load_case
from taichi_sph.particles import FLUID
from taichi_sph.output import read_csv

from conftest import CASES
from helpers import final_state, run_case


def test_tank_at_rest_stays_hydrostatic(tmp_path):
    cfg = load_case(CASES / "hydrostatic_tank.yaml")
    H, g = cfg.params["H"], cfg.params["g"]
    result = run_case("hydrostatic_tank", tmp_path, "output.frame_interval=null")
    assert result.metrics["t_end"] >= 2.0
    s = final_state(result)
    fluid = s["kind"] == FLUID
    y, p = s["pos"][fluid, 1], s["p"][fluid]
    # pressure at the bottom (y = 0, the wall surface): least-squares line through the interior, away from
    # the kernel-truncated rows at the surface and the wall
    inner = (y > 0.2 * H) & (y < 0.8 * H)
    slope, p_bottom = np.polyfit(y[inner], p[inner], 1)
    rho_g_H = cfg.fluid.rho0 * g * H
    assert abs(p_bottom - rho_g_H) < 0.02 * rho_g_H
    assert abs(-slope - cfg.fluid.rho0 * g) < 0.02 * cfg.fluid.rho0 * g
    diag = read_csv(result.folder / "diagnostics.csv")
    assert diag["max_speed"].max() < 0.01 * math.sqrt(g * H)
    x = s["pos"][fluid]
    tank = cfg.geometry.tank
    assert np.all(x[:, 0] > tank.lo[0]) and np.all(x[:, 0] < tank.hi[0]) and np.all(x[:, 1] > tank.lo[1])
