"""Weakly-compressible SPH solver: the step, its neighbour passes and the time integrator.

Equations (PHYSICS.md), for fluid particle a:
    drho_a/dt = rho_a sum_b V_b v_ab . grad_a W_ab  [+ delta-SPH diffusion]
    dv_a/dt   = -sum_b m_b P_ab grad_a W_ab + a_visc_a + g [+ f(x_a, t), a body force field]
    P_ab = p_a / rho_a^2 + p_b / rho_b^2  (pressure_gradient: symmetric, the default)
    P_ab = (p_a + p_b) / (rho_a rho_b)    (pressure_gradient: conjugate; the delta-SPH pair, Antuono et al. 2010)
The conjugate form is the energy conjugate of this continuity form: the pressure work equals minus the change of
stored energy pair by pair, so E_kin + E_pot + E_int (+ E_wall of the wall repulsion) minus the viscous and
diffusive work is conserved by the semi-discrete equations and the budget closes at the integrator's order
(Taylor-Green: 1.7e-4, 3.6e-5, 5.9e-6 as dt halves). The symmetric form leaves an O(Mach^2) imbalance (0.5 % of
the kinetic energy, at any dt) but holds fluid off walls better (with the conjugate form a near-inviscid dam
break at a/dx = 20 lost a particle through the far wall at t = 0.47 s, before the wall repulsion existed).
Integrator: kick-drift-kick leapfrog with the density advanced by the midpoint rule, second order in dt and
time-symmetric but for the O(dt^3) density prediction:
    v^(n+1/2) = v^n + dt/2 a^n,   x^(n+1/2) = x^n + dt/2 v^(n+1/2),   rho* = rho^n + dt/2 drho^(n-1/2),
    rho^(n+1) = rho^n + dt drho(x^(n+1/2), v^(n+1/2), rho*),   x^(n+1) = x^(n+1/2) + dt/2 v^(n+1/2),
    v^(n+1)   = v^(n+1/2) + dt/2 a(x^(n+1), rho^(n+1)).
Two neighbour passes a step: continuity at the midpoint (on the cell lists of x^n: cells are wide enough, and dt
small enough, that no particle leaves their margin in half a step) and forces at x^(n+1). The density rate
takes the half-step velocity only: an update that mixes drho(v^(n-1/2)) and drho(v^(n+1/2)) amplifies acoustic
modes by (1 + (k c dt)^2 / 2) a step (seen as pressure layering in a tank at rest); predicting rho* with rho^n
instead leaves a first-order error (measured: differences falling by 2.6 instead of 4 as dt halves).
Time step: dt = min(C_cfl h / (c0 + |v|max), C_visc h^2 / nu, C_force sqrt(h / |a|max), the margin rule).
The whole step is one kernel launch: its parts are the top-level loops of one kernel, the dt rule runs on the
device, and the host reads the clock once per batch of steps (``Clock``) and the state only to write it.
Only the features a scene asks for are compiled in (``ti.static``) and allocated. A body force field is taken at
(x^(n+1), t^(n+1)) with the forces; its work sum_a m_a v_a . f enters the budget (``body_work``), as does the
energy the relaxation zones' resets put in (``relaxed``: velocity at x^(n+1/2) and x^(n+1), density at x^(n+1)).
"""

import math
import time
from dataclasses import dataclass

import numpy as np
import taichi as ti

from . import backend, diffusion, forces
from .body_force import ChannelForce, exact_flow
from .eos import StateEquation
from .kernels import SmoothingKernel
from .neighbors import SKIN, CellGrid, everywhere
from .particles import FLUID, Particles
from .scene import build
from .relaxation import Relaxation
from .resolved import resolve
from .viscosity import terms as viscous_terms
from .running import Running
from .saved import SavedState
from .walls import AdamiWalls, WallCrossing, WallNormals

LIMITS = ("cfl", "viscous", "force", "neighbours", "fixed")  # what sets dt
SUMS = ("kinetic", "potential", "internal", "max_speed", "max_density_deviation")  # reductions over fluid
RUNNING = ("t", "dissipated", "diffused", "wall_work", "body_work", "relaxed")  # sums over the whole run (Running)
READOUTS = ("dissipation_power", "wall_energy")  # read from the terms' fields (forces/base.py), else 0
ROW = SUMS + READOUTS + ("deepest", "dt", "dt0") + RUNNING + \
    tuple(f"{name}_comp" for name in RUNNING)  # *_comp: the compensations of f32 running sums (else 0)
