"""The diagnostics row: the energies and extremes of the fluid, the terms' readouts and running sums, the clock
and the health flags, reduced on the device in one kernel and read back by name.

    budget = E_kin + E_pot + E_int + E_wall - sum of the running works (dissipated, diffused, wall_work,
             body_work, relaxed),

constant for the semi-discrete equations (``dissipated`` is the time integral of the viscous power, <= 0; the
row reports minus it).
"""

import math

import numpy as np
import taichi as ti

from .clock import LIMITS, Clock, raise_to
from .particles import FLUID

SUMS = ("kinetic", "potential", "internal", "max_speed", "max_density_deviation")  # reductions over fluid
READOUTS = ("dissipation_power", "wall_energy")  # read from the terms' fields (forces/base.py), else 0
RUNNING = ("t", "dissipated", "diffused", "wall_work", "body_work", "relaxed")  # sums over the whole run (Running)
ROW = (
    SUMS + READOUTS + ("deepest", "dt", "dt0") + RUNNING + tuple(f"{name}_comp" for name in RUNNING)
)  # *_comp: the compensations of f32 running sums (else 0)
COUNTS = ("step", "limit", "reached", "bad", "escaped", "crowded")  # bad: 4 k + quantity of the first non-finite k,
# else 4 n; crowded: the most neighbours of a particle beyond the force pass's buffer, else 0


