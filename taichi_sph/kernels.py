"""Smoothing kernels W(r, h) and F(r) = -(1/r) dW/dr (so grad W = -r F), as Taichi functions.

``grad_a W_ab = -r_ab F(r_ab)`` (docs/method.md). Support radius ``R = q_max h``. Normalisation constants:
- Wendland C2 (Wendland 1995; Dehnen & Aly 2012 form), q_max = 2:
  ``W = a_n (1 - q/2)^4 (2q + 1)``, a_2 = 7/(4 pi h^2), a_3 = 21/(16 pi h^3).
- Cubic spline (Monaghan & Lattanzio 1985), q_max = 2: a_2 = 10/(7 pi h^2), a_3 = 1/(pi h^3).
- Quintic spline (Morris et al. 1997), q_max = 3: ``W = a_n [(3-q)^5 - 6(2-q)^5 + 15(1-q)^5]`` (terms where positive),
  a_2 = 7/(478 pi h^2), a_3 = 1/(120 pi h^3) (the 3/(359 pi) often quoted fails the normalisation test by 3e-3).
"""

import math
from functools import lru_cache

import taichi as ti

Q_MAX = {"wendland_c2": 2.0, "cubic_spline": 2.0, "quintic_spline": 3.0}
_NORM = {
    "wendland_c2": {2: 7.0 / (4.0 * math.pi), 3: 21.0 / (16.0 * math.pi)},
    "cubic_spline": {2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi},
    "quintic_spline": {2: 7.0 / (478.0 * math.pi), 3: 1.0 / (120.0 * math.pi)},
}


@ti.data_oriented
class SmoothingKernel:
    """One kernel type at fixed dimension and smoothing length (compile-time constants)."""

    def __init__(self, kind: str, dim: int, h: float):
        if kind not in Q_MAX:
            raise ValueError(f"unknown kernel {kind!r}; known: {', '.join(Q_MAX)}")
        self.kind, self.dim, self.h = kind, dim, h
        self.support = Q_MAX[kind] * h
        self.norm = _NORM[kind][dim] / h**dim

    @ti.func
    def W(self, r):
        q = r / self.h
        w = 0.0
        if ti.static(self.kind == "wendland_c2"):
            if q < 2.0:
                w = (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)
        elif ti.static(self.kind == "cubic_spline"):
            if q < 1.0:
                w = 1.0 - 1.5 * q**2 + 0.75 * q**3
            elif q < 2.0:
                w = 0.25 * (2.0 - q) ** 3
        else:
            w = ti.max(3.0 - q, 0.0) ** 5 - 6.0 * ti.max(2.0 - q, 0.0) ** 5 + 15.0 * ti.max(1.0 - q, 0.0) ** 5
        return self.norm * w

    @ti.pyfunc
    def F(self, r):
        """F(r) = -(1/r) dW/dr >= 0, finite at r = 0."""
        q = r / self.h
        f = 0.0
        if ti.static(self.kind == "wendland_c2"):
            if q < 2.0:
                f = 5.0 * (1.0 - 0.5 * q) ** 3  # dW/dq = -5 q (1 - q/2)^3
        elif ti.static(self.kind == "cubic_spline"):
            if q < 1.0:
                f = 3.0 - 2.25 * q  # dW/dq = -3q + 9/4 q^2
            elif q < 2.0:
                f = 0.75 * (2.0 - q) ** 2 / q
        else:
            f = (
                5.0 * ti.max(3.0 - q, 0.0) ** 4 - 30.0 * ti.max(2.0 - q, 0.0) ** 4 + 75.0 * ti.max(1.0 - q, 0.0) ** 4
            ) / ti.max(q, 1e-12)
        return self.norm * f / self.h**2

    @ti.func
    def grad(self, dr, r):
        """grad_a W_ab for dr = r_a - r_b."""
        return -dr * self.F(r)


def _radial_sum(kind: str, dim: int, weight) -> float:
    """int_0^R F(r) weight(r) dr at h = 1 (midpoint rule)."""
    kernel, steps = SmoothingKernel(kind, dim, 1.0), 4000
    q = [(k + 0.5) * kernel.support / steps for k in range(steps)]
    return sum(kernel.F(x) * weight(x) for x in q)


@lru_cache
def mean_distance(kind: str, dim: int) -> float:
    """<r> / h = int F r^(n+2) dr / int F r^(n+1) dr, the mean pair distance of a pair sum weighted by
    r . grad W = -r^2 F (Wendland C2: 2 (n + 2) / (n + 6), exactly h in 2-D)."""
    return _radial_sum(kind, dim, lambda q: q ** (dim + 2)) / _radial_sum(kind, dim, lambda q: q ** (dim + 1))


@lru_cache
def softened_share(kind: str, dim: int, xi2: float) -> float:
    """int F r^(n+3) / (r^2 + xi^2) dr / int F r^(n+1) dr (xi in units of h): what softening 1 / r^2 to
    1 / (r^2 + xi^2) leaves of a pair sum's continuum limit (Wendland C2, xi^2 = 0.01 h^2: 0.9837 in 2-D)."""
    softened = _radial_sum(kind, dim, lambda q: q ** (dim + 3) / (q * q + xi2))
    return softened / _radial_sum(kind, dim, lambda q: q ** (dim + 1))
