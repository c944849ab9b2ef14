"""Gauges on the device: the fluid's pressure at points, and the fluid's share of the kernel along vertical lines.

    p(x) = sum_j p_j W(|x - x_j|) V_j / S_f(x),   S_f(x) = sum_j W V_j over fluid particles j (V_j = m_j / rho_j),
    phi(x) = S_f(x) / (1 - S_w(x)),               S_w(x) = the same sum over wall particles

phi is the fluid's share of the part of the kernel support that is not wall: about 1 under water (also next to a
wall, where S_f alone is below 1), 1/2 on a flat free surface, 0 in air. A point with phi < DRY is out of the
water: its pressure is NaN. The free surface above a vertical line is the line's highest point where phi = 1/2
(linear between samples dx / 4 apart). A wall gauge may sit on the wall surface; half a dx to one h off it, in
the fluid, the Shepard sum averages more fluid particles, and the pressure it reads differs from the wall's by
rho |g| d at most (d its distance from the wall).
"""

import math

import numpy as np
import taichi as ti

from .particles import FLUID

DRY = 0.3  # phi below this: no water at the point
SURFACE = 0.5  # phi on the free surface


@ti.data_oriented
class Gauges:
    """Kernel sums at fixed points (one launch for all of them)."""

    def __init__(self, solver, points: np.ndarray):
        self.s = solver
        dtype = solver.p.dtype
        self.points = ti.Vector.field(solver.dim, dtype, len(points))
        self.sums = ti.Vector.field(3, dtype, len(points))  # sum p W V (fluid), sum W V (fluid), sum W V (walls)
        lo, hi = solver.domain
        periodic = np.asarray(solver.grid.periodic)
        points = np.asarray(points, float)
        points[:, periodic] = (lo + (points - lo) % (hi - lo))[:, periodic]  # the scan wants them in the box
        self.points.from_numpy(points.astype(solver.p.real))

    @ti.func
    def _pair(self, i, j, dr, r, acc: ti.template()):
        p = self.s.p
        w = self.s.kernel.W(r) * p.mass[j] / p.rho[j]
        if p.kind[j] == FLUID:
            acc += ti.Vector([self.s.eos.pressure(p.rho[j]) * w, w, 0.0])
        else:
            acc[2] += w

    @ti.kernel
    def _measure(self):
        for g in self.points:
            acc = ti.Vector([0.0, 0.0, 0.0], self.s.p.dtype)
            self.s.grid.around(-1, self.points[g], self.s.p.pos, self._pair, acc)
            self.sums[g] = acc

    def measure(self):
        """(pressure, phi) at every point, the pressure NaN where the point is dry."""
        self._measure()
        sums = self.sums.to_numpy().astype(float)
        phi = sums[:, 1] / np.maximum(1.0 - sums[:, 2], 1e-6)
        wet = (phi >= DRY) & (sums[:, 1] > 0)
        pressure = np.full(len(sums), math.nan)
        pressure[wet] = sums[wet, 0] / sums[wet, 1]
        return pressure, phi


class SurfaceLines:
    """The free surface above vertical lines at (x[, z]): phi sampled from the bottom to the top of the grid."""

    def __init__(self, solver, feet, dx: float):
        lo, hi = solver.domain
        self.heights = np.arange(lo[1] + 0.25 * dx, hi[1], 0.25 * dx)
        points = [np.insert(np.asarray(foot, float), 1, y) for foot in feet for y in self.heights]
        self.gauges = Gauges(solver, np.array(points))
        self.lines = len(feet)

    def elevations(self) -> np.ndarray:
        _, phi = self.gauges.measure()
        return np.array([surface(self.heights, column) for column in phi.reshape(self.lines, -1)])


def surface(heights: np.ndarray, phi: np.ndarray) -> float:
    """The highest height where phi falls through SURFACE, or NaN where no sample is under water."""
    wet = np.nonzero(phi >= SURFACE)[0]
    if wet.size == 0:
        return math.nan
    k = wet[-1]
    if k + 1 == len(phi):
        return float(heights[k])
    return float(heights[k] + (phi[k] - SURFACE) / (phi[k] - phi[k + 1]) * (heights[k + 1] - heights[k]))