@ti.data_oriented
class Ledger:
    def __init__(self, particles, eos, terms, timeline, health, running: dict, readouts: dict, real):
        """terms: the force-pass terms (their potential energies); timeline: clock.StepClock; running: name ->
        Running, by RUNNING names; readouts: name -> 0-d field, by READOUTS names."""
        self.p, self.eos, self.terms, self.timeline, self.health = particles, eos, terms, timeline, health
        self.running, self.readouts, self.real = running, readouts, real
        self.sums = ti.field(real, len(SUMS))

    @ti.func
    def _write_clock(self, row: ti.template(), counts: ti.template()):
        dt, limit = self.timeline.rule()
        counts[ti.static(COUNTS.index("step"))] = self.timeline.step_count[None]
        counts[ti.static(COUNTS.index("limit"))] = limit
        reached = self.timeline.time.get() >= self.timeline.t_stop[None]
        counts[ti.static(COUNTS.index("reached"))] = ti.cast(reached, ti.i32)
        row[ti.static(ROW.index("dt"))] = dt
        row[ti.static(ROW.index("dt0"))] = self.timeline.dt_first[None]
        for name in ti.static(RUNNING):
            row[ti.static(ROW.index(name))] = 0.0
            row[ti.static(ROW.index(name + "_comp"))] = 0.0
            if ti.static(name in self.running):
                row[ti.static(ROW.index(name))] = self.running[name].get()
                row[ti.static(ROW.index(name + "_comp"))] = self.running[name].compensation()

    @ti.kernel
    def _read_clock(self, row: ti.types.ndarray(), counts: ti.types.ndarray()):
        self._write_clock(row, counts)

    @ti.func
    def _add(self, i):
        """Fluid particle i's parts of the sums."""
        m = ti.cast(self.p.mass[i], self.real)
        v = ti.cast(self.p.vel[i], self.real)
        rho = ti.cast(self.p.rho[i], self.real)
        self.sums[ti.static(SUMS.index("kinetic"))] += 0.5 * m * v.norm_sqr()
        for k in ti.static(range(len(self.terms))):
            if ti.static(self.terms[k].has_potential):
                self.sums[ti.static(SUMS.index("potential"))] += self.terms[k].potential(i)
        self.sums[ti.static(SUMS.index("internal"))] += m * self.eos.internal_energy(rho)
        raise_to(self.sums, ti.static(SUMS.index("max_speed")), v.norm())
        raise_to(self.sums, ti.static(SUMS.index("max_density_deviation")), ti.abs(rho - self.eos.rho0) / self.eos.rho0)

    @ti.kernel
    def _reduce(self, row: ti.types.ndarray(), counts: ti.types.ndarray()):
        """The sums and the clock into row and counts, with the health flags."""
        for k in ti.static(range(len(SUMS))):
            self.sums[k] = 0.0
        self.health.reset()
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            self.health.check(i)
            if self.p.kind[i] == FLUID:
                self._add(i)
        for k in ti.static(range(len(SUMS))):
            row[ti.static(ROW.index(SUMS[k]))] = self.sums[k]
        for name in ti.static(READOUTS):
            row[ti.static(ROW.index(name))] = 0.0
            if ti.static(name in self.readouts):
                row[ti.static(ROW.index(name))] = self.readouts[name][None]
        row[ti.static(ROW.index("deepest"))] = self.health.deepest()
        counts[ti.static(COUNTS.index("escaped"))] = self.health.grid.escaped[None]
        counts[ti.static(COUNTS.index("crowded"))] = self.health.crowded()
        counts[ti.static(COUNTS.index("bad"))] = self.health.first_bad[None]
        self._write_clock(row, counts)

    def _outputs(self):
        """Host arrays the read-back kernels write into (by ROW and COUNTS)."""
        return np.zeros(len(ROW), np.float64 if self.real == ti.f64 else np.float32), np.zeros(len(COUNTS), np.int32)

    def clock(self):
        """(Clock, the clocks and running sums a checkpoint holds)."""
        row, counts = self._outputs()
        self._read_clock(row, counts)
        return _clock_from(row, counts), self._state_from(row, counts)

    def read(self):
        """(the diagnostics row by name, the health flags, its Clock, the clocks and running sums it holds)."""
        values, counts = self._outputs()
        self._reduce(values, counts)
        got = {name: float(values[k]) for k, name in enumerate(ROW)}
        flags = {
            "bad": int(counts[COUNTS.index("bad")]),
            "escaped": int(counts[COUNTS.index("escaped")]),
            "crowded": int(counts[COUNTS.index("crowded")]),
            "deepest": got["deepest"],
        }
        clock = _clock_from(values, counts)
        return self._row(got, clock), flags, clock, self._state_from(values, counts)

    def _row(self, got: dict, clock: Clock) -> dict:
        dissipated = 0.0 - got["dissipated"]  # the energy dissipated (>= 0): the running sum integrates the power
        budget = (
            got["kinetic"]
            + got["potential"]
            + got["internal"]
            + got["wall_energy"]
            + dissipated
            - got["diffused"]
            - got["wall_work"]
            - got["body_work"]
            - got["relaxed"]
        )
        return {
            "t": clock.t,
            "step": clock.steps,
            "dt": clock.dt,
            "dt_limit": clock.dt_limit,
            **{k: got[k] for k in ("kinetic", "potential", "internal", "wall_energy", "dissipation_power")},
            "dissipated": dissipated,
            "diffused": got["diffused"],
            **{name: got[name] for name in ("wall_work", "body_work", "relaxed") if name in self.running},
            "budget": budget,
            "max_speed": got["max_speed"],
            "max_density_deviation": got["max_density_deviation"],
        }

    def _state_from(self, row, counts) -> dict:
        """The clocks and running sums a checkpoint holds, from read-back arrays."""
        clock = _clock_from(row, counts)
        data = {
            "t": float(row[ROW.index("t")]),
            "steps": clock.steps,
            "dt0": math.nan if clock.dt0 is None else clock.dt0,
        }
        for name in self.running:
            if name != "t":
                data[name] = float(row[ROW.index(name)])
        if self.timeline.time.compensated:  # the compensations of the f32 sums
            data.update({f"{name}_comp": float(row[ROW.index(f"{name}_comp")]) for name in self.running})
        return data

    def restore(self, data: dict) -> None:
        """The clocks and running sums of a checkpoint."""
        for name, sum_ in self.running.items():
            sum_.load(float(data.get(name, 0.0)), float(data.get(f"{name}_comp", 0.0)))
        self.timeline.step_count[None] = int(data["steps"])
        dt0 = float(data["dt0"])
        self.timeline.dt_first[None] = 0.0 if math.isnan(dt0) else dt0


def _clock_from(row, counts) -> Clock:
    return Clock(
        t=float(row[ROW.index("t")]),
        reached=bool(counts[COUNTS.index("reached")]),
        steps=int(counts[COUNTS.index("step")]),
        dt=float(row[ROW.index("dt")]),
        dt_limit=LIMITS[int(counts[COUNTS.index("limit")])],
        dt0=float(row[ROW.index("dt0")]) or None,
    )
