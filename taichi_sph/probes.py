"""Case probes: measurements a case asks for (``probes:`` in its YAML), each written to the run folder and
``metrics.json``. A probe is made with ``(cfg, solver, folder, resume)`` (on resume it reads back what the run
wrote so far), has ``record(t, row, state)`` (called at every diagnostics row, first at t = 0) and
``finish() -> dict`` (its metrics)."""
import json
import math

import numpy as np

from . import output, references
from .config import ConfigError
from .particles import FLUID


class FrontProbe:
    """Dam-break surge front: Z = (x_front - x_back) / a against T = t sqrt(2 |g| / a), written to front.csv."""

    def __init__(self, cfg, solver, folder, resume):
        self.a, self.half_dx = cfg.probes.front.a, 0.5 * cfg.dx  # the surface lies dx/2 beyond the last centre
        self.x0 = min(b.lo[0] for b in cfg.geometry.fluid)
        g = np.linalg.norm(cfg.gravity) if cfg.gravity else 0.0
        if g == 0:
            raise ConfigError("probes.front: the surge-front probe needs gravity")
        self.scale = math.sqrt(2.0 * g / self.a)
        self.log = output.CsvLog(folder / "front.csv", append=resume)
        self.T, self.Z = [], []
        if resume and (folder / "front.csv").is_file():
            old = output.read_csv(folder / "front.csv")
            self.T, self.Z = list(old["T"]), list(old["Z"])

    def record(self, t, row, state):
        x_front = float(state["pos"][state["kind"] == FLUID, 0].max()) + self.half_dx
        T, Z = t * self.scale, (x_front - self.x0) / self.a
        self.T.append(T)
        self.Z.append(Z)
        self.log.write({"t": t, "x_front": x_front, "T": T, "Z": Z})

    def finish(self):
        self.log.close()
        return references.front_errors(np.array(self.T), np.array(self.Z))


class ExtensionalProbe:
    """Free extensional patch u = A0 x, v = -A0 y (Colagrossi et al. 2011; seed section 5), measured at t = 0:
    the exact viscous force is 0 and the exact dissipation 2 mu int D:D = 4 mu A0^2 |Omega|. Records the SPH
    dissipation power against it, and max |a_visc| (singular near the free surface, O(mu A0 / h))."""

    def __init__(self, cfg, solver, folder, resume):
        if solver.effective is None:
            raise ConfigError("probes.extensional: the patch needs a viscous model")
        self.A0 = cfg.initial.U
        self.area = sum(float(np.prod(np.subtract(b.hi, b.lo))) for b in cfg.geometry.fluid)
        self.eff, self.h, self.dx = solver.effective, cfg.h, cfg.dx
        self.metrics = None
        if resume:  # measured at t = 0 by the first part of the run
            old = json.loads((folder / "metrics.json").read_text())
            self.metrics = {k: v for k, v in old.items() if k.startswith(("dissipation_", "max_viscous"))}

    def record(self, t, row, state):
        if self.metrics is not None:
            return
        exact = -4.0 * self.eff.mu * self.A0**2 * self.area
        acc = np.linalg.norm(state["acc"][state["kind"] == FLUID], axis=1)
        self.metrics = {
            "dissipation_sph": row["dissipation_power"], "dissipation_exact": exact,
            "dissipation_ratio": row["dissipation_power"] / exact,
            "max_viscous_acceleration": float(acc.max()),
            "max_viscous_acceleration_times_h": float(acc.max()) * self.h / (self.eff.nu * self.A0),
        }

    def finish(self):
        return self.metrics or {}


class AcousticDecayProbe:
    """Standing acoustic wave in a periodic box: the wave energy E = E_kin + E_int decays as exp(-2 Gamma t) with
    Gamma = (lambda + 2 mu) k^2 / (2 rho0); Gamma is fitted from log E over the run."""

    def __init__(self, cfg, solver, folder, resume):
        if solver.effective is None or cfg.initial.type != "acoustic_wave":
            raise ConfigError("probes.acoustic_decay: needs a viscous model and initial.type: acoustic_wave")
        lo, hi = solver.domain
        k = 2.0 * math.pi / (hi[0] - lo[0])
        eff = solver.effective
        self.expected = (eff.lam + 2.0 * eff.mu) * k**2 / (2.0 * cfg.fluid.rho0)
        self.t, self.E = [], []
        if resume:
            old = output.read_csv(folder / "diagnostics.csv")
            self.t, self.E = list(old["t"]), list(old["kinetic"] + old["internal"])

    def record(self, t, row, state):
        self.t.append(t)
        self.E.append(row["kinetic"] + row["internal"])

    def finish(self):
        t, E = np.array(self.t), np.array(self.E)
        rate = -0.5 * np.polyfit(t, np.log(E), 1)[0]
        return {"gamma_measured": float(rate), "gamma_expected": float(self.expected),
                "gamma_relative_error": float(abs(rate - self.expected) / self.expected)}


PROBES = {"front": FrontProbe, "extensional": ExtensionalProbe, "acoustic_decay": AcousticDecayProbe}


def make_probes(cfg, solver, folder, resume: bool = False):
    return [PROBES[name](cfg, solver, folder, resume) for name in PROBES if getattr(cfg.probes, name)]
