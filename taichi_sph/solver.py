"""Weakly-compressible SPH solver: its fields and the step.

Equations (docs/method.md), for fluid particle i:
    drho_i/dt = rho_i sum_j V_j v_ij . grad_i W_ij + D_i                 (D_i: density diffusion, diffusion/)
    dv_i/dt   = -sum_j m_j P_ij grad_i W_ij + a_visc_i + g + f(x_i, t)   (the force-pass terms, forces/)
Integrator: kick-drift-kick leapfrog with the density advanced by the midpoint rule, second order in dt and
time-symmetric but for the O(dt^3) density prediction:
    v^(n+1/2) = v^n + dt/2 a^n,   x^(n+1/2) = x^n + dt/2 v^(n+1/2),   rho* = rho^n + dt/2 drho^(n-1/2),
    rho^(n+1) = rho^n + dt drho(x^(n+1/2), v^(n+1/2), rho*),   x^(n+1) = x^(n+1/2) + dt/2 v^(n+1/2),
    v^(n+1)   = v^(n+1/2) + dt/2 a(x^(n+1), rho^(n+1)).
Two neighbour passes a step: continuity at the midpoint (on the cell lists of x^n: cells are wide enough, and dt
small enough, that no particle leaves their margin in half a step) and forces at x^(n+1). The density rate takes
the half-step velocity only: an update that mixes drho(v^(n-1/2)) and drho(v^(n+1/2)) amplifies acoustic modes by
(1 + (k c dt)^2 / 2) a step; predicting rho* with rho^n instead is first order.
The whole step is one kernel launch: its phases are the top-level loops of one kernel, the dt rule runs on the
device (clock.py), and the host reads the clock once per batch of steps and the state only to write it. Only the
terms a scene asks for are compiled in (``ti.static``) and allocated. The relaxation zones' resets (velocity at
x^(n+1/2) and x^(n+1), density at x^(n+1)) put energy in: ``relaxed`` in the budget (ledger.py).
"""

import time
from dataclasses import replace

import numpy as np
import taichi as ti

from . import backend, diffusion, forces, viscosity
from .body_force import ChannelForce, exact_flow
from .clock import StepClock
from .eos import StateEquation
from .health import Health
from .kernels import SmoothingKernel
from .ledger import Ledger
from .live import Writes
from .neighbors import SKIN, CellGrid
from .particles import FLUID, Particles
from .passes import Passes
from .relaxation import Relaxation
from .resolved import resolve
from .running import Running
from .saved import SavedState
from .scene import build
from .slip import REGISTRY as WALL_CONDITIONS
from .viscosity import normalised
from .viscosity import terms as viscous_terms
from .vorticity import Vorticity
from .walls import AdamiWalls, WallCrossing, WallNormals


