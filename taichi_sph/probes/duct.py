"""Poiseuille start-up in a square duct 0 <= y, z <= a along x (periodic), driven by the body force gravity[0]:
the mean u of each line of particles along x against the series solution (``references.duct``). The profile
error is max |u - u_exact| / u_max over the lines on the two centre planes (y = a / 2 and z = a / 2; u_max the
steady centre velocity), and the flow rate error |Q - Q_exact| / Q_exact, with Q = sum_i u_i V_i / (the duct's
length). Writes duct.csv (t, both errors) and the final centre-plane profiles in profile.csv."""

from dataclasses import dataclass
from typing import Annotated as A
from typing import Optional

import numpy as np

from .. import output, references
from ..particles import FLUID
from .base import binned_means


@dataclass
class Spec:
    a: A[float, "the duct's side (m): walls at y = 0, a and z = 0, a"]


KEY = A[Optional[Spec], "profile and flow rate against the square duct's series (duct.csv)"]
DEFAULT = None


def requires(cfg, physics):
    if physics.effective is None:
        return "needs a viscous model"
    if cfg.dim != 3 or not cfg.gravity or not cfg.gravity[0]:
        return "a 3-D duct driven along x by the body force (gravity: [F, 0, 0])"
    return None


class Probe:
    def __init__(self, cfg, solver, folder, resume):
        self.a, self.dx, self.F = cfg.probes.duct.a, cfg.dx, cfg.gravity[0]
        self.nu = solver.physics.effective.nu
        lo, hi = solver.domain
        self.length = hi[0] - lo[0]
        self.u_max = references.duct([0.5 * self.a], [0.5 * self.a], np.inf, self.F, self.nu, self.a)[0][0]
        self.folder = folder
        self.log = output.CsvLog(folder / "duct.csv", append=resume)
        self.rows = list(output.read_csv(folder / "duct.csv")["profile_error"]) if resume else []
        self.profile = None

    def record(self, t, row, state):
        fluid = state["kind"] == FLUID
        pos, u = state["pos"][fluid], state["vel"][fluid, 0]
        cells = int(round(self.a / self.dx))
        j, k = (np.clip(np.floor(pos[:, d] / self.dx).astype(int), 0, cells - 1) for d in (1, 2))
        line = j * cells + k  # the line of particles along x through (j, k)
        count, mean = binned_means(line, cells * cells, pos[:, 1], pos[:, 2], u)
        middle = cells // 2
        centre = (count > 0) & (
            (np.arange(cells * cells) // cells == middle) | (np.arange(cells * cells) % cells == middle)
        )
        y, z, u_line = (m[centre] for m in mean)
        u_exact, q_exact = references.duct(y, z, t, self.F, self.nu, self.a)
        volume = state["mass"][fluid] / state["rho"][fluid]
        q = float(np.sum(u * volume)) / self.length
        entry = {
            "t": t,
            "profile_error": float(np.max(np.abs(u_line - u_exact)) / self.u_max),
            "flow_rate_error": abs(q - q_exact) / q_exact if q_exact > 0 else 0.0,
        }
        self.rows.append(entry["profile_error"])
        self.log.write(entry)
        self.profile, self.last = (y, z, u_line, u_exact), entry

    def finish(self):
        self.log.close()
        y, z, u, exact = self.profile
        with open(self.folder / "profile.csv", "w") as f:
            f.write(
                "y,z,u,u_exact\n" + "".join(f"{a:.8g},{b:.8g},{c:.8g},{d:.8g}\n" for a, b, c, d in zip(y, z, u, exact))
            )
        return {
            "profile_error_final": self.last["profile_error"],
            "profile_error_max": float(np.max(self.rows[1:] or self.rows)),
            "flow_rate_error_final": self.last["flow_rate_error"],
            "u_max_exact": float(self.u_max),
        }
