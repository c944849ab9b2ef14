"""Weakly-compressible SPH solver: the step, its neighbour passes and the time integrator.

Equations (PHYSICS.md), for fluid particle a:
    drho_a/dt = rho_a sum_b V_b v_ab . grad_a W_ab  [+ delta-SPH diffusion]
    dv_a/dt   = -sum_b m_b P_ab grad_a W_ab + a_visc_a + g,
    P_ab = p_a / rho_a^2 + p_b / rho_b^2  (pressure_gradient: symmetric, the default)
    P_ab = (p_a + p_b) / (rho_a rho_b)    (pressure_gradient: conjugate; the delta-SPH pair, Antuono et al. 2010)
The conjugate form is the energy conjugate of this continuity form: the pressure work equals minus the change of
stored energy pair by pair, so E_kin + E_pot + E_int (+ E_wall of the wall repulsion) minus the viscous and
diffusive work is conserved by the semi-discrete equations and the budget closes at the integrator's order
(Taylor-Green: 3.4e-4, 8.3e-5, 2.1e-5 as dt halves). The symmetric form leaves an O(Mach^2) imbalance (0.5 % of
the kinetic energy, at any dt) but holds fluid off walls better (with the conjugate form a near-inviscid dam
break at a/dx = 20 lost a particle through the far wall at t = 0.47 s, before the wall repulsion existed).
Integrator: kick-drift-kick leapfrog with (x, rho) drifted together by the half-step velocity, second order and
time-symmetric:
    v^(n+1/2) = v^n + dt/2 a^n,   x^(n+1) = x^n + dt v^(n+1/2),
    rho^(n+1) = rho^n + dt/2 [drho(x^n, v^(n+1/2)) + drho(x^(n+1), v^(n+1/2))],
    v^(n+1)   = v^(n+1/2) + dt/2 a(x^(n+1), rho^(n+1)).
Both density rates use the same v^(n+1/2): an update that mixes drho(v^(n-1/2)) and drho(v^(n+1/2)) amplifies
acoustic modes by (1 + (k c dt)^2 / 2) a step (seen as pressure layering in a tank at rest).
Time step: dt = min(C_cfl h / (c0 + |v|max), C_visc h^2 / nu, C_force sqrt(h / |a|max)).
Only the features a scene asks for are compiled in (``ti.static``) and allocated.
"""

import math
import time

import numpy as np
import taichi as ti

