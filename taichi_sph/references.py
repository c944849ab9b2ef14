"""Shipped reference data (taichi_sph/data, sources in each file's first line) and comparisons against it."""
from pathlib import Path

import numpy as np

from .output import read_csv

DATA = Path(__file__).parent / "data"
MARTIN_MOYCE_FRONT = DATA / "martin_moyce_1952_n2eq2_a2.25in_front_table2.csv"
KOSHIZUKA_OKA_FRONT = DATA / "koshizuka_oka_1996_front_experiment.csv"


def front_reference(path: Path = MARTIN_MOYCE_FRONT):
    d = read_csv(path)
    return d["T"], d["Z"]


def front_errors(T_sim, Z_sim, T_max: float = 2.5, path: Path = MARTIN_MOYCE_FRONT) -> dict:
    """Relative error |Z_sim - Z_ref| / Z_ref at the reference times 0 < T <= T_max (simulation interpolated)."""
    T_ref, Z_ref = front_reference(path)
    keep = (T_ref > 0) & (T_ref <= T_max) & (T_ref <= np.max(T_sim))
    err = np.abs(np.interp(T_ref[keep], T_sim, Z_sim) - Z_ref[keep]) / Z_ref[keep]
    return {"front_error_mean": float(err.mean()) if err.size else None,
            "front_error_max": float(err.max()) if err.size else None,
            "front_points_compared": int(err.size)}
