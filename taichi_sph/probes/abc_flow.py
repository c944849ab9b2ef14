"""Arnold-Beltrami-Childress flow: velocity against u0(x) exp(-nu k^2 t) at the particles (nu: the model's shear
viscosity; the flow is an exact solution of the incompressible Navier-Stokes equations, its advection a gradient).
L1 and Linf of |v - v_exact| over the exact field's largest |v|, and the decay rate of the kinetic energy (exact
2 nu k^2) fitted over the run."""

import math
from typing import Annotated as A

import numpy as np

from ..initial import abc_flow
from ..particles import FLUID
from .base import AgainstExactFlow

KEY = A[bool, "velocity errors and decay rate against the exact ABC flow (abc_flow.csv)"]
DEFAULT = False


def requires(cfg, physics):
    if cfg.initial.type != "abc_flow" or physics.effective is None:
        return "needs initial.type: abc_flow and a viscous model"
    return None


class Probe(AgainstExactFlow):
    def __init__(self, cfg, solver, folder, resume):
        lo, hi = solver.domain
        self.k, self.lo, self.abc = 2.0 * math.pi / (hi[0] - lo[0]), lo, abc_flow.coefficients(cfg)
        super().__init__(folder / "abc_flow.csv", resume, solver.physics.effective.nu * self.k**2)
        self.scale = None  # the exact field's largest |v| at t = 0 on the particles

    def error(self, t, state):
        fluid = state["kind"] == FLUID
        exact = abc_flow.velocity(state["pos"][fluid] - self.lo, self.k, self.abc)
        if self.scale is None:
            self.scale = float(np.linalg.norm(exact, axis=1).max())
        decay = math.exp(-self.rate * t)
        return np.linalg.norm(state["vel"][fluid] - exact * decay, axis=1) / (self.scale * decay)
