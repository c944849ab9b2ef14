"""Dam-break surge front: Z = (x_front - x_back) / a against T = n t sqrt(|g| / a) (Martin & Moyce 1952), with
n^2 = column height / a from the geometry, written to front.csv. The experiments shipped are for n^2 = 2 (a column
twice as high as wide); for another n the errors against them are null. The front (the largest x of a fluid
particle) is found on the device: a diagnostics row reads one number, not the state."""

import math
from dataclasses import dataclass
from typing import Annotated as A
from typing import Optional

import numpy as np
import taichi as ti

from .. import output, references
from ..particles import FLUID


@dataclass
class Spec:
    a: A[float, "column width (m): Z = x_front / a, T = n t sqrt(g / a), n^2 = column height / a"]


KEY = A[Optional[Spec], "dam-break surge front in front.csv, errors against Martin & Moyce"]
DEFAULT = None


def requires(cfg, physics):
    return None if physics.has("gravity") else "the surge-front probe needs gravity"


@ti.data_oriented
class Probe:
    def __init__(self, cfg, solver, folder, resume):
        self.a, self.half_dx = cfg.probes.front.a, 0.5 * cfg.dx  # the surface lies dx/2 beyond the last centre
        self.x0 = min(b.lo[0] for b in cfg.geometry.fluid)
        g = np.linalg.norm(cfg.gravity)
        column = cfg.geometry.fluid[0]
        self.n2 = (column.hi[1] - column.lo[1]) / self.a
        self.scale = math.sqrt(self.n2 * g / self.a)
        self.log = output.CsvLog(folder / "front.csv", append=resume)
        self.p = solver.p
        self.furthest = ti.field(solver.p.dtype, ())
        self.T, self.Z = [], []
        if resume and (folder / "front.csv").is_file():
            old = output.read_csv(folder / "front.csv")
            self.T, self.Z = list(old["T"]), list(old["Z"])

    @ti.kernel
    def _find_front(self):
        self.furthest[None] = -math.inf
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                ti.atomic_max(self.furthest[None], self.p.pos[i][0])

    def record(self, t, row, state):
        self._find_front()
        x_front = float(self.furthest[None]) + self.half_dx
        T, Z = t * self.scale, (x_front - self.x0) / self.a
        self.T.append(T)
        self.Z.append(Z)
        self.log.write({"t": t, "x_front": x_front, "T": T, "Z": Z})

    def live(self) -> dict:
        return {"front Z": self.Z[-1]} if self.Z else {}

    def finish(self):
        self.log.close()
        T, Z = np.array(self.T), np.array(self.Z)
        if abs(self.n2 - references.FRONT_N2) > 1e-6:  # no experiment for this column
            return {
                "front_error_mean": None,
                "front_error_max": None,
                "front_points_compared": 0,
                "front_error_mean_koshizuka_oka": None,
                "front_error_max_koshizuka_oka": None,
                "front_n2": self.n2,
            }
        ko = references.front_errors(T, Z, path=references.KOSHIZUKA_OKA_FRONT)
        return {
            **references.front_errors(T, Z),
            "front_error_mean_koshizuka_oka": ko["front_error_mean"],
            "front_error_max_koshizuka_oka": ko["front_error_max"],
            "front_n2": self.n2,
        }
