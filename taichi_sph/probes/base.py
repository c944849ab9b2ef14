"""The contract of a probe, a measurement a case asks for (``probes.<name>`` in its YAML), written to the run folder
and ``metrics.json``. A probe is one module, registered by one line in ``probes/__init__.py`` (``REGISTRY``). The
module has:

- ``KEY``: the type of its YAML key, ``typing.Annotated`` with its meaning (the guide's key table), and ``DEFAULT``
  (``list`` for a list of entries); the key is on when its value is truthy;
- ``requires(cfg, physics) -> str | None``: what the case lacks for it (``physics``: the resolved case), checked
  when the case is loaded;
- ``Probe``: made with ``(cfg, solver, folder, resume)`` (on resume it reads back what the run wrote so far), with
  ``record(t, row, state)`` (called at every diagnostics row, first at t = 0) and ``finish() -> dict`` (its
  metrics). A gauge probe (``GaugeLog``) also has ``sample(t)``, called every ``probes.pressure_interval`` of
  simulated time where the case gives one. Optional ``live() -> dict``: its latest values by name, for the
  viewer's trace (``{}`` before the first row).
"""

import numpy as np

from .. import output


def growth_rate(t, y) -> float:
    """The exponential rate of y(t), the least-squares slope of log y against t (y ~ exp(rate t)): an energy
    decaying at rate 2 gamma is an amplitude decaying at gamma."""
    return float(np.polyfit(t, np.log(y), 1)[0])


def log_with_rows(path, resume: bool):
    """A probe's CSV log and its rows so far, by name (those of the interrupted run when resuming)."""
    rows = []
    if resume:
        old = output.read_csv(path)
        rows = [dict(zip(old, values)) for values in zip(*old.values())]
    return output.CsvLog(path, append=resume), rows


def distinct_names(gauges):
    """A gauge's name is its CSV column: the names are distinct and none is 't'."""
    names = [g.name for g in gauges]
    if len(set(names)) != len(names) or "t" in names:
        return f"gauge names must be distinct and not 't' (got {names})"
    return None


class GaugeLog:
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

    def record(self, t, row, state):
        if self.interval is None:
            self.sample(t)

    def live(self) -> dict:
        return {name: values[-1] for name, values in self.history.items() if values}

    def finish(self):
        self.log.close()
        return {}


def binned_means(index, size: int, *values):
    """The particle count of each bin (0 <= index < size) and the mean of each of ``values`` over a bin's particles
    (0 where it has none)."""
    count = np.bincount(index, minlength=size)
    return count, [np.bincount(index, v, minlength=size) / np.maximum(count, 1) for v in values]


class AgainstExactFlow:
    """A probe of a flow whose exact velocity decays at ``rate`` (taylor_green.py, abc_flow.py): at each row the L1
    and Linf of the per-particle ``error(t, state)`` (a subclass's), written to ``path``; at the end those of the
    last row, and the decay rate of the kinetic energy fitted over the run (exp(-2 rate t)) against ``rate``."""

    def __init__(self, path, resume: bool, rate: float):
        self.rate = rate
        self.log, self.rows = log_with_rows(path, resume)

    def record(self, t, row, state):
        err = self.error(t, state)
        entry = {"t": t, "l1": float(err.mean()), "linf": float(err.max()), "kinetic": row["kinetic"]}
        self.rows.append(entry)
        self.log.write(entry)

    def live(self) -> dict:
        """The L1 error, and the kinetic energy over the exact decay's from the first row (1: the exact decay)."""
        if not self.rows:
            return {}
        first, last = self.rows[0], self.rows[-1]
        exact = first["kinetic"] * np.exp(-2.0 * self.rate * (last["t"] - first["t"]))
        return {"L1 velocity error": last["l1"], "E_kin / exact": last["kinetic"] / exact}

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
