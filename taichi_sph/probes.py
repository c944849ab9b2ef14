"""Case probes: measurements a case asks for (``probes:`` in its YAML), each written to the run folder and
``metrics.json``. A probe states what a case must have for it (``requires(cfg)``: the problem, or None; checked
when the case is loaded, see ``check``), is made with ``(cfg, solver, folder, resume)`` (on resume it reads back
what the run wrote so far), has ``record(t, row, state)`` (called at every diagnostics row, first at t = 0) and
``finish() -> dict`` (its metrics)."""

import json
import math

import numpy as np
import taichi as ti

from . import output, references
from .body_force import exact_flow
from .config import ConfigError
from .gauges import Gauges, SurfaceLines
from .particles import FLUID
from .resolved import fluid_span, resolve


@ti.data_oriented
class FrontProbe:
    """Dam-break surge front: Z = (x_front - x_back) / a against T = n t sqrt(|g| / a) (Martin & Moyce 1952), with
    n^2 = column height / a from the geometry, written to front.csv. The experiments shipped are for n^2 = 2 (a
    column twice as high as wide); for another n the errors against them are null. The front (the largest x of a
    fluid particle) is found on the device: a diagnostics row reads one number, not the state."""

    @staticmethod
    def requires(cfg):
        return None if cfg.gravity and any(cfg.gravity) else "the surge-front probe needs gravity"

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


class ExtensionalProbe:
    """Free extensional patch u = A0 x, v = -A0 y (Colagrossi et al. 2011; seed section 5), measured at t = 0:
    the exact viscous force is 0 and the exact dissipation 2 mu int D:D = 4 mu A0^2 |Omega|. Records the SPH
    dissipation power against it, and max |a_visc| (singular near the free surface, O(mu A0 / h))."""

    @staticmethod
    def requires(cfg):
        return None if resolve(cfg).effective is not None else "the patch needs a viscous model"

    def __init__(self, cfg, solver, folder, resume):
        self.A0 = cfg.initial.U
        self.area = sum(float(np.prod(np.subtract(b.hi, b.lo))) for b in cfg.geometry.fluid)
        self.eff, self.h, self.dx = solver.physics.effective, cfg.h, cfg.dx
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
            "dissipation_sph": row["dissipation_power"],
            "dissipation_exact": exact,
            "dissipation_ratio": row["dissipation_power"] / exact,
            "max_viscous_acceleration": float(acc.max()),
            "max_viscous_acceleration_times_h": float(acc.max()) * self.h / (self.eff.nu * self.A0),
        }

    def finish(self):
        return self.metrics or {}


class AcousticDecayProbe:
    """Standing acoustic wave, one wavelength across the fluid (a periodic box, or between walls): the wave energy
    E = E_kin + E_int decays as exp(-2 Gamma t) with Gamma = (lambda + 2 mu) k^2 / (2 rho0); Gamma is fitted from
    log E over the run."""

    @staticmethod
    def requires(cfg):
        if resolve(cfg).effective is None or cfg.initial.type != "acoustic_wave":
            return "needs a viscous model and initial.type: acoustic_wave"
        return None

    def __init__(self, cfg, solver, folder, resume):
        lo, hi = fluid_span(cfg)
        k = 2.0 * math.pi / (hi - lo)
        eff = solver.physics.effective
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
        rate = -0.5 * growth_rate(t, E)
        return {
            "gamma_measured": float(rate),
            "gamma_expected": float(self.expected),
            "gamma_relative_error": float(abs(rate - self.expected) / self.expected),
        }


class ChannelProbe:
    """Poiseuille or Couette start-up between plates at y = 0 and L (periodic in x): the mean u of each particle
    row against the series solution; error = max |u - u_exact| / u_max. Writes channel.csv (t, error) and the
    final profile in profile.csv."""

    @staticmethod
    def requires(cfg):
        if resolve(cfg).effective is None:
            return "needs a viscous model"
        if cfg.probes.channel.flow == "poiseuille" and not cfg.gravity:
            return "Poiseuille flow needs the body force (gravity: [F, 0])"
        if cfg.probes.channel.flow != "poiseuille" and not any(w.velocity for w in cfg.geometry.walls):
            return "Couette flow needs a wall block with a velocity"
        return None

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
        rows = np.clip(np.floor(y / self.dx).astype(int), 0, int(round(self.L / self.dx)) - 1)
        count = np.bincount(rows)
        keep = count > 0
        y_mean = (np.bincount(rows, y) / np.maximum(count, 1))[keep]
        u_mean = (np.bincount(rows, u) / np.maximum(count, 1))[keep]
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


