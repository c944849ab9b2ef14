"""Gravity, a uniform body force per unit mass: a_i = g, a compile-time constant, with the potential energy
E_pot = -sum_i m_i g . x_i (``gravity`` in a case; none or all zeros: no term)."""

import taichi as ti

from .base import Term


def make(ctx):
    return Model(ctx.cfg.gravity, ctx.particles, ctx.real) if ctx.physics.has("gravity") else None


@ti.data_oriented
class Model(Term):
    has_potential = True

    def __init__(self, g, particles, real):
        self.g, self.p, self.real = ti.Vector(list(map(float, g))), particles, real

    @ti.func
    def acceleration(self, i, t, acc: ti.template(), a):
        return a + self.g

    @ti.func
    def potential(self, i):
        g = ti.cast(self.g, self.real)
        return -(ti.cast(self.p.mass[i], self.real) * g.dot(ti.cast(self.p.pos[i], self.real)))