from .body_force import BodyForce
from .diffusion import DensityDiffusion
from .eos import StateEquation
from .kernels import SmoothingKernel
from .neighbors import CellGrid
from .particles import FLUID, Particles
from .shifting import Shifting
from .viscosity import REGISTRY, Context
from .viscosity import bulk as bulk_term
from .walls import AdamiWalls, WallCrossing, WallRepulsion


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
        self.time_cfg = cfg.time
        n = len(scene.pos)
        self.p = Particles(n, cfg.dim, dtype)
        self.kernel = SmoothingKernel(cfg.kernel.type, cfg.dim, cfg.h)
        self.grid = CellGrid(n, cfg.dim, scene.lo, scene.hi, scene.periodic, self.kernel.support)
        self.domain = (np.asarray(scene.lo), np.asarray(scene.hi))
        self.eos = StateEquation(cfg.fluid.rho0, cfg.fluid.c0, cfg.fluid.p_b)
        g = cfg.gravity
        self.gravity = BodyForce(g) if g is not None and any(g) else None
        self.walls = AdamiWalls(self.p, self.grid, self.kernel, self.eos, self.gravity,
                                cfg.walls.slip == "no_slip") if scene.n_wall else None
        self.repulsion = WallRepulsion(cfg.walls.repulsion, cfg.fluid.c0, cfg.dx) \
            if self.walls is not None and cfg.walls.repulsion > 0 else None
        self.crossing = WallCrossing(self.p, scene.solids, scene.periodic, cfg.stop_if.wall_penetration * cfg.dx) \
            if scene.solids else None
        dd = cfg.density_diffusion
        self.diffusion = DensityDiffusion(dd.type, dd.delta, cfg.h, cfg.fluid.c0, self.p, self.grid,
                                          self.kernel) if dd.type != "none" else None
        sh = cfg.shifting
        self.shifting = Shifting(sh.R, sh.n, cfg.time.cfl, cfg.fluid.c0, cfg.dx, self.p, self.grid,
                                 self.kernel) if sh.type != "none" else None
        model = REGISTRY[cfg.viscosity.model]
        ctx = Context(dim=cfg.dim, h=cfg.h, c0=cfg.fluid.c0, rho0=cfg.fluid.rho0)
        self.effective = model.effective(cfg.viscosity.params, ctx)
        self.viscosity = model.Model(cfg.viscosity.params, ctx, self.p) if model.Model else None
        self.bulk = None
        if cfg.viscosity.bulk is not None:
            lam = cfg.viscosity.bulk.second_viscosity(self.effective.mu, cfg.dim)
            self.effective = self.effective.with_lambda(lam, ctx)
            self.bulk = bulk_term.Model(cfg.viscosity.bulk, self.effective, ctx, self.p)
        # compile-time switches
        self.has_gravity = self.gravity is not None
        self.conjugate_pressure = cfg.pressure_gradient == "conjugate"
        self.has_diffusion = self.diffusion is not None
        self.check_crossing = self.crossing is not None
        self.has_repulsion = self.repulsion is not None
        self.has_viscosity = self.viscosity is not None
        self.has_bulk = self.bulk is not None
        self.wall_friction = self.walls is not None and self.walls.no_slip

        self.extremes = ti.field(dtype, 2)  # max |v|, max |a| over fluid
        self.power = ti.field(ti.f64, ())  # viscous dissipation power sum_a m_a v_a . a_visc_a
        self.dissipated = ti.field(ti.f64, ())  # its time integral
        # delta-SPH changes the stored energy by sum_a m_a (p_a / rho_a^2) D_a: its power and time integral
        self.diffusion_power = ti.field(ti.f64, ())
        self.diffused = ti.field(ti.f64, ())
        self.sums = ti.field(ti.f64, 5)  # E_kin, E_pot, E_int, max |v|, max |rho - rho0| / rho0
        # the renormalised density gradient (Antuono delta-SPH) rides along the force pass: one traversal less
        self.fused_gradient = self.diffusion is not None and self.diffusion.renormalised
        extra = dict(L=ti.types.matrix(cfg.dim, cfg.dim, dtype), g=ti.types.vector(cfg.dim, dtype)) \
            if self.fused_gradient else {}
        if self.has_repulsion:
            extra["phi"] = dtype
        # v_i, rho_i: read once per particle; read per pair (LLVM vectorises the continuity pair loop) they were
        # 8-lane gathers, and the density pass took 12.0 instead of 10.2 ms at 1e5 particles
        self.Continuity = ti.types.struct(s=dtype, v_i=ti.types.vector(cfg.dim, dtype), rho_i=dtype,
                                          **(self.diffusion.accumulator() if self.has_diffusion else {}))
        self.Force = ti.types.struct(a=ti.types.vector(cfg.dim, dtype), visc=ti.types.vector(cfg.dim, dtype),
                                     p_i=dtype, inv_rho_i=dtype, **extra)
        self.t, self.steps, self.dt, self.dt_limit = 0.0, 0, 0.0, ""
        self.dt0 = None
        self.profile = None  # a dict of seconds per part of the step, when timing is wanted
        # fields read after a sort before they are recomputed: the renormalised density gradient of the last force
        # pass (by the density pass after the sort), and acc after shifting (by the next step's first kick)
        self.p.carry(((self.diffusion.grad_rho,) if self.fused_gradient else ()) +
                     ((self.p.acc,) if self.shifting is not None else ()))
        # every field above exists before the first kernel runs (this load): fields made later live in another
        # SNode tree, and a pair loop reading one of those ran 1.6x slower (the Antuono gradient: 25.6 -> 16.5 ms)
        self.p.load(scene.state())
        self._rates()

    # ------------------------------------------------------------ pair terms
    @ti.func
    def _continuity(self, i, j, dr, r, acc: ti.template()):
        # acc.s: s_i = sum_j V_j v_ij . grad_i W_ij (a wall contributes its prescribed velocity, stored in vel);
        # acc.D (and acc.m): delta-SPH diffusion
        vf = self.kernel.F(r) * self.p.mass[j] / self.p.rho[j]  # grad_i W_ij V_j = -r_ij vf
        acc.s -= vf * (acc.v_i - self.p.vel[j]).dot(dr)
        if ti.static(self.has_diffusion):
            if self.p.kind[j] == FLUID:
                self.diffusion.pair(i, j, dr, vf, acc)

    @ti.func
    def _momentum(self, i, j, dr, r, acc: ti.template()):
        f = self.kernel.F(r)  # once per pair: grad_i W_ij = -r_ij f
        inv_rho_j = 1.0 / self.p.rho[j]
        if ti.static(self.fused_gradient):
            if self.p.kind[j] == FLUID:
                self.diffusion.gradient_pair(i, j, dr, f * self.p.mass[j] * inv_rho_j, acc)
        grad = -dr * f
        p_j = self.eos.pressure(self.p.rho[j])
        pair = 0.0 * inv_rho_j
        if ti.static(self.conjugate_pressure):
            pair = (acc.p_i + p_j) * acc.inv_rho_i * inv_rho_j
        else:
            pair = acc.p_i * acc.inv_rho_i**2 + p_j * inv_rho_j**2
        if ti.static(self.has_repulsion):
            if self.p.kind[j] != FLUID:
                self.repulsion.pair(dr, r, acc)
        acc.a -= self.p.mass[j] * pair * grad
        if ti.static(self.has_viscosity):
            if self.p.kind[j] == FLUID:
                acc.visc += self.viscosity.pair(i, j, dr, r, f, self.p.vel[i] - self.p.vel[j])
                if ti.static(self.has_bulk):
                    acc.visc += self.bulk.pair(i, j, dr, r, f, self.bulk.s[j])
            elif ti.static(self.wall_friction):
                acc.visc += self.viscosity.pair(i, j, dr, r, f, self.p.vel[i] - self.walls.viscous_velocity(j))
                if ti.static(self.has_bulk):
                    acc.visc += self.bulk.pair(i, j, dr, r, f, self.bulk.s[i])

    # ------------------------------------------------------------ passes
    @ti.kernel
    def _density_pass(self):
        self.diffusion_power[None] = 0.0
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                power = self._density_rate(i)
                if ti.static(self.has_diffusion):
                    self.diffusion_power[None] += power

    @ti.func
    def _density_rate(self, i):
        """drho_i (and the bulk term's s_i); returns m_i p_i / rho_i^2 D_i, the power of delta-SPH."""
        rho_i = self.p.rho[i]
        acc = self.Continuity(s=0.0, v_i=self.p.vel[i], rho_i=rho_i)  # the sums start at 0
        self.grid.for_each_neighbor(i, self.p.pos, self._continuity, acc)
        diffusion = 0.0 * rho_i
        if ti.static(self.has_diffusion):
            diffusion = self.diffusion.total(i, acc)
        self.p.drho[i] = rho_i * acc.s + diffusion
        if ti.static(self.has_bulk):
            self.bulk.s[i] = acc.s
        return ti.cast(self.p.mass[i] * self.eos.pressure(rho_i) / rho_i**2 * diffusion, ti.f64)

    @ti.kernel
    def _force_pass(self):
        self.power[None] = 0.0
        if ti.static(self.has_repulsion):
            self.repulsion.energy[None] = 0.0
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                sums = self._acceleration(i)
                if ti.static(self.has_viscosity):
                    self.power[None] += sums[0]
                if ti.static(self.has_repulsion):
                    if sums[1] > 0.0:
                        self.repulsion.energy[None] += sums[1]

    @ti.func
    def _acceleration(self, i):
        """acc_i; returns (m_i v_i . a_visc_i, m_i phi_i): its viscous power and wall-repulsion energy."""
        rho_i = self.p.rho[i]
        zero = self.p.pos[i] * 0.0
        acc = self.Force(a=zero, visc=zero, p_i=self.eos.pressure(rho_i), inv_rho_i=1.0 / rho_i)  # L, g, phi: 0
        self.grid.for_each_neighbor(i, self.p.pos, self._momentum, acc)
        if ti.static(self.fused_gradient):
            self.diffusion.store_gradient(i, acc)
        a = acc.a + acc.visc
        if ti.static(self.has_gravity):
            a += self.gravity.value()
        self.p.acc[i] = a
        out = ti.Vector([self.p.mass[i] * self.p.vel[i].dot(acc.visc), 0.0], ti.f64)
        if ti.static(self.has_repulsion):
            out[1] = self.p.mass[i] * acc.phi
        return out

    # ------------------------------------------------------------ integrator
    @ti.kernel
    def _kick(self, dt: float):
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self.p.vel[i] += 0.5 * dt * self.p.acc[i]

    @ti.kernel
    def _drift(self, dt: float):
        self.diffused[None] += 0.5 * dt * self.diffusion_power[None]  # the half step of rho just below
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self.p.rho[i] += 0.5 * dt * self.p.drho[i]
                self.p.pos[i] = self.grid.wrap(self.p.pos[i] + dt * self.p.vel[i])
                if ti.static(self.check_crossing):
                    self.crossing.check(self.p.pos[i])

    @ti.kernel
    def _kick_density(self, dt: float):
        self.diffused[None] += 0.5 * dt * self.diffusion_power[None]
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self.p.rho[i] += 0.5 * dt * self.p.drho[i]

    @ti.kernel
    def _account_dissipation(self, dt: float):
        self.dissipated[None] += dt * self.power[None]

    def _sort(self):
        self.grid.build(self.p.pos)
        self.p.reorder(self.grid.order)

    def _forces(self):
        if self.walls is not None:
            self.walls.extrapolate()
        self._force_pass()

    def _rates(self):
        """Neighbour search and both passes at the current state (start-up)."""
        self._sort()
        if self.fused_gradient:
            self.diffusion.renormalised_gradient()
        self._density_pass()
        self._forces()

    def _phases(self, dt: float):
        """The step as (part, call) pairs; ``profile`` times the parts."""
        return (("integrate", lambda: self._kick(dt)),
                ("density", self._density_pass),  # at x^n (lists still valid), v^(n+1/2)
                ("integrate", lambda: self._drift(dt)),
                ("neighbours", self._sort),
                ("density", self._density_pass),  # at x^(n+1), v^(n+1/2)
                ("integrate", lambda: self._kick_density(dt)),
                ("forces", self._forces),
                ("integrate", lambda: self._kick(dt)),
                ("integrate", lambda: self._account_dissipation(dt))) + self._shift_phases()

    def _shift_phases(self):
        if self.shifting is None:
            return ()
        return (("shifting", lambda: self.shifting.apply(self._max_speed())), ("neighbours", self._sort))

    def _max_speed(self) -> float:
        return float(self._extremes()[0])

    def step(self, max_dt: float = math.inf) -> float:
        dt = min(self.time_step(), max_dt)
        for part, call in self._phases(dt):
            if self.profile is None:
                call()
            else:
                ti.sync()
                start = time.perf_counter()
                call()
                ti.sync()
                self.profile[part] = self.profile.get(part, 0.0) + time.perf_counter() - start
        self.t += dt
        self.steps += 1
        return dt

    # ------------------------------------------------------------ time step
    @ti.kernel
    def _extremes(self) -> ti.types.vector(2, float):
        """(max |v|, max |a|) over fluid: returned, not read back by to_numpy (a kernel launch less a step)."""
        self.extremes[0] = 0.0
        self.extremes[1] = 0.0
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                _raise(self.extremes, 0, self.p.vel[i].norm())
                _raise(self.extremes, 1, self.p.acc[i].norm())
        return ti.Vector([self.extremes[0], self.extremes[1]])

    def time_step(self) -> float:
        if self.time_cfg.dt is not None:
            self.dt, self.dt_limit = self.time_cfg.dt, "fixed"
            return self.dt
        vmax, amax = (float(x) for x in self._extremes())
        tc = self.time_cfg
        limits = {"cfl": tc.cfl * self.h / (self.c0 + vmax)}
        if self.effective is not None and self.effective.diffusivity > 0:
            limits["viscous"] = tc.viscous_factor * self.h**2 / self.effective.diffusivity
        if amax > 0:
            limits["force"] = tc.force_factor * math.sqrt(self.h / amax)
        self.dt_limit = min(limits, key=limits.get)
        self.dt = limits[self.dt_limit]
        if self.dt0 is None:
            self.dt0 = self.dt
        return self.dt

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
    @ti.kernel
    def _reduce(self):
        for k in ti.static(range(5)):
            self.sums[k] = 0.0
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                m = ti.cast(self.p.mass[i], ti.f64)
                v = ti.cast(self.p.vel[i], ti.f64)
                rho = ti.cast(self.p.rho[i], ti.f64)
                self.sums[0] += 0.5 * m * v.norm_sqr()
                if ti.static(self.has_gravity):
                    self.sums[1] -= m * ti.cast(self.gravity.value(), ti.f64).dot(ti.cast(self.p.pos[i], ti.f64))
                self.sums[2] += m * self.eos.internal_energy(rho)
                _raise(self.sums, 3, v.norm())
                _raise(self.sums, 4, ti.abs(rho - self.eos.rho0) / self.eos.rho0)

    def diagnostics(self) -> dict:
        self._reduce()
        kin, pot, internal, vmax, drho = (float(x) for x in self.sums.to_numpy())
        wall = float(self.repulsion.energy[None]) if self.repulsion is not None else 0.0
        return {"t": self.t, "step": self.steps, "dt": self.dt, "dt_limit": self.dt_limit,
                "kinetic": kin, "potential": pot, "internal": internal, "wall_energy": wall,
                "dissipation_power": float(self.power[None]), "dissipated": float(self.dissipated[None]),
                "diffused": float(self.diffused[None]),
                "budget": kin + pot + internal + wall - float(self.dissipated[None]) - float(self.diffused[None]),
                "max_speed": vmax, "max_density_deviation": drho}

    def checkpoint(self) -> dict:
        """Everything the next step reads: the state, its rates and the clocks (a resume is bit for bit)."""
        data = {**self.p.state(), "acc": self.p.acc.to_numpy(), "drho": self.p.drho.to_numpy(),
                "t": self.t, "steps": self.steps, "dt0": math.nan if self.dt0 is None else self.dt0, "dissipated": float(self.dissipated[None]),
                "diffused": float(self.diffused[None])}
        if self.diffusion is not None and self.diffusion.renormalised:
            data["grad_rho"] = self.diffusion.grad_rho.to_numpy()
        return data

    def restore(self, data: dict) -> None:
        self.p.load(data)
        self.p.acc.from_numpy(np.asarray(data["acc"], dtype=self.p.real))
        self.p.drho.from_numpy(np.asarray(data["drho"], dtype=self.p.real))
        if "grad_rho" in data:
            self.diffusion.grad_rho.from_numpy(np.asarray(data["grad_rho"], dtype=self.p.real))
        self.t, self.steps, self.dt0 = float(data["t"]), int(data["steps"]), float(data["dt0"])
        self.dt0 = None if math.isnan(self.dt0) else self.dt0
        self.dissipated[None] = float(data["dissipated"])
        self.diffused[None] = float(data["diffused"])
        self._sort()  # the cell lists of the saved positions (already in cell order: the permutation is the identity)

    def pressure(self, rho: np.ndarray) -> np.ndarray:
        return self.eos.c0**2 * (rho - self.eos.rho0) + self.eos.p_b

    def health(self, state: dict):
        """None when ``state`` (this solver's, just read) is usable, else a message naming the first bad particle
        and quantity."""
        for name in ("pos", "vel", "rho"):
            bad = ~np.isfinite(state[name].reshape(len(state[name]), -1)).all(axis=1)
            if bad.any():
                k = int(np.argmax(bad))
                return f"{name} of particle {k} is not finite ({state[name][k]}) at t = {self.t:.6g}"
        crossed = self.crossing.crossed() if self.crossing is not None else None
        if crossed is not None:
            k, deepest = crossed
            where = f"particle {k} is inside at {state['pos'][k]}" if k >= 0 else "it has left the wall again"
            return (f"a fluid particle crossed a wall: it went {deepest / self.dx:.3g} dx into wall material "
                    f"(stop_if.wall_penetration = {self.crossing.tolerance / self.dx:g} dx); {where} "
                    f"(t = {self.t:.6g})")
        if self.grid.escaped[None] >= 0:
            lo, hi = self.domain
            closed = ~np.asarray(self.grid.periodic)
            out = np.any(((state["pos"] < lo) | (state["pos"] >= hi))[:, closed], axis=1)
            k = int(np.argmax(out))
            return f"particle {k} left the domain [{lo}, {hi}] at position {state['pos'][k]} (t = {self.t:.6g})"
        return None
