"""Poiseuille or Couette start-up between plates at y = 0 and L (periodic in x): the mean u of each particle row
against the series solution; error = max |u - u_exact| / u_max. Writes channel.csv (t, error) and the final
profile in profile.csv."""

from dataclasses import dataclass
from typing import Annotated as A
from typing import Literal, Optional

import numpy as np

from .. import output, references
from ..particles import FLUID
from .base import binned_means


@dataclass
class Spec:
    flow: A[Literal["poiseuille", "couette"], "which start-up flow: body force gravity[0], or a moving wall"]
    L: A[float, "plate distance (m): plates at y = 0 and y = L"]


KEY = A[Optional[Spec], "profile against the Poiseuille/Couette series (channel.csv)"]
DEFAULT = None


def requires(cfg, physics):
    if physics.effective is None:
        return "needs a viscous model"
    if cfg.probes.channel.flow == "poiseuille" and not cfg.gravity:
        return "Poiseuille flow needs the body force (gravity: [F, 0])"
    if cfg.probes.channel.flow != "poiseuille" and not any(w.velocity for w in cfg.geometry.walls):
        return "Couette flow needs a wall block with a velocity"
    return None


class Probe:
    def __init__(self, cfg, solver, folder, resume):
        spec = cfg.probes.channel
        self.flow, self.L, self.dx = spec.flow, spec.L, cfg.dx
        self.nu = solver.physics.effective.nu
        if self.flow == "poiseuille":
            self.F = cfg.gravity[0]
            self.u_max = self.F * self.L**2 / (8.0 * self.nu)
        else:
            self.U = [w.velocity for w in cfg.geometry.walls if w.velocity][0][0]
            self.u_max = abs(self.U)
        self.folder = folder
        self.log = output.CsvLog(folder / "channel.csv", append=resume)
        self.errors = list(output.read_csv(folder / "channel.csv")["error"]) if resume else []
        self.profile = None

    def exact(self, y, t):
        if self.flow == "poiseuille":
            return references.poiseuille(y, t, self.F, self.nu, self.L)
        return references.couette(y, t, self.U, self.nu, self.L)

    def record(self, t, row, state):
        fluid = state["kind"] == FLUID
        y, u = state["pos"][fluid, 1], state["vel"][fluid, 0]
        n_rows = int(round(self.L / self.dx))
        count, means = binned_means(np.clip(np.floor(y / self.dx).astype(int), 0, n_rows - 1), n_rows, y, u)
        y_mean, u_mean = (m[count > 0] for m in means)
        u_exact = self.exact(y_mean, t)
        error = float(np.max(np.abs(u_mean - u_exact)) / self.u_max)
        self.errors.append(error)
        self.log.write(
            {
                "t": t,
                "error": error,
                "u_center": float(np.interp(0.5 * self.L, y_mean, u_mean)),
                "u_center_exact": float(self.exact(0.5 * self.L, t)),
            }
        )
        self.profile = (y_mean, u_mean, u_exact)

    def finish(self):
        self.log.close()
        y, u, exact = self.profile
        with open(self.folder / "profile.csv", "w") as f:
            f.write("y,u,u_exact\n" + "".join(f"{a:.8g},{b:.8g},{c:.8g}\n" for a, b, c in zip(y, u, exact)))
        return {
            "profile_error_final": self.errors[-1],
            "profile_error_max": float(np.max(self.errors[1:] or self.errors)),
            "u_max_exact": self.u_max,
        }