EXTREMES = ("max_speed", "max_acceleration")  # what the dt rule reads, by name: self.extremes[_X["max_speed"]]
_X = {name: k for k, name in enumerate(EXTREMES)}
COUNTS = ("step", "limit", "reached", "bad", "escaped", "crowded")  # bad: 4 k + quantity of the first non-finite k,
# else 4 n; crowded: the most neighbours of a particle beyond the force pass's buffer, else 0


@dataclass(frozen=True)
class Clock:
    t: float
    reached: bool  # t is at t_stop (compared on the device, in its precision)
    steps: int
    dt: float  # the step rule's dt at the current state (the next step's, before any cut at t_stop)
    dt_limit: str
    dt0: float | None  # the rule's dt at the first step


@ti.func
def _raise(target: ti.template(), k: ti.template(), value):
    """target[k] = max(target[k], value); reads first, so the (slow) atomic runs only where the maximum may grow."""
    if value > target[k]:
        ti.atomic_max(target[k], value)


@ti.data_oriented
class Solver:
    def __init__(self, cfg, scene):
        dtype = ti.f64 if cfg.precision == "f64" else ti.f32
        self.dim, self.h, self.c0, self.dx = cfg.dim, cfg.h, cfg.fluid.c0, cfg.dx
        tc = cfg.time
        self.cfl, self.force_factor = tc.cfl, tc.force_factor
        self.physics = physics = resolve(cfg)  # the features compiled in, the effective viscosity, the dt limits
        self.has_fixed_dt = physics.has("fixed_dt")
        self.viscous_dt = physics.viscous_dt or 0.0  # 0: no viscous limit
        n = len(scene.pos)
        self.p = Particles(n, cfg.dim, dtype)
        self.kernel = SmoothingKernel(cfg.kernel.type, cfg.dim, cfg.h)
        # with walls, fluid and wall particles are listed apart (each pair body runs over its own kind), and the
        # force pass's scan runs apart from its bodies (neighbors.py)
        self.grid = CellGrid(n, cfg.dim, scene.lo, scene.hi, scene.periodic, self.kernel.support,
                             SKIN * cfg.h, cfg.dx if physics.has("walls") else 0.0, dtype,
                             self.p.kind if physics.has("walls") else None)
        self.domain = (np.asarray(scene.lo), np.asarray(scene.hi))
        self.eos = StateEquation(cfg.fluid.rho0, cfg.fluid.c0, cfg.fluid.p_b)
        self.viscous = viscous_terms(cfg, self.p)  # the model's term and its addons' (viscosity/base.py)
        self.walls = self._walls(cfg) if physics.has("walls") else None
        self.crossing = WallCrossing(self.p, physics.solids, physics.periodic,
                                     cfg.stop_if.wall_penetration * cfg.dx) if physics.has("walls") else None
        self.density_terms = diffusion.terms(cfg, self.p)  # delta-SPH (diffusion/base.py)
        # sums and clocks: f64 where the backend has it, else f32 (compensated where they run over the whole run)
        has_f64 = backend.has_f64()
        real = ti.f64 if has_f64 else ti.f32
        self.real_sum = real
        # the pressure form, the shift's gradient, the wall repulsion, the viscous terms, the body forces
        self.forces = forces.terms(forces.Context(cfg, physics, self.p, self.kernel, self.grid, self.eos, self.walls,
                                                  self.viscous, real, not has_f64))
        self.movers = tuple(term for term in self.forces if term.moves)  # the shift, after the step
        self.check_crossing = self.crossing is not None
        self.has_walls = self.walls is not None

        self.extremes = ti.field(dtype, len(EXTREMES))  # over fluid, at the end of the last step
        # delta-SPH changes the stored energy by sum_a m_a (p_a / rho_a^2) D_a: its power and time integral
        self.diffusion_power = ti.field(real, ())
        self.time = Running(real, not has_f64)  # t
        self.diffused = Running(real, not has_f64)
        self.running = {"t": self.time, "dissipated": Running(real, not has_f64),  # dissipated: 0 without viscosity
                        "diffused": self.diffused}
        for term in self.forces:
            self.running.update(term.running)
        self.readouts = {name: field for term in self.forces for name, field in term.readouts.items()}
        self.sums = ti.field(real, len(SUMS))
        self.relaxation = Relaxation(cfg.relaxation.interior, ChannelForce(exact_flow(cfg)), self.p, self.eos, real,
                                     self.grid.wrap) if physics.has("relaxation") else None
        self.has_relaxation = self.relaxation is not None
        if self.has_relaxation:  # the energy the buffer zones put in
            self.running["relaxed"] = Running(real, not has_f64)
        self.t_stop = ti.field(real, ())  # no step goes past it (the next output time or the end)
        self.dt_step = ti.field(dtype, ())  # dt of the step being taken
        self.dt_first = ti.field(dtype, ())  # the rule's dt at the first step (0: none yet)
        self.dt_fixed = ti.field(dtype, ())  # time.dt (a value, not a constant: no recompile per dt)
        self.step_count = ti.field(ti.i32, ())
        self.lands = ti.field(ti.i32, ())  # 1: this step lands on t_stop
        self.first_bad = ti.field(ti.i32, ())  # 4 k + quantity of the first non-finite particle k, else 4 n
        # the density terms' fields of the last state (Antuono's renormalised gradient) ride along the force pass
        carried = tuple(pair for term in self.density_terms + self.forces for pair in term.carried)
        extra = {k: v for term in self.density_terms for k, v in term.force_accumulator().items()}
        extra.update({k: v for term in self.forces for k, v in term.accumulator().items()})
        # v_i, rho_i (here and in Force): read once per particle, not per pair (LLVM vectorises the pair loops, and
        # reads per pair become gathers)
        self.Continuity = ti.types.struct(s=dtype, v_i=ti.types.vector(cfg.dim, dtype), rho_i=dtype,
                                          **{k: v for term in self.density_terms for k, v in term.accumulator().items()})
        self.Force = ti.types.struct(a=ti.types.vector(cfg.dim, dtype), inv_rho_i=dtype, rho_i=dtype,
                                     v_i=ti.types.vector(cfg.dim, dtype), **extra)
        self.profile = None  # a dict of seconds per part of the step, when timing is wanted
        # fields read after a sort before they are recomputed: drho (the next step's density prediction), the
        # terms' fields of the last force pass (by the next density pass), and acc after a shift (by the next
        # step's first kick)
        self.p.carry((self.p.drho,) + tuple(f for _, f in carried) + ((self.p.acc,) if self.movers else ()))
        self.rho_start = ti.field(dtype, n)  # rho^n, while rho holds rho^(n+1/2)
        # what a checkpoint holds, and a copy of it on the device (the last state that passed the health checks)
        self.state = SavedState(self.p, (("pos", self.p.pos), ("vel", self.p.vel), ("rho", self.p.rho),
                                         ("mass", self.p.mass), ("kind", self.p.kind), ("acc", self.p.acc),
                                         ("drho", self.p.drho)) + carried)
        self._kept_clock = None  # the clocks of the state kept on the device
        self.phases = self._phases()
        # every field above exists before the first kernel runs (this load): fields made later live in another
        # SNode tree, and a pair loop reading one of those ran 1.6x slower (the Antuono gradient: 25.6 -> 16.5 ms)
        self.state.put(scene.state())
        if self.has_fixed_dt:
            self.dt_fixed[None] = tc.dt
        self.stop_at(0.0)
        self._rates()
        self.stop_at(1e30)  # no limit

    def _walls(self, cfg):
        """The wall particles' pressure, and the dummy velocity the viscous terms see: no-slip, or free-slip where
        a term interacts with free-slip walls (``Term.at_free_slip_walls``)."""
        physics, dummy, normals = self.physics, None, None
        if physics.has("wall_friction"):
            dummy = "no_slip"
        elif any(term.at_free_slip_walls for term in self.viscous):
            dummy = "free_slip"
            normals = WallNormals(physics.solids, physics.periodic, [(b.lo, b.hi) for b in cfg.geometry.fluid],
                                  physics.support)
        return AdamiWalls(self.p, self.grid, self.kernel, self.eos, cfg.gravity if physics.has("gravity") else None,
                          dummy, normals)

    # ------------------------------------------------------------ pair terms
    @everywhere
    @ti.func
    def _continuity(self, i, j, dr, r, acc: ti.template()):
        """Fluid neighbour j: acc.s, s_i = sum_j V_j v_ij . grad_i W_ij; the density terms' pair sums."""
        vf = self._divergence(i, j, dr, r, acc)
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].pair(i, j, dr, vf, acc)

    @everywhere
    @ti.func
    def _divergence(self, i, j, dr, r, acc: ti.template()):
        """Any neighbour j's part of s_i, the whole pair term of a wall neighbour (which contributes its prescribed
        velocity, stored in vel); returns F(r) V_j (grad_i W_ij V_j = -r_ij F V_j)."""
        vf = self.kernel.F(r) * self.p.mass[j] * self.p.inv_rho[j]
        acc.s -= vf * (acc.v_i - self.p.vel[j]).dot(dr)
        return vf

    @ti.func
    def _momentum(self, i, j, dr, r, acc: ti.template()):
        """The pair terms of fluid neighbour j."""
        f = self.kernel.F(r)  # once per pair: grad_i W_ij = -r_ij f
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].force_pair(i, j, dr, f * self.p.mass[j] * self.p.inv_rho[j], acc)
        for k in ti.static(range(len(self.forces))):
            self.forces[k].pair(i, j, dr, r, f, acc)

    @ti.func
    def _momentum_wall(self, i, j, dr, r, acc: ti.template()):
        """The pair terms of wall neighbour j."""
        f = self.kernel.F(r)
        for k in ti.static(range(len(self.forces))):
            self.forces[k].wall_pair(i, j, dr, r, f, acc)

    def _by_kind(self, fluid, wall):
        """A pass's pair body: (fluid body, wall body) where the scene has walls (the grid lists them apart)."""
        return (fluid, wall) if self.has_walls else fluid

    # ------------------------------------------------------------ passes (loops of the calling kernel)
    @ti.func
    def _density_pass(self):
        self.diffusion_power[None] = 0.0
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                power = self._density_rate(i)
                if ti.static(len(self.density_terms) > 0):
                    self.diffusion_power[None] += power

    @ti.func
    def _density_rate(self, i):
        """drho_i (and the bulk term's s_i); returns m_i p_i / rho_i^2 D_i, the power of delta-SPH."""
        rho_i = self.p.rho[i]
        acc = self.Continuity(s=0.0, v_i=self.p.vel[i], rho_i=rho_i)  # the sums start at 0
        self.grid.for_each_neighbor(i, self.p.pos, ti.static(self._by_kind(self._continuity, self._divergence)), acc)
        d_i = 0.0 * rho_i
        for k in ti.static(range(len(self.density_terms))):
            d_i += self.density_terms[k].total(i, acc)
        self.p.drho[i] = rho_i * acc.s + d_i
        for k in ti.static(range(len(self.viscous))):
            self.viscous[k].continuity(i, acc.s)
        return ti.cast(self.p.mass[i] * self.eos.pressure(rho_i) / rho_i**2 * d_i, self.real_sum)

    @ti.func
    def _force_pass(self):
        for k in ti.static(range(len(self.forces))):
            self.forces[k].reset()
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self._acceleration(i)

    @ti.func
    def _acceleration(self, i):
        """acc_i, at t^(n+1); the terms' sums."""
        rho_i = self.p.rho[i]
        acc = self.Force(a=self.p.pos[i] * 0.0, inv_rho_i=self.p.inv_rho[i], rho_i=rho_i, v_i=self.p.vel[i])
        for k in ti.static(range(len(self.forces))):
            self.forces[k].start(i, acc)
        bodies = ti.static(self._by_kind(self._momentum, self._momentum_wall))
        self.grid.for_each_neighbor_buffered(i, self.p.pos, bodies, acc)
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].force_store(i, acc)
        t = self.time.get() + self.dt_step[None]
        a = acc.a
        for k in ti.static(range(len(self.forces))):
            a = self.forces[k].acceleration(i, t, acc, a)
            self.forces[k].store(i, acc)
        self.p.acc[i] = a
        for k in ti.static(range(len(self.forces))):
            self.forces[k].gather(i, acc)

    @ti.func
    def _sort(self):
        self.grid.build(self.p.pos)
        self.p.reorder(self.grid.order)

    @ti.func
    def _forces(self):
        if ti.static(self.has_walls):
            self.walls.extrapolate()
        self._per_particle_factors()
        self._force_pass()

    @ti.func
    def _per_particle_factors(self):
        """1 / rho (and the terms' factors: p / rho^2) of every particle, once, for the pair terms of the pass."""
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            inv_rho = 1.0 / self.p.rho[i]
            self.p.inv_rho[i] = inv_rho
            for k in ti.static(range(len(self.forces))):
                self.forces[k].factors(i, inv_rho)

    # ------------------------------------------------------------ integrator
    @ti.func
    def _begin(self):
        """This step's dt: the rule's, cut so that t lands on t_stop and never passes it (there dt = 0, and a
        step with dt = 0 changes nothing)."""
        dt, _ = self._rule()
        remaining = self.t_stop[None] - self.time.get()
        self.lands[None] = 0
        step = dt
        if remaining <= 1e-6 * dt:
            step = 0.0
            self.time.assign(ti.max(self.t_stop[None], self.time.get()))
        elif remaining <= dt:
            step = remaining
            self.lands[None] = 1
        self.dt_step[None] = step
        if self.dt_first[None] == 0.0 and step > 0.0:
            self.dt_first[None] = dt

    @ti.func
    def _half_drift(self):
        """v^(n+1/2) = v^n + dt/2 a^n, x^(n+1/2) = x^n + dt/2 v^(n+1/2), and rho^(n+1/2) predicted with the last
        step's rate, rho^n + dt/2 drho^(n-1/2) (an O(dt^2) error, so the midpoint rule below stays second order).
        x^(n+1/2) is not wrapped on a periodic axis: the density pass scans the cell lists of x^n around it."""
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                dt = self.dt_step[None]
                v = self.p.vel[i] + 0.5 * dt * self.p.acc[i]
                self.p.vel[i] = v
                self.p.pos[i] += 0.5 * dt * v
                self.rho_start[i] = self.p.rho[i]
                self.p.rho[i] += 0.5 * dt * self.p.drho[i]
            self.p.inv_rho[i] = 1.0 / self.p.rho[i]  # for the density pass

    @ti.func
    def _drift(self):
        """rho^(n+1) = rho^n + dt drho(x^(n+1/2), v^(n+1/2), rho^(n+1/2)), x^(n+1) = x^(n+1/2) + dt/2 v^(n+1/2)."""
        self.diffused.add(self.dt_step[None] * self.diffusion_power[None])
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                dt = self.dt_step[None]
                self.p.rho[i] = self.rho_start[i] + dt * self.p.drho[i]
                self.p.pos[i] = self.grid.wrap(self.p.pos[i] + 0.5 * dt * self.p.vel[i])
                if ti.static(self.check_crossing):
                    self.crossing.check(self.p.pos[i])

    @ti.func
    def _end_kick(self):
        """The second half kick, and max |v|, max |a| for the next step's dt (and the shift)."""
        for k in ti.static(range(len(EXTREMES))):
            self.extremes[k] = 0.0
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                v = self.p.vel[i] + 0.5 * self.dt_step[None] * self.p.acc[i]
                self.p.vel[i] = v
                _raise(self.extremes, ti.static(_X["max_speed"]), v.norm())
                _raise(self.extremes, ti.static(_X["max_acceleration"]), self.p.acc[i].norm())

    @ti.func
    def _finish(self):
        dt = self.dt_step[None]
        if dt > 0.0:
            if self.lands[None] == 1:
                self.time.assign(self.t_stop[None])
            else:
                self.time.add(dt)
            self.step_count[None] += 1
            for k in ti.static(range(len(self.forces))):
                self.forces[k].integrate(dt)
        if ti.static(self.has_relaxation):
            self.running["relaxed"].add(self.relaxation.energy[None])
            self.relaxation.energy[None] = 0.0

    @ti.func
    def _shift(self):
        moved = ti.cast(self.dt_step[None] > 0.0, self.p.dtype)  # a step with dt = 0 shifts nothing
        for k in ti.static(range(len(self.movers))):
            self.movers[k].move(self.extremes[ti.static(_X["max_speed"])] * moved)

    @ti.func
    def _relax_midpoint(self):
        self.relaxation.velocity(self.time.get() + 0.5 * self.dt_step[None])
        self.relaxation.density(False)

    @ti.func
    def _relax_density(self):
        self.relaxation.density(True)

    @ti.func
    def _relax_velocity(self):
        self.relaxation.velocity(self.time.get() + self.dt_step[None])

    def _phases(self):
        """The step as (part, func): each func's loops are top-level loops of the one step kernel; the buffer
        zones' resets and the shift only where a case has them."""
        relax = self.has_relaxation

        def relaxed(func):
            return (("integrate", func),) if relax else ()
        steps = (("integrate", self._begin), ("integrate", self._half_drift), *relaxed(self._relax_midpoint),
                 ("density", self._density_pass),  # at x^(n+1/2), v^(n+1/2), on the cell lists of x^n
                 ("integrate", self._drift), *relaxed(self._relax_density), ("neighbours", self._sort),
                 ("forces", self._forces),  # at x^(n+1), rho^(n+1)
                 ("integrate", self._end_kick), *relaxed(self._relax_velocity), ("integrate", self._finish))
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
        """The cell lists of restored positions (already in cell order: the permutation is the identity)."""
        self._sort()
        self.dt_step[None] = 0.0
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
        cell lists and the renormalised density gradient that the second one's density pass reads); no kernel of
        its own to compile."""
        self._step()
        self._step()

    def rates(self) -> None:
        """acc and drho of the state as it stands (after ``state.put``, say); t and the state do not move."""
        t_stop = self.t_stop[None]
        self.stop_at(self.clock().t)
        self._rates()
        self.stop_at(t_stop)

    def stop_at(self, t: float) -> None:
        """No step goes past t (the last one lands on it)."""
        self.t_stop[None] = t

    # ------------------------------------------------------------ time step
    @ti.func
    def _rule(self):
        """dt = min(C_cfl h / (c0 + |v|max), C_visc h^2 / nu, C_force sqrt(h / |a|max)) and which limit set it."""
        dt = ti.cast(0.0, self.p.dtype)
        limit = 0
        if ti.static(self.has_fixed_dt):
            dt = self.dt_fixed[None]
            limit = ti.static(LIMITS.index("fixed"))
        else:
            vmax, amax = self.extremes[ti.static(_X["max_speed"])], self.extremes[ti.static(_X["max_acceleration"])]
            dt = self.cfl * self.h / (self.c0 + vmax)
            if ti.static(self.viscous_dt > 0.0):
                viscous = self.viscous_dt
                if viscous < dt:
                    dt, limit = viscous, ti.static(LIMITS.index("viscous"))
            if amax > 0:
                force = self.force_factor * ti.sqrt(self.h / amax)
                if force < dt:
                    dt, limit = force, ti.static(LIMITS.index("force"))
            # no particle moves farther than the cells' margin m in half a step: dt/2 (|v|max + dt/2 |a|max) <= m
            m = self.grid.margin
            moves = 4.0 * m / (vmax + ti.sqrt(vmax * vmax + 4.0 * amax * m))
            if moves < dt:
                dt, limit = moves, ti.static(LIMITS.index("neighbours"))
        return dt, limit

    @ti.func
    def _write_clock(self, row: ti.template(), counts: ti.template()):
        dt, limit = self._rule()
        counts[ti.static(COUNTS.index("step"))] = self.step_count[None]
        counts[ti.static(COUNTS.index("limit"))] = limit
        counts[ti.static(COUNTS.index("reached"))] = ti.cast(self.time.get() >= self.t_stop[None], ti.i32)
        row[ti.static(ROW.index("dt"))] = dt
        row[ti.static(ROW.index("dt0"))] = self.dt_first[None]
        for name in ti.static(RUNNING):
            row[ti.static(ROW.index(name))] = 0.0
            row[ti.static(ROW.index(name + "_comp"))] = 0.0
            if ti.static(name in self.running):
                row[ti.static(ROW.index(name))] = self.running[name].get()
                row[ti.static(ROW.index(name + "_comp"))] = self.running[name].compensation()

    @ti.kernel
    def _read_clock(self, row: ti.types.ndarray(), counts: ti.types.ndarray()):
        self._write_clock(row, counts)

    def _clock_from(self, row, counts) -> Clock:
        return Clock(t=float(row[ROW.index("t")]), reached=bool(counts[COUNTS.index("reached")]),
                     steps=int(counts[COUNTS.index("step")]),
                     dt=float(row[ROW.index("dt")]), dt_limit=LIMITS[int(counts[COUNTS.index("limit")])],
                     dt0=float(row[ROW.index("dt0")]) or None)

    def clock(self) -> Clock:
        """t, steps, the rule's dt at the current state and its limit, the first step's dt."""
        row, counts = self._outputs()
        self._read_clock(row, counts)
        return self._clock_from(row, counts)

    def _outputs(self):
        """Host arrays the read-back kernels write into (by ROW and COUNTS)."""
        return np.zeros(len(ROW), np.float64 if self.real_sum == ti.f64 else np.float32), \
            np.zeros(len(COUNTS), np.int32)

    @property
    def t(self) -> float:
        return self.clock().t

    # ------------------------------------------------------------ derived fields
    @ti.func
    def _curl(self, i, j, dr, r, acc: ti.template()):
        # curl v_i = sum_j V_j (v_j - v_i) x grad_i W_ij (fluid neighbours)
        if self.p.kind[j] == FLUID:
            dv = (self.p.vel[j] - self.p.vel[i]) * self.p.mass[j] / self.p.rho[j]
            g = self.kernel.grad(dr, r)
            if ti.static(self.dim == 2):
                acc[2] += dv[1] * g[0] - dv[0] * g[1]
            else:
                acc += ti.Vector([g[1] * dv[2] - g[2] * dv[1], g[2] * dv[0] - g[0] * dv[2],
                                  g[0] * dv[1] - g[1] * dv[0]])

    @ti.kernel
    def _vorticity(self, out: ti.types.ndarray()):
        for i in self.p.pos:
            acc = ti.Vector([0.0, 0.0, 0.0], self.p.dtype)
            if self.p.kind[i] == FLUID:
                self.grid.for_each_neighbor(i, self.p.pos, self._curl, acc)
            out[i] = acc[2] if ti.static(self.dim == 2) else acc.norm()

    def vorticity(self) -> np.ndarray:
        """Vorticity of every particle (2-D: the z component; 3-D: its magnitude), 0 on walls."""
        out = np.zeros(self.p.n, dtype=self.p.real)
        self._vorticity(out)
        return out

    # ------------------------------------------------------------ diagnostics
    @ti.func
    def _finite(self, y):
        """y is neither inf nor NaN, read from the exponent bits (fast-math code may assume NaN away)."""
        ok = True
        if ti.static(self.p.dtype == ti.f64):
            ok = (ti.bit_cast(y, ti.i64) & ti.i64(0x7FF0000000000000)) != ti.i64(0x7FF0000000000000)
        else:
            ok = (ti.bit_cast(y, ti.i32) & 0x7F800000) != 0x7F800000
        return ok

    @ti.func
    def _finite_vector(self, v):
        ok = True
        for d in ti.static(range(self.dim)):
            ok = ok and self._finite(v[d])
        return ok

    @ti.kernel
    def _reduce(self, row: ti.types.ndarray(), counts: ti.types.ndarray()):
        """The diagnostics sums and the clock into row and counts, with the health flags: the first
        non-finite particle, escapes from the domain, wall crossings."""
        for k in ti.static(range(len(SUMS))):
            self.sums[k] = 0.0
        self.first_bad[None] = 4 * self.p.n
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            quantity = -1
            if not self._finite(self.p.rho[i]):
                quantity = 2
            if not self._finite_vector(self.p.vel[i]):
                quantity = 1
            if not self._finite_vector(self.p.pos[i]):
                quantity = 0
            if quantity >= 0:
                ti.atomic_min(self.first_bad[None], 4 * i + quantity)
            if self.p.kind[i] == FLUID:
                m = ti.cast(self.p.mass[i], self.real_sum)
                v = ti.cast(self.p.vel[i], self.real_sum)
                rho = ti.cast(self.p.rho[i], self.real_sum)
                self.sums[ti.static(SUMS.index("kinetic"))] += 0.5 * m * v.norm_sqr()
                for k in ti.static(range(len(self.forces))):
                    if ti.static(self.forces[k].has_potential):
                        self.sums[ti.static(SUMS.index("potential"))] += self.forces[k].potential(i)
                self.sums[ti.static(SUMS.index("internal"))] += m * self.eos.internal_energy(rho)
                _raise(self.sums, ti.static(SUMS.index("max_speed")), v.norm())
                _raise(self.sums, ti.static(SUMS.index("max_density_deviation")),
                       ti.abs(rho - self.eos.rho0) / self.eos.rho0)
        for k in ti.static(range(len(SUMS))):
            row[ti.static(ROW.index(SUMS[k]))] = self.sums[k]
        for name in ti.static(READOUTS):
            row[ti.static(ROW.index(name))] = 0.0
            if ti.static(name in self.readouts):
                row[ti.static(ROW.index(name))] = self.readouts[name][None]
        row[ti.static(ROW.index("deepest"))] = 0.0
        if ti.static(self.check_crossing):
            row[ti.static(ROW.index("deepest"))] = self.crossing.deepest[None]
        counts[ti.static(COUNTS.index("escaped"))] = self.grid.escaped[None]
        counts[ti.static(COUNTS.index("crowded"))] = 0
        if ti.static(self.grid.buffered):
            counts[ti.static(COUNTS.index("crowded"))] = self.grid.crowded[None]
        counts[ti.static(COUNTS.index("bad"))] = self.first_bad[None]
        self._write_clock(row, counts)

    def diagnostics(self) -> dict:
        """The diagnostics row, by name; the health flags read with it are kept for ``health``."""
        values, counts = self._outputs()
        self._reduce(values, counts)
        got = {name: float(values[k]) for k, name in enumerate(ROW)}
        self._flags = {"bad": int(counts[COUNTS.index("bad")]), "escaped": int(counts[COUNTS.index("escaped")]),
                       "crowded": int(counts[COUNTS.index("crowded")]),
                       "deepest": got["deepest"]}
        self.row_clock = self._clock_from(values, counts)
        self._row_state = self._state_from(values, counts)
        dissipated = 0.0 - got["dissipated"]  # the energy dissipated (>= 0): the running sum integrates the power
        budget = got["kinetic"] + got["potential"] + got["internal"] + got["wall_energy"] + dissipated - \
            got["diffused"] - got["wall_work"] - got["body_work"] - got["relaxed"]
        clock = self.row_clock
        return {"t": clock.t, "step": clock.steps, "dt": clock.dt, "dt_limit": clock.dt_limit,
                **{k: got[k] for k in ("kinetic", "potential", "internal", "wall_energy", "dissipation_power")},
                "dissipated": dissipated, "diffused": got["diffused"],
                **{name: got[name] for name in ("wall_work", "body_work", "relaxed") if name in self.running},
                "budget": budget, "max_speed": got["max_speed"], "max_density_deviation": got["max_density_deviation"]}

    def _state_from(self, row, counts) -> dict:
        """The clocks and running sums a checkpoint holds, from read-back arrays."""
        clock = self._clock_from(row, counts)
        data = {"t": float(row[ROW.index("t")]), "steps": clock.steps,
                "dt0": math.nan if clock.dt0 is None else clock.dt0}
        for name in self.running:
            if name != "t":
                data[name] = float(row[ROW.index(name)])
        if self.time.compensated:  # the compensations of the f32 sums
            data.update({f"{name}_comp": float(row[ROW.index(f"{name}_comp")]) for name in self.running})
        return data

    def _clock_state(self) -> dict:
        row, counts = self._outputs()
        self._read_clock(row, counts)
        return self._state_from(row, counts)

    def checkpoint(self) -> dict:
        """Everything the next step reads: the state, its rates and the clocks (a resume is bit for bit)."""
        return {**self.arrays(), **self._clock_state()}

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
        for name, sum_ in self.running.items():
            sum_.load(float(data.get(name, 0.0)), float(data.get(f"{name}_comp", 0.0)))
        self.step_count[None] = int(data["steps"])
        dt0 = float(data["dt0"])
        self.dt_first[None] = 0.0 if math.isnan(dt0) else dt0
        self._resume()

    def pressure(self, rho: np.ndarray) -> np.ndarray:
        return self.eos.c0**2 * (rho - self.eos.rho0) + self.eos.p_b

    def health(self):
        """None when the state of the last ``diagnostics`` row is usable, else a message naming the first bad
        particle and quantity."""
        t = self.row_clock.t
        bad, n = int(self._flags["bad"]), self.p.n
        if bad < 4 * n:
            k, quantity = divmod(bad, 4)
            name = ("pos", "vel", "rho")[quantity]
            return f"{name} of particle {k} is not finite ({getattr(self.p, name).to_numpy()[k]}) at t = {t:.6g}"
        if self._flags["deepest"] > 0.0:
            k, deepest = self.crossing.crossed()
            where = f"particle {k} is inside at {self.p.pos.to_numpy()[k]}" if k >= 0 else "it has left the wall again"
            return (f"a fluid particle crossed a wall: it went {deepest / self.dx:.3g} dx into wall material "
                    f"(stop_if.wall_penetration = {self.crossing.tolerance / self.dx:g} dx); {where} "
                    f"(t = {t:.6g})")
        if self._flags["escaped"] >= 0:
            lo, hi = self.domain
            pos = self.p.pos.to_numpy()
            closed = ~np.asarray(self.grid.periodic)
            out = np.any(((pos < lo) | (pos >= hi))[:, closed], axis=1)
            k = int(np.argmax(out))
            return f"particle {k} left the domain [{lo}, {hi}] at position {pos[k]} (t = {t:.6g})"
        if self._flags["crowded"] > 0:
            return (f"a particle had {self._flags['crowded']} neighbours within the kernel support, more than the "
                    f"force pass's buffer holds ({self.grid.capacity}: twice a lattice's, and 16): the fluid is "
                    f"compressed twice over (t = {t:.6g})")
        return None


def make(cfg):
    """The scene and the solver of a validated case, on the backend it names."""
    backend.init(cfg.arch, cfg.precision)
    scene = build(cfg)
    return scene, Solver(cfg, scene)
