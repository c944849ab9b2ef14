"""Sums that run over a whole simulation on the device (t, the viscous and delta-SPH work): in f64 where the
backend has 64-bit floats, else an f32 Kahan sum (Kahan 1965: value + compensation, error O(eps) instead of
O(n eps) after n additions)."""

import taichi as ti


@ti.data_oriented
class Running:
    def __init__(self, dtype, compensated: bool):
        self.value = ti.field(dtype, ())
        self.compensated = compensated
        self.comp = ti.field(dtype, ()) if compensated else None  # the low-order part lost from value

    @ti.func
    def add(self, x):
        if ti.static(not self.compensated):
            self.value[None] += x
        else:
            y = x - self.comp[None]
            s = self.value[None] + y
            self.comp[None] = (s - self.value[None]) - y
            self.value[None] = s

    @ti.func
    def assign(self, x):
        self.value[None] = x
        if ti.static(self.compensated):
            self.comp[None] = 0.0

    @ti.func
    def get(self):
        return self.value[None]

    @ti.func
    def compensation(self):
        c = 0.0 * self.value[None]
        if ti.static(self.compensated):
            c = self.comp[None]
        return c

    def load(self, value: float, comp: float = 0.0) -> None:
        self.value[None] = value
        if self.comp is not None:
            self.comp[None] = comp
