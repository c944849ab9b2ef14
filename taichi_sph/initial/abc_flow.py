import math

import numpy as np

from .base import at_rest

MEANING = (
    "Arnold-Beltrami-Childress flow across the periodic cube: u = (A sin kz + C cos ky, B sin kx + A cos kz, "
    "C sin ky + B cos kx), (A, B, C) = U initial.coefficients, p = p_b - rho0 (u . u) / 2, k = 2 pi / box length"
)


def requires(cfg):
    if cfg.dim != 3:
        return f"'abc_flow' is 3-D, the case has dim = {cfg.dim}"
    coefficients = cfg.initial.coefficients
    if coefficients is not None and len(coefficients) != 3:
        return f"'abc_flow' takes coefficients [A, B, C] (three numbers), got {coefficients}"
    return None


def coefficients(cfg):
    """(A, B, C) in m/s."""
    return tuple(cfg.initial.U * c for c in (cfg.initial.coefficients or (1.0, 1.0, 1.0)))


def velocity(x, k: float, abc):
    """The ABC field at the points x (relative to the box's corner): a Beltrami field, curl u = k u."""
    a, b, c = abc
    X, Y, Z = (x[:, d] for d in range(3))
    return np.stack(
        [
            a * np.sin(k * Z) + c * np.cos(k * Y),
            b * np.sin(k * X) + a * np.cos(k * Z),
            c * np.sin(k * Y) + b * np.cos(k * X),
        ],
        axis=1,
    )


def fill(cfg, x, tops, box, eos):
    lo, hi = box
    p, _ = at_rest(cfg, x)
    vel = velocity(x - np.asarray(lo), 2.0 * math.pi / (hi[0] - lo[0]), coefficients(cfg))
    return p - 0.5 * cfg.fluid.rho0 * np.sum(vel**2, axis=1), vel