@ti.data_oriented
class Solver:
    def __init__(self, cfg, scene):
        dtype = ti.f64 if cfg.precision == "f64" else ti.f32
        self.dim, self.h, self.dx = cfg.dim, cfg.h, cfg.dx
        self.physics = physics = scene.physics  # the features compiled in, the effective viscosity, the dt limits
        n = len(scene.pos)
        self.p = Particles(n, cfg.dim, dtype)
        self.kernel = SmoothingKernel(cfg.kernel.type, cfg.dim, cfg.h)
        self.grid = self._grid(cfg, scene, dtype)
        self.eos = StateEquation(cfg.fluid.rho0, cfg.fluid.c0, cfg.fluid.p_b)
        # sums and clocks: f64 where the backend has it, else f32 (compensated where they run over the whole run)
        has_f64 = backend.has_f64()
        real = ti.f64 if has_f64 else ti.f32
        self._terms(cfg, real, not has_f64)
        self.timeline = StepClock(cfg, physics, self.grid.step_margin, dtype, real, not has_f64)
        self.relaxation = (
            Relaxation(cfg.relaxation.interior, ChannelForce(exact_flow(cfg)), self.p, self.eos, real, self.grid.wrap)
            if physics.has("relaxation")
            else None
        )
        self.has_relaxation = self.relaxation is not None
        self.domain = (np.asarray(scene.lo), np.asarray(scene.hi))
        self._ledger(real, not has_f64)
        self.passes = Passes(self.p, self.grid, self.kernel, self.eos, self.walls, self.density_terms, self.viscous,
                             self.forces, self.timeline, real, self.normalisation)  # fmt: skip
        self.movers = self.passes.movers
        self.rho_start = ti.field(dtype, n)  # rho^n, while rho holds rho^(n+1/2)
        # what a checkpoint holds, and a copy of it on the device (the last state that passed the health checks)
        self.state = SavedState(self.p, self._saved())
        self._kept_clock = None  # the clocks of the state kept on the device
        self.vorticity = Vorticity(self.p, self.grid, self.kernel)
        self.profile = None  # a dict of seconds per part of the step, when timing is wanted
        self.phases = self._phases()
        # every field exists before the first kernel runs (this load): fields made later live in another SNode tree,
        # which the pair loops read more slowly
        self.state.put(scene.state())
        self._write(cfg)
        self.stop_at(0.0)
        self._rates()
        self.stop_at(1e30)  # no limit

    def _write(self, cfg) -> None:
        """The runtime values of the case's terms and of the dt rule (``live.py``)."""
        writes = Writes()
        viscosity.write(self.viscous, cfg, writes)
        diffusion.write(self.density_terms, cfg, writes)
        for term in self.forces:
            term.write(cfg, writes)
        if self.walls is not None:
            self.walls.write(cfg, writes)
        self.timeline.fix(cfg, self.physics, writes)
        writes.flush()

    def tune(self, cfg) -> None:
        """From the next step on, the values of ``cfg``: the same case as this solver's but for keys its terms
        declare ``LIVE`` (the viscous keys, density_diffusion.delta, time.cfl) and gravity's direction; no
        recompile, the state as it stands. ValueError where the change needs a new solver (another feature set, or
        a viscous dt limit appearing or going)."""
        physics = resolve(cfg)
        if physics.features != self.physics.features or (physics.viscous_dt is None) != (
            self.physics.viscous_dt is None
        ):
            raise ValueError("this change needs a restart")
        self.physics = replace(self.physics, effective=physics.effective, viscous_dt=physics.viscous_dt)
        self._write(cfg)

    def _grid(self, cfg, scene, dtype) -> CellGrid:
        """With walls, fluid and wall particles are listed apart (each pair body runs over its own kind); the force
        pass's scan runs apart from its bodies and, where no shift renumbers the particles between them, keeps the
        neighbours for the next density pass (neighbors.py)."""
        kind = self.p.kind if self.physics.has("walls") else None
        return CellGrid(len(scene.pos), cfg.dim, scene.lo, scene.hi, scene.periodic, self.kernel.support,
                        SKIN * cfg.h, cfg.dx, dtype, kind, listed=not self.physics.has("shifting"))  # fmt: skip

    def _terms(self, cfg, real, compensated: bool) -> None:
        """The viscous terms, the walls, the density terms and the force-pass terms of the case."""
        physics, walls = self.physics, self.physics.has("walls")
        self.viscous = viscous_terms(cfg, self.p)  # the model's term and its addons' (viscosity/base.py)
        self.normalisation = normalised.make(cfg, self.p)  # where the model's keys ask for it
        self.walls = self._walls(cfg) if walls else None
        self.has_walls = walls
        tolerance = cfg.stop_if.wall_penetration * cfg.dx
        self.crossing = WallCrossing(self.p, physics.solids, physics.periodic, tolerance) if walls else None
        self.density_terms = diffusion.terms(cfg, self.p)  # delta-SPH (diffusion/base.py)
        context = forces.Context(cfg, physics, self.p, self.kernel, self.grid, self.eos, self.walls, self.viscous,
                                 real, compensated, self.normalisation)  # fmt: skip
        self.forces = forces.terms(context)

    def _saved(self) -> tuple:
        """What a checkpoint holds, by name: the state, its rates and the terms' carried fields."""
        p = self.p
        own = (("pos", p.pos), ("vel", p.vel), ("rho", p.rho), ("mass", p.mass), ("kind", p.kind), ("acc", p.acc),
               ("drho", p.drho))  # fmt: skip
        return own + self.passes.carried

    def _walls(self, cfg):
        """The wall particles' pressure, and the dummy velocity of the case's wall condition (``slip/``) where a
        viscous term sees it."""
        physics, condition, normals = self.physics, WALL_CONDITIONS[cfg.walls.slip], None
        if not any(condition.sees(term) for term in self.viscous):
            condition = None
        elif condition.NORMALS:
            normals = WallNormals(
                physics.solids, physics.periodic, [(b.lo, b.hi) for b in cfg.geometry.fluid], physics.support, cfg.dx
            )
        return AdamiWalls(self.p, self.grid, self.kernel, self.eos, physics.has("gravity"), condition, normals,
                          cfg.walls.tension)  # fmt: skip

    def _ledger(self, real, compensated: bool):
        """The energy budget's running sums (the terms', delta-SPH's, the relaxation's), the readouts and the
        health checks, and the diagnostics row they are read into."""
        self.diffused = Running(real, compensated)
        running = {
            "t": self.timeline.time,
            "dissipated": Running(real, compensated),  # 0 without viscosity
            "diffused": self.diffused,
        }
        for term in self.forces:
            running.update(term.running)
        if self.has_relaxation:  # the energy the buffer zones put in
            running["relaxed"] = Running(real, compensated)
        self.running = running
        self.readouts = {name: field for term in self.forces for name, field in term.readouts.items()}
        self.checks = Health(self.p, self.grid, self.crossing, self.domain, self.dx)
        self.ledger = Ledger(self.p, self.eos, self.forces, self.timeline, self.checks, running, self.readouts, real)

    @ti.func
    def _sort(self):
        self.grid.build(self.p.pos)
        self.p.reorder(self.grid.order)

    # ------------------------------------------------------------ integrator
    @ti.func
    def _half_drift(self):
        """v^(n+1/2) = v^n + dt/2 a^n, x^(n+1/2) = x^n + dt/2 v^(n+1/2), and rho^(n+1/2) predicted with the last
        step's rate, rho^n + dt/2 drho^(n-1/2) (an O(dt^2) error, so the midpoint rule below stays second order).
        x^(n+1/2) is not wrapped on a periodic axis: the density pass scans the cell lists of x^n around it."""
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                dt = self.timeline.dt_step[None]
                v = self.p.vel[i] + 0.5 * dt * self.p.acc[i]
                self.p.vel[i] = v
                self.p.pos[i] += 0.5 * dt * v
                self.rho_start[i] = self.p.rho[i]
                self.p.rho[i] += 0.5 * dt * self.p.drho[i]
            self.p.set_inverse(i)  # 1 / rho and V for the density pass

    @ti.func
    def _drift(self):
        """rho^(n+1) = rho^n + dt drho(x^(n+1/2), v^(n+1/2), rho^(n+1/2)), x^(n+1) = x^(n+1/2) + dt/2 v^(n+1/2)."""
        self.diffused.add(self.timeline.dt_step[None] * self.passes.diffusion_power[None])
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                dt = self.timeline.dt_step[None]
                self.p.rho[i] = self.rho_start[i] + dt * self.p.drho[i]
                self.p.pos[i] = self.grid.wrap(self.p.pos[i] + 0.5 * dt * self.p.vel[i])
                if ti.static(self.has_walls):
                    self.crossing.check(self.p.pos[i])

    @ti.func
    def _end_kick(self):
        """The second half kick, and max |v|, max |a| for the next step's dt (and the shift)."""
        self.timeline.reset_extremes()
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                v = self.p.vel[i] + 0.5 * self.timeline.dt_step[None] * self.p.acc[i]
                self.p.vel[i] = v
                self.timeline.see(v, self.p.acc[i])

    @ti.func
    def _finish(self):
        dt = self.timeline.dt_step[None]
        if dt > 0.0:
            self.timeline.advance()
            for k in ti.static(range(len(self.forces))):
                self.forces[k].integrate(dt)
        if ti.static(self.has_relaxation):
            self.running["relaxed"].add(self.relaxation.energy[None])
            self.relaxation.energy[None] = 0.0

    @ti.func
    def _shift(self):
        moved = ti.cast(self.timeline.dt_step[None] > 0.0, self.p.dtype)  # a step with dt = 0 shifts nothing
        for k in ti.static(range(len(self.movers))):
            self.movers[k].move(self.timeline.max_speed() * moved)

    @ti.func
    def _relax_midpoint(self):
        self.relaxation.velocity(self.timeline.time.get() + 0.5 * self.timeline.dt_step[None])
        self.relaxation.density(False)

    @ti.func
    def _relax_density(self):
        self.relaxation.density(True)

    @ti.func
    def _relax_velocity(self):
        self.relaxation.velocity(self.timeline.time.get() + self.timeline.dt_step[None])

    def _phases(self):
        """The step as (part, func): each func's loops are top-level loops of the one step kernel; the buffer
        zones' resets and the shift only where a case has them."""
        relax = self.has_relaxation

        def relaxed(func):
            return (("integrate", func),) if relax else ()

        steps = (
            ("integrate", self.timeline.begin),
            ("integrate", self._half_drift),
            *relaxed(self._relax_midpoint),
            ("density", self.passes.density_pass),  # at x^(n+1/2), v^(n+1/2), on the cell lists of x^n
            ("integrate", self._drift),
            *relaxed(self._relax_density),
            ("neighbours", self._sort),
            ("forces", self.passes.force_pass),  # at x^(n+1), rho^(n+1)
            ("integrate", self._end_kick),
            *relaxed(self._relax_velocity),
            ("integrate", self._finish),
        )
        if self.movers:
            steps += (("shifting", self._shift), ("neighbours", self._sort))
        return steps

    @ti.kernel
    def _step(self):
        for k in ti.static(range(len(self.phases))):
            self.phases[k][1]()

    @ti.kernel
    def _phase(self, k: ti.template()):
        self.phases[k][1]()

    @ti.kernel
    def _resume(self):
        """The cell lists (and the density pass's neighbour lists) of restored positions (already in cell order:
        the permutation is the identity)."""
        self._sort()
        self.grid.relist(self.p.pos)
        self.timeline.dt_step[None] = 0.0
        self._end_kick()  # with dt = 0: the dt maxima only

    def step(self) -> None:
        """One time step, one kernel launch, nothing read back (``clock()`` reads t and dt)."""
        if self.profile is None:
            self._step()
            return
        for k, (part, _) in enumerate(self.phases):
            ti.sync()
            start = time.perf_counter()
            self._phase(k)
            ti.sync()
            self.profile[part] = self.profile.get(part, 0.0) + time.perf_counter() - start

    def _rates(self) -> None:
        """The rates of the loaded state: two steps with dt = 0, as t_stop is at or before t (the first builds the
        cell lists and the renormalised density gradient that the second one's density pass reads; with consistent
        viscous pairs a third, whose pairs take the H_a of the second, viscosity/normalised.py); no kernel of its own
        to compile."""
        consistent = self.normalisation is not None and self.normalisation.consistent
        for _ in range(3 if consistent else 2):
            self._step()

    def rates(self) -> None:
        """acc and drho of the state as it stands (after ``state.put``, say); t and the state do not move."""
        t_stop = self.timeline.t_stop[None]
        self.stop_at(self.clock().t)
        self._rates()
        self.stop_at(t_stop)

    def stop_at(self, t: float) -> None:
        """No step goes past t (the last one lands on it)."""
        self.timeline.t_stop[None] = t

    # ------------------------------------------------------------ read back
    def clock(self):
        """t, steps, the rule's dt at the current state and its limit, the first step's dt (clock.Clock)."""
        return self.ledger.clock()[0]

    @property
    def t(self) -> float:
        return self.clock().t

    def diagnostics(self) -> dict:
        """The diagnostics row, by name (ledger.py); the health flags read with it are kept for ``health``."""
        row, self._flags, self.row_clock, self._row_state = self.ledger.read()
        return row

    def health(self):
        """None when the state of the last ``diagnostics`` row is usable, else a message naming the first bad
        particle and quantity."""
        return self.checks.message(self._flags, self.row_clock.t)

    def checkpoint(self) -> dict:
        """Everything the next step reads: the state, its rates and the clocks (a resume is bit for bit)."""
        return {**self.arrays(), **self.ledger.clock()[1]}

    def arrays(self) -> dict:
        """The saved fields (state and rates) as numpy arrays, by name."""
        return self.state.get()

    def keep_good(self) -> None:
        """Copy the state of the last ``diagnostics`` row on the device: the last good state, written out if the run
        fails later."""
        self.state.keep()
        self._kept_clock = self._row_state  # of the diagnostics row just read: no read back

    def last_good(self):
        """The state kept by ``keep_good`` (as ``checkpoint`` gives it), or None."""
        if self._kept_clock is None:
            return None
        return {**self.state.get(copy=True), **self._kept_clock}

    def restore(self, data: dict) -> None:
        self.state.put(data)
        self.ledger.restore(data)
        self._resume()


def make(cfg):
    """The scene and the solver of a validated case, on the backend it names."""
    backend.init(cfg.arch, cfg.precision)
    scene = build(cfg)
    return scene, Solver(cfg, scene)
