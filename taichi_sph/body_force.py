"""The body force field of ``body_force``, a function of position and time, with the exact flow it drives
(``references.DeceleratingChannel``): its formulas on the device. The term of the force pass is
``forces/body_force.py``."""

import math

import taichi as ti

from .references import DeceleratingChannel


def exact_flow(cfg) -> DeceleratingChannel:
    """The flow of a validated case's ``body_force`` (its fluid's c0 and rho0; lambda' = sigma nu)."""
    bf = cfg.body_force
    return DeceleratingChannel(
        U0=bf.U0, L=bf.L, x0=bf.x0, nu=bf.nu, lam=bf.sigma * bf.nu, c0=cfg.fluid.c0, rho0=cfg.fluid.rho0
    )


@ti.func
def _cosh(z):
    return 0.5 * (ti.exp(z) + ti.exp(-z))


@ti.func
def _sinh(z):
    return 0.5 * (ti.exp(z) - ti.exp(-z))


@ti.data_oriented
class ChannelForce:
    """f(x, t) of ``references.DeceleratingChannel`` (its formulas, on the device), and its exact u and rho for the
    relaxation zones."""

    def __init__(self, flow: DeceleratingChannel):
        self.flow = flow
        self.b, self.k, self.decay = float(flow.b), float(flow.k), float(flow.decay)
        self.u_scale = flow.U0 / math.cosh(flow.b * flow.x0)  # U0 / cosh(b x0)
        self.rho_scale = flow.rho0 * math.cosh(flow.b * flow.x0)
        self.c0_sq, self.diffusivity = flow.c0**2, flow.nu + flow.lam  # nu + lambda'

    @ti.func
    def velocity(self, x, t):
        """(u, 0) at x, t."""
        u = self.u_scale * _cosh(self.b * x[0]) * ti.sin(self.k * x[1]) * ti.exp(-self.decay * t)
        out = x * 0.0
        out[0] = u
        return out

    @ti.func
    def density(self, x):
        return self.rho_scale / _cosh(self.b * x[0])

    @ti.func
    def value(self, x, t):
        """(f_x, f_y): f_x = b [(U0^2 / 2) sinh(2 b x) / cosh(b x0)^2 sin(k y)^2 exp(-2 nu alpha^2 k^2 t)
        - c0^2 tanh(b x)], f_y = -(nu + lambda') d2u/dxdy."""
        bx, ky, e = self.b * x[0], self.k * x[1], ti.exp(-self.decay * t)
        ch, sh = _cosh(bx), _sinh(bx)
        s = ti.sin(ky)
        out = x * 0.0
        out[0] = self.b * (self.u_scale**2 * ch * sh * s * s * e * e - self.c0_sq * sh / ch)
        out[1] = -self.diffusivity * self.u_scale * self.b * self.k * sh * ti.cos(ky) * e
        return out
