"""Stirring the fluid by hand (the viewer's mouse drag, 2-D): over a frame of simulated time dt the fluid particles
within R of the cursor relax towards the cursor's velocity u,

    v <- v + (1 - exp(-k w dt)) (u - v),   w = (1 - r / R)^2,

k the strength (1/s). The kinetic energy this puts in is summed (``work``), so the energy budget can be read
without it."""

import taichi as ti

from .particles import FLUID


@ti.data_oriented
class Stirrer:
    def __init__(self, particles):
        self.p = particles
        self.work = ti.field(particles.dtype, ())

    @ti.kernel
    def stir(self, x: ti.types.ndarray(), u: ti.types.ndarray(), radius: float, k: float, dt: float):
        """One frame's stir at cursor position x with velocity u (arrays of the dimension's length)."""
        for i in range(self.p.n):
            if self.p.kind[i] == FLUID:
                d = self.p.pos[i] * 0.0
                for c in ti.static(range(self.p.dim)):
                    d[c] = self.p.pos[i][c] - x[c]
                r = d.norm()
                if r < radius:
                    w = (1.0 - r / radius) ** 2
                    v = self.p.vel[i]
                    target = v * 0.0
                    for c in ti.static(range(self.p.dim)):
                        target[c] = u[c]
                    new = v + (1.0 - ti.exp(-k * w * dt)) * (target - v)
                    self.p.vel[i] = new
                    self.work[None] += 0.5 * self.p.mass[i] * (new.dot(new) - v.dot(v))
