"""Arnold-Beltrami-Childress flow: velocity against u0(x) exp(-nu k^2 t) at the particles (nu: the model's shear
viscosity; the flow is an exact solution of the incompressible Navier-Stokes equations, its advection a gradient).
L1 and Linf of |v - v_exact| over the exact field's largest |v|, and the decay rate of the kinetic energy (exact
2 nu k^2) fitted over the run."""

import math
from typing import Annotated as A

import numpy as np

from ..initial import abc_flow
from ..particles import FLUID
from .base import growth_rate, log_with_rows

KEY = A[bool, "velocity errors and decay rate against the exact ABC flow (abc_flow.csv)"]
DEFAULT = False


def requires(cfg, physics):
    if cfg.initial.type != "abc_flow" or physics.effective is None:
        return "needs initial.type: abc_flow and a viscous model"
    return None


class Probe:
    def __init__(self, cfg, solver, folder, resume):
        lo, hi = solver.domain
        self.k, self.lo, self.abc = 2.0 * math.pi / (hi[0] - lo[0]), lo, abc_flow.coefficients(cfg)
        self.rate = solver.physics.effective.nu * self.k**2
        self.log, self.rows = log_with_rows(folder / "abc_flow.csv", resume)
        self.scale = None  # the exact field's largest |v| at t = 0 on the particles

    def record(self, t, row, state):
        fluid = state["kind"] == FLUID
        exact = abc_flow.velocity(state["pos"][fluid] - self.lo, self.k, self.abc)
        if self.scale is None:
            self.scale = float(np.linalg.norm(exact, axis=1).max())
        decay = math.exp(-self.rate * t)
        err = np.linalg.norm(state["vel"][fluid] - exact * decay, axis=1) / (self.scale * decay)
        entry = {"t": t, "l1": float(err.mean()), "linf": float(err.max()), "kinetic": row["kinetic"]}
        self.rows.append(entry)
        self.log.write(entry)

    def finish(self):
        self.log.close()
        t = np.array([r["t"] for r in self.rows])
        e = np.array([r["kinetic"] for r in self.rows])
        fitted = -0.5 * growth_rate(t, e)
        return {
            "l1_velocity_error": self.rows[-1]["l1"],
            "linf_velocity_error": self.rows[-1]["linf"],
            "decay_rate_fitted": float(fitted),
            "decay_rate_exact": self.rate,
            "decay_rate_relative_error": float(abs(fitted - self.rate) / self.rate),
        }
