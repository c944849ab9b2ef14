"""The step's two neighbour passes, loops of the calling kernel (solver.py), for fluid particle i:

    continuity (at x^(n+1/2)):  drho_i/dt = rho_i sum_j V_j v_ij . grad_i W_ij + D_i   (D_i: diffusion/)
    forces (at x^(n+1)):        dv_i/dt = sum of the force-pass terms (forces/)

Each pass visits the neighbours once, with the pair bodies of every term fused into the traversal; fluid and wall
neighbours run through their own bodies where the scene has walls (the grid lists them apart). The force pass scans
the cells; the continuity pass reads the neighbours it kept where the grid lists them (on the CPU, no shift:
neighbors.py), else scans too. The wall particles' pressure and dummy velocities are extrapolated first (walls.py).
"""

import taichi as ti

from .neighbors import everywhere, vanishing
from .particles import FLUID


@ti.data_oriented
class Passes:
    def __init__(self, particles, grid, kernel, eos, walls, density_terms, viscous, forces, timeline, real, norm):
        """walls: walls.AdamiWalls or None; density_terms, viscous, forces: the case's terms (diffusion/,
        viscosity/, forces/); timeline: clock.StepClock (t^(n+1) of the force pass); real: the type of sums;
        norm: the viscous pairs' corrections (viscosity/normalised.py) or None."""
        self.p, self.grid, self.kernel, self.eos, self.walls, self.norm = particles, grid, kernel, eos, walls, norm
        self.corrected = norm is not None  # for ti.static, which cannot test `is None`
        self.density_terms, self.viscous, self.forces = density_terms, viscous, forces
        self.timeline, self.real, self.has_walls = timeline, real, walls is not None
        self.diffusion_power = ti.field(real, ())  # sum_i m_i (p_i / rho_i^2) D_i: delta-SPH's power
        self.movers = tuple(term for term in forces if term.moves)  # the shift, after the step
        if self.movers and grid.listed:  # a shift renumbers the particles before the next density pass
            raise ValueError("a term that moves particles needs a grid that keeps no neighbour lists")
        self._structs(particles.dim, particles.dtype)

    def _structs(self, dim, dtype):
        """The passes' accumulators, and the fields carried from one step to the next."""
        vector = ti.types.vector(dim, dtype)
        # v_i, rho_i: read once per particle, not per pair (LLVM vectorises the pair loops, and reads per pair
        # become gathers)
        sums = {k: v for term in self.density_terms for k, v in term.accumulator().items()}
        sums.update(self.norm.accumulator() if self.norm is not None else {})
        self.Continuity = ti.types.struct(s=dtype, v_i=vector, rho_i=dtype, **sums)
        extra = {k: v for term in self.density_terms for k, v in term.force_accumulator().items()}
        extra.update({k: v for term in self.forces for k, v in term.accumulator().items()})
        self.Force = ti.types.struct(a=vector, inv_rho_i=dtype, rho_i=dtype, v_i=vector, **extra)
        # read after a sort before they are recomputed: drho (the next step's density prediction), the terms'
        # fields of the last force pass (by the next density pass), and acc after a shift (by the next first kick)
        self.carried = tuple(pair for term in self.density_terms + self.forces for pair in term.carried)
        self.p.carry((self.p.drho,) + tuple(f for _, f in self.carried) + ((self.p.acc,) if self.movers else ()))

    @everywhere
    @ti.func
    def _continuity(self, i, j, dr, r, acc: ti.template()):
        """Fluid neighbour j: acc.s, s_i = sum_j V_j v_ij . grad_i W_ij; the density terms' and the viscous
        corrections' pair sums."""
        vf = self._divergence(i, j, dr, r, acc)
        if ti.static(self.corrected):
            self.norm.fluid_pair(vf, dr, acc.v_i - self.p.vel[j], acc)
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].pair(i, j, dr, r, vf, acc)

    @everywhere
    @ti.func
    def _divergence(self, i, j, dr, r, acc: ti.template()):
        """Any neighbour j's part of s_i, the whole pair term of a wall neighbour (which contributes its prescribed
        velocity, stored in vel); returns F(r) V_j (grad_i W_ij V_j = -r_ij F V_j)."""
        vf = self.kernel.F(r) * self.p.vol[j]
        acc.s -= vf * (acc.v_i - self.p.vel[j]).dot(dr)
        if ti.static(self.corrected):
            self.norm.pair(vf, r, acc)
        return vf

    @vanishing
    @ti.func
    def _momentum(self, i, j, dr, r, acc: ti.template()):
        """The pair terms of fluid neighbour j."""
        f = self.kernel.F(r)  # once per pair: grad_i W_ij = -r_ij f
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].force_pair(i, j, dr, f * self.p.vol[j], acc)
        for k in ti.static(range(len(self.forces))):
            self.forces[k].pair(i, j, dr, r, f, acc)

    @vanishing
    @ti.func
    def _momentum_wall(self, i, j, dr, r, acc: ti.template()):
        """The pair terms of wall neighbour j."""
        f = self.kernel.F(r)
        for k in ti.static(range(len(self.forces))):
            self.forces[k].wall_pair(i, j, dr, r, f, acc)

    @ti.func
    def density_pass(self):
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
        bodies = ti.static(self.grid.by_kind(self._continuity, self._divergence))
        self.grid.for_each_neighbor_listed(i, self.p.pos, bodies, acc)  # the last force pass's neighbours
        d_i = 0.0 * rho_i
        for k in ti.static(range(len(self.density_terms))):
            d_i += self.density_terms[k].total(i, acc)
        self.p.drho[i] = rho_i * acc.s + d_i
        for k in ti.static(range(len(self.viscous))):
            self.viscous[k].continuity(i, acc.s)
        if ti.static(self.corrected):
            self.norm.store(i, acc)
        return ti.cast(self.p.mass[i] * self.eos.pressure(rho_i) / rho_i**2 * d_i, self.real)

    @ti.func
    def force_pass(self):
        if ti.static(self.has_walls):
            self.walls.extrapolate()
        self._per_particle_factors()
        for k in ti.static(range(len(self.forces))):
            self.forces[k].reset()
        for i in self.p.pos:
            if self.p.kind[i] == FLUID:
                self._acceleration(i)

    @ti.func
    def _per_particle_factors(self):
        """1 / rho, V = m / rho (and the terms' factors: p / rho^2) of every particle, once, for the pair terms of the
        pass."""
        ti.loop_config(serialize=self.p.serial)
        for e in range(self.p.n):
            i = self.p.copy_source(e)
            inv_rho = self.p.set_inverse(i)
            for k in ti.static(range(len(self.forces))):
                self.forces[k].factors(i, inv_rho)

    @ti.func
    def _acceleration(self, i):
        """acc_i, at t^(n+1); the terms' sums."""
        acc = self.Force(a=self.p.pos[i] * 0.0, inv_rho_i=self.p.inv_rho[i], rho_i=self.p.rho[i], v_i=self.p.vel[i])
        for k in ti.static(range(len(self.forces))):
            self.forces[k].start(i, acc)
        self.grid.for_each_neighbor_buffered(
            i, self.p.pos, ti.static(self.grid.by_kind(self._momentum, self._momentum_wall)), acc
        )
        for k in ti.static(range(len(self.density_terms))):
            self.density_terms[k].force_store(i, acc)
        t = self.timeline.time.get() + self.timeline.dt_step[None]
        a = acc.a
        for k in ti.static(range(len(self.forces))):
            a = self.forces[k].acceleration(i, t, acc, a)
            self.forces[k].store(i, acc)
        self.p.acc[i] = a
        for k in ti.static(range(len(self.forces))):
            self.forces[k].gather(i, acc)
