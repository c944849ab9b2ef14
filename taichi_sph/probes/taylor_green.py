"""Taylor-Green vortex: velocity against v0(x) exp(-2 nu k^2 t) at the particles (nu: the model's shear
viscosity). L1 and Linf of | |v| - |v_exact| | over the exact maximum (PySPH's definition), and the decay rate of
the kinetic energy (exact 4 nu k^2) fitted over the run."""

import math
from typing import Annotated as A

import numpy as np

from ..particles import FLUID
from .base import AgainstExactFlow

KEY = A[bool, "velocity errors and decay rate against the exact vortex (taylor_green.csv)"]
DEFAULT = False


def requires(cfg, physics):
    if cfg.initial.type != "taylor_green" or physics.effective is None:
        return "needs initial.type: taylor_green and a viscous model"
    return None


class Probe(AgainstExactFlow):
    def __init__(self, cfg, solver, folder, resume):
        lo, hi = solver.domain
        self.k, self.lo, self.U = 2.0 * math.pi / (hi[0] - lo[0]), lo, cfg.initial.U
        super().__init__(folder / "taylor_green.csv", resume, 2.0 * solver.physics.effective.nu * self.k**2)

    def error(self, t, state):
        fluid = state["kind"] == FLUID
        x = state["pos"][fluid] - self.lo
        decay = math.exp(-self.rate * t)
        u = -self.U * np.cos(self.k * x[:, 0]) * np.sin(self.k * x[:, 1]) * decay
        v = self.U * np.sin(self.k * x[:, 0]) * np.cos(self.k * x[:, 1]) * decay
        return np.abs(np.linalg.norm(state["vel"][fluid], axis=1) - np.hypot(u, v)) / (self.U * decay)
