"""Relaxation (buffer) zones: every step, fluid particles with x outside ``relaxation.interior`` take the exact
velocity and density of the case's body force (``body_force.ChannelForce``), so that the seam of a periodic x axis,
where the exact fields meet with opposite x-derivatives, never reaches the interior. The particle count stays
fixed. The energy the resets put in (kinetic, and internal through the state equation) is summed for the budget."""

import taichi as ti

from .particles import FLUID


@ti.data_oriented
class Relaxation:
    def __init__(self, interior, flow, particles, eos, real, wrap):
        """``wrap``: a position brought back into the periodic box (the midpoint positions are not wrapped)."""
        self.lo, self.hi = map(float, interior)
        self.flow, self.p, self.eos, self.real, self.wrap = flow, particles, eos, real, wrap
        self.energy = ti.field(real, ())  # the energy put in by the resets of this step

    @ti.func
    def _outside(self, i, x):
        """Fluid particle i at x (its position brought into the box) is in a buffer zone."""
        return self.p.kind[i] == FLUID and (x[0] < self.lo or x[0] > self.hi)

    @ti.func
    def velocity(self, t):
        """v = the exact v(x, t) in the buffers; sums the kinetic energy it puts in."""
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            x = self.wrap(self.p.pos[i])
            if self._outside(i, x):
                old, new = self.p.vel[i], self.flow.velocity(x, t)
                self.p.vel[i] = new
                self.energy[None] += ti.cast(0.5 * self.p.mass[i] * (new.norm_sqr() - old.norm_sqr()), self.real)

    @ti.func
    def density(self, stored: ti.template()):
        """rho = the exact rho(x) in the buffers; sums the internal energy it puts in where rho is a stored
        state (``stored``), not a midpoint prediction."""
        ti.loop_config(serialize=self.p.serial)
        for i in range(self.p.n):
            x = self.wrap(self.p.pos[i])
            if self._outside(i, x):
                old, new = self.p.rho[i], self.flow.density(x)
                self.p.rho[i] = new
                if ti.static(stored):
                    m = ti.cast(self.p.mass[i], self.real)
                    self.energy[None] += m * (
                        self.eos.internal_energy(ti.cast(new, self.real))
                        - self.eos.internal_energy(ti.cast(old, self.real))
                    )