class TaylorGreenProbe:
    """Taylor-Green vortex: velocity against v0(x) exp(-2 nu k^2 t) at the particles (nu: the model's shear
    viscosity). L1 and Linf of | |v| - |v_exact| | over the exact maximum (PySPH's definition), and the decay rate
    of the kinetic energy (exact 4 nu k^2) fitted over the run."""

    @staticmethod
    def requires(cfg):
        if cfg.initial.type != "taylor_green" or resolve(cfg).effective is None:
            return "needs initial.type: taylor_green and a viscous model"
        return None

    def __init__(self, cfg, solver, folder, resume):
        lo, hi = solver.domain
        self.k, self.lo, self.U = 2.0 * math.pi / (hi[0] - lo[0]), lo, cfg.initial.U
        self.rate = 2.0 * solver.physics.effective.nu * self.k**2
        self.log, self.rows = _log_with_rows(folder / "taylor_green.csv", resume)

    def record(self, t, row, state):
        fluid = state["kind"] == FLUID
        x = state["pos"][fluid] - self.lo
        decay = math.exp(-self.rate * t)
        u = -self.U * np.cos(self.k * x[:, 0]) * np.sin(self.k * x[:, 1]) * decay
        v = self.U * np.sin(self.k * x[:, 0]) * np.cos(self.k * x[:, 1]) * decay
        err = np.abs(np.linalg.norm(state["vel"][fluid], axis=1) - np.hypot(u, v)) / (self.U * decay)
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


class ChannelDecayProbe:
    """The decelerating channel (``body_force: {type: decelerating_channel}``) measured in ``interior``, over the fluid
    particles there, written to channel_decay.csv:

    - the kinetic energy E against E_exact, the same sum with the exact velocity at the same particles, and the L2
      velocity error |v - v_exact| / |v_exact|;
    - the decay rate of E (exact 2 nu alpha^2 k^2): the exact rate less the fitted slope of log(E / E_exact), which
      leaves out the jumps of E as particles enter and leave the interior (the plain fit of log E is
      ``decay_rate_direct``);
    - the second viscosity the pressure shows. The flow's lambda' enters through (nu + lambda') grad(div v), a
      gradient: a model whose lambda'_m differs moves the pressure, p - p_exact = rho (lambda'_m - lambda') div v,
      and hardly the decay. So lambda'_m / nu is measured by least squares of p - p_exact against rho div v_exact
      (rows of the second half of the run, past the acoustic adjustment): ``second_viscosity_ratio``, beside the
      model's (``_model``) and the flow's sigma (``_flow``)."""

    @staticmethod
    def requires(cfg):
        return None if cfg.body_force is not None else "needs body_force (type: decelerating_channel)"

    def __init__(self, cfg, solver, folder, resume):
        self.flow, (self.lo, self.hi) = exact_flow(cfg), cfg.probes.channel_decay.interior
        self.pressure, eff = solver.eos.pressure, solver.physics.effective
        self.model_ratio = eff.lam / eff.mu if eff is not None and eff.mu > 0 else None
        self.log, self.rows = _log_with_rows(folder / "channel_decay.csv", resume)

    def record(self, t, row, state):
        x = state["pos"]
        inside = (state["kind"] == FLUID) & (x[:, 0] >= self.lo) & (x[:, 0] <= self.hi)
        x, v, m = x[inside], state["vel"][inside].astype(float), state["mass"][inside].astype(float)
        flow = self.flow
        u = flow.velocity(x[:, 0], x[:, 1], t)
        rho_exact = flow.density(x[:, 0])
        dp = self.pressure(state["rho"][inside].astype(float)) - self.pressure(rho_exact)
        bulk = rho_exact * flow.b * np.tanh(flow.b * x[:, 0]) * u  # rho div v = rho du/dx
        err = v.copy()
        err[:, 0] -= u
        entry = {
            "t": t,
            "kinetic": float(0.5 * np.sum(m * np.sum(v**2, axis=1))),
            "kinetic_exact": float(0.5 * np.sum(m * u**2)),
            "l2_velocity_error": float(np.sqrt(np.sum(err**2) / np.sum(u**2))),
            "pressure_error_rms": float(np.sqrt(np.mean(dp**2))),
            "dp_dot_bulk": float(np.sum(dp * bulk)),
            "bulk_sq": float(np.sum(bulk**2)),
            "particles": int(inside.sum()),
        }
        self.rows.append(entry)
        self.log.write(entry)

    def finish(self):
        self.log.close()
        col = {key: np.array([r[key] for r in self.rows]) for key in self.rows[0]}
        t, exact = col["t"], 2.0 * self.flow.decay
        rate = exact - growth_rate(t, col["kinetic"] / col["kinetic_exact"])
        late = t >= 0.5 * t[-1]
        slope = col["dp_dot_bulk"][late].sum() / col["bulk_sq"][late].sum()
        return {
            "decay_rate": float(rate),
            "decay_rate_exact": float(exact),
            "decay_rate_relative_error": float(abs(rate - exact) / exact),
            "decay_rate_direct": float(-growth_rate(t, col["kinetic"])),
            "l2_velocity_error": float(col["l2_velocity_error"][-1]),
            "l2_velocity_error_max": float(col["l2_velocity_error"].max()),
            "second_viscosity_ratio": float((self.flow.lam + slope) / self.flow.nu),
            "second_viscosity_ratio_model": self.model_ratio,
            "second_viscosity_ratio_flow": float(self.flow.lam / self.flow.nu),
        }


