"""A body force field of position and time, f(x, t) per unit mass (``body_force`` in a case; its formulas in
``taichi_sph/body_force.py``), taken at (x^(n+1), t^(n+1)) with the other forces. Its power sum_i m_i v_i . f
enters the energy budget as ``body_work``, its time integral."""

import taichi as ti

from ..body_force import ChannelForce, exact_flow
from ..running import Running
from .base import Term


def make(ctx):
    return Model(ChannelForce(exact_flow(ctx.cfg)), ctx) if ctx.physics.has("body_force") else None


@ti.data_oriented
class Model(Term):
    def __init__(self, field, ctx):
        self.field, self.p = field, ctx.particles
        self.real = ctx.real
        self.power = ti.field(ctx.real, ())
        self.work = Running(ctx.real, ctx.compensated)

    def accumulator(self) -> dict:
        return dict(body_f=ti.types.vector(self.p.dim, self.p.dtype))

    @property
    def running(self) -> dict:
        return {"body_work": self.work}

    @ti.func
    def acceleration(self, i, t, acc: ti.template(), a):
        acc.body_f = self.field.value(self.p.pos[i], t)
        return a + acc.body_f

    @ti.func
    def reset(self):
        self.power[None] = 0.0

    @ti.func
    def gather(self, i, acc: ti.template()):
        self.power[None] += ti.cast(self.p.mass[i] * self.p.vel[i].dot(acc.body_f), self.real)

    @ti.func
    def integrate(self, dt):
        self.work.add(dt * self.power[None])
