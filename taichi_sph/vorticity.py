"""Vorticity of every particle, curl v_i = sum_j V_j (v_j - v_i) x grad_i W_ij over fluid neighbours j
(2-D: its z component; 3-D: its magnitude), 0 on walls: a field for frames, not a term of the step."""

import numpy as np
import taichi as ti

from .particles import FLUID


@ti.data_oriented
class Vorticity:
    def __init__(self, particles, grid, kernel):
        self.p, self.grid, self.kernel = particles, grid, kernel

    @ti.func
    def _curl(self, i, j, dr, r, acc: ti.template()):
        if self.p.kind[j] == FLUID:
            dv = (self.p.vel[j] - self.p.vel[i]) * self.p.mass[j] / self.p.rho[j]
            g = self.kernel.grad(dr, r)
            if ti.static(self.p.dim == 2):
                acc[2] += dv[1] * g[0] - dv[0] * g[1]
            else:
                acc += ti.Vector(
                    [g[1] * dv[2] - g[2] * dv[1], g[2] * dv[0] - g[0] * dv[2], g[0] * dv[1] - g[1] * dv[0]]
                )

    @ti.kernel
    def _fill(self, out: ti.types.ndarray()):
        for i in self.p.pos:
            acc = ti.Vector([0.0, 0.0, 0.0], self.p.dtype)
            if self.p.kind[i] == FLUID:
                self.grid.for_each_neighbor(i, self.p.pos, self._curl, acc)
            out[i] = acc[2] if ti.static(self.p.dim == 2) else acc.norm()

    def __call__(self) -> np.ndarray:
        out = np.zeros(self.p.n, dtype=self.p.real)
        self._fill(out)
        return out