class EllipticalDropProbe:
    """Monaghan 1994 rotating-stretching drop: u = -A x, v = A y on a disc of radius R stays an ellipse with
    da/dt = -A a, dA/dt = A^2 (a^2 - b^2) / (a^2 + b^2), a b = R^2. Semi-axes measured as the extent of the fluid
    (+ dx/2) against this ODE (integrated with RK4)."""

    @staticmethod
    def requires(cfg):
        return None if cfg.initial.type == "elliptical_drop" else "needs initial.type: elliptical_drop"

    def __init__(self, cfg, solver, folder, resume):
        block = cfg.geometry.fluid[0]
        self.centre = 0.5 * (np.asarray(block.lo) + np.asarray(block.hi))
        self.R, self.A0 = 0.5 * (block.hi[0] - block.lo[0]), cfg.initial.U
        self.stretch = self.R / (self.R - 0.5 * cfg.dx)
        self.log = output.CsvLog(folder / "semi_axes.csv", append=resume)
        self.last = None

    def record(self, t, row, state):
        x = state["pos"][state["kind"] == FLUID] - self.centre
        a_sph, b_sph = np.abs(x[:, 0]).max() * self.stretch, np.abs(x[:, 1]).max() * self.stretch
        a, b = references.elliptical_drop(t, self.A0, self.R)
        self.last = {"t": t, "a": float(a_sph), "b": float(b_sph), "a_exact": a, "b_exact": b}
        self.log.write(self.last)

    def finish(self):
        self.log.close()
        m = self.last
        return {
            "semi_axis_a_error": abs(m["a"] - m["a_exact"]) / m["a_exact"],
            "semi_axis_b_error": abs(m["b"] - m["b_exact"]) / m["b_exact"],
            "semi_axis_error": max(
                abs(m["a"] - m["a_exact"]) / m["a_exact"], abs(m["b"] - m["b_exact"]) / m["b_exact"]
            ),
        }


class StandingWaveProbe:
    """Standing gravity wave: the kinetic-energy maxima (twice a period) decay like the mechanical energy,
    exp(-4 nu k^2 t) for a Newtonian fluid (Lighthill 1978; Colagrossi et al. 2013), k = 2 pi / wavelength: the
    irrotational wave dissipates 2 mu int |grad v|^2. Fits the decay rate of the maxima after the first period
    against 4 nu k^2 times the term's share of that dissipation (Effective.irrotational_share: Morris 1/2)."""

    @staticmethod
    def requires(cfg):
        if cfg.geometry.fluid[0].wave is None or resolve(cfg).effective is None:
            return "needs geometry.fluid.0.wave and a viscous model"
        return None

    def __init__(self, cfg, solver, folder, resume):
        block = cfg.geometry.fluid[0]
        k = 2.0 * math.pi / block.wave[1]
        g = abs(cfg.gravity[1]) if cfg.gravity else 0.0
        eff = solver.physics.effective
        self.expected = 4.0 * eff.nu * k**2 * eff.irrotational_share
        self.period = 2.0 * math.pi / math.sqrt(g * k * math.tanh(k * (block.hi[1] - block.lo[1])))
        self.t, self.E = [], []
        if resume:
            old = output.read_csv(folder / "diagnostics.csv")
            self.t, self.E = list(old["t"]), list(old["kinetic"])

    def record(self, t, row, state):
        self.t.append(t)
        self.E.append(row["kinetic"])

    def finish(self):
        t, E = np.array(self.t), np.array(self.E)
        peaks = [k for k in range(1, len(E) - 1) if E[k] >= E[k - 1] and E[k] > E[k + 1] and t[k] > self.period]
        out = {"energy_decay_expected": self.expected, "wave_period": self.period, "kinetic_peaks": len(peaks)}
        if len(peaks) >= 3:
            rate = -growth_rate(t[peaks], E[peaks])
            out.update(
                energy_decay_measured=float(rate),
                energy_decay_relative_error=float(abs(rate - self.expected) / self.expected),
            )
        return out


class _GaugeProbe:
    """Gauges write a row at every diagnostics row, or every ``probes.pressure_interval`` of simulated time (the run
    lands on those times and calls ``sample``)."""

    def __init__(self, cfg, folder, resume, file: str, names):
        self.interval = cfg.probes.pressure_interval
        self.names = list(names)
        old = output.read_csv(folder / file) if resume and (folder / file).is_file() else None
        self.times = list(old["t"]) if old else []  # every row so far, by gauge name (read back on resume)
        self.history = {name: list(old[name]) if old else [] for name in self.names}
        self.log = output.CsvLog(folder / file, append=resume)

    def _write(self, t, values) -> None:
        self.times.append(t)
        row = {name: float(v) for name, v in zip(self.names, values)}
        for name, v in row.items():
            self.history[name].append(v)
        self.log.write({"t": t, **row})

    @staticmethod
    def _names(gauges):
        names = [g.name for g in gauges]
        if len(set(names)) != len(names) or "t" in names:
            return f"gauge names must be distinct and not 't' (got {names})"
        return None

    def record(self, t, row, state):
        if self.interval is None:
            self.sample(t)

    def finish(self):
        self.log.close()
        return {}


class PressureProbe(_GaugeProbe):
    """Point pressure gauges (gauges.py): t and one column per gauge in pressure.csv, NaN where the point is dry."""

    @staticmethod
    def requires(cfg):
        for k, gauge in enumerate(cfg.probes.pressure):
            if len(gauge.position) != cfg.dim:
                return f"{k}.position: expected {cfg.dim} coordinates (dim = {cfg.dim}), got {len(gauge.position)}"
            if gauge.reference is not None and not (cfg.gravity and any(cfg.gravity)):
                return f"{k}.reference: the impact's scale rho0 g H needs gravity"
        return _GaugeProbe._names(cfg.probes.pressure)

    def __init__(self, cfg, solver, folder, resume):
        self.spec = cfg.probes.pressure
        super().__init__(cfg, folder, resume, "pressure.csv", [g.name for g in self.spec])
        self.gauges = Gauges(solver, np.array([g.position for g in self.spec], float))
        g = float(np.linalg.norm(cfg.gravity)) if cfg.gravity else 0.0
        bottom, top = fluid_span(cfg, 1)
        H = top - bottom  # the impact's scales: rho0 g H and sqrt(H / g)
        self.p_scale, self.t_scale = cfg.fluid.rho0 * g * H, math.sqrt(g / H) if g else 0.0

    def sample(self, t):
        self._write(t, self.gauges.measure()[0])

    def finish(self):
        super().finish()
        out = {}
        for gauge in self.spec:
            if gauge.reference is not None:
                out.update(
                    references.wall_pressure(
                        np.asarray(self.times) * self.t_scale,
                        np.asarray(self.history[gauge.name]) / self.p_scale,
                        gauge.reference,
                        gauge.name,
                    )
                )
        return out


class HeightProbe(_GaugeProbe):
    """Free-surface elevation gauges (gauges.py): t and one column per gauge in height.csv. A gauge with
    ``reference: martin_moyce`` (at the back wall of a dam break) is scored against Martin & Moyce's residual column
    height, H / (n^2 a) against tau = t sqrt(g / a): ``<name>_height_error_mean`` (mean relative error over the table's
    times the run reached)."""

    @staticmethod
    def requires(cfg):
        for k, gauge in enumerate(cfg.probes.height):
            if (gauge.z is None) != (cfg.dim == 2):
                return f"{k}: a 2-D gauge has x only, a 3-D one x and z"
            if gauge.reference is not None and cfg.probes.front is None:
                return f"{k}.reference: Martin & Moyce's column height needs probes.front (the column width a)"
        return _GaugeProbe._names(cfg.probes.height)

    def __init__(self, cfg, solver, folder, resume):
        self.gauges = cfg.probes.height
        super().__init__(cfg, folder, resume, "height.csv", [g.name for g in self.gauges])
        feet = [[g.x] if g.z is None else [g.x, g.z] for g in self.gauges]
        self.lines = SurfaceLines(solver, feet, cfg.dx)
        self.bottom, top = fluid_span(cfg, 1)
        self.column = top - self.bottom  # n^2 a for a dam break
        if cfg.probes.front is not None:
            self.a, self.g = cfg.probes.front.a, float(np.linalg.norm(cfg.gravity))

    def sample(self, t):
        self._write(t, self.lines.elevations())

    def finish(self):
        super().finish()
        out = {}
        for gauge in self.gauges:
            if gauge.reference == "martin_moyce":
                tau = np.asarray(self.times) * math.sqrt(self.g / self.a)
                H = (np.asarray(self.history[gauge.name]) - self.bottom) / self.column
                out[f"{gauge.name}_height_error_mean"] = references.height_error(tau, H)
        return out


PROBES = {
    "front": FrontProbe,
    "extensional": ExtensionalProbe,
    "acoustic_decay": AcousticDecayProbe,
    "channel": ChannelProbe,
    "taylor_green": TaylorGreenProbe,
    "elliptical_drop": EllipticalDropProbe,
    "channel_decay": ChannelDecayProbe,
    "standing_wave": StandingWaveProbe,
    "pressure": PressureProbe,
    "height": HeightProbe,
}


def growth_rate(t, y) -> float:
    """The exponential rate of y(t), the least-squares slope of log y against t (y ~ exp(rate t)): an energy
    decaying at rate 2 gamma is an amplitude decaying at gamma."""
    return float(np.polyfit(t, np.log(y), 1)[0])


def _log_with_rows(path, resume: bool):
    """A probe's CSV log and its rows so far, by name (those of the interrupted run when resuming)."""
    rows = []
    if resume:
        old = output.read_csv(path)
        rows = [dict(zip(old, values)) for values in zip(*old.values())]
    return output.CsvLog(path, append=resume), rows


def check(cfg) -> None:
    """Every probe the case asks for has what it needs."""
    for name, probe in PROBES.items():
        problem = probe.requires(cfg) if getattr(cfg.probes, name) else None
        if problem:
            raise ConfigError(f"probes.{name}: {problem}")


def make_probes(cfg, solver, folder, resume: bool = False):
    return [PROBES[name](cfg, solver, folder, resume) for name in PROBES if getattr(cfg.probes, name)]
