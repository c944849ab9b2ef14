"""Health checks of the state: a non-finite quantity, a fluid particle inside wall material, a particle out of the
domain, a neighbourhood larger than the force pass's buffer; flagged on the device with the diagnostics sums,
read back with them, and told as one message naming the first bad particle."""

import numpy as np
import taichi as ti

QUANTITIES = ("pos", "vel", "rho")  # the first non-finite one of particle k is flagged as 4 k + its index


@ti.data_oriented
class Health:
    def __init__(self, particles, grid, crossing, domain, dx: float):
        """crossing: walls.WallCrossing or None; domain: (lo, hi)."""
        self.p, self.grid, self.crossing, self.domain, self.dx = particles, grid, crossing, domain, dx
        self.has_crossing = crossing is not None
        self.first_bad = ti.field(ti.i32, ())  # 4 k + quantity of the first non-finite particle k, else 4 n

    @ti.func
    def _finite(self, y):
        """y is neither inf nor NaN, read from the exponent bits (fast-math code may assume NaN away)."""
        ok = True
        if ti.static(self.p.dtype == ti.f64):
            ok = (ti.bit_cast(y, ti.i64) & ti.i64(0x7FF0000000000000)) != ti.i64(0x7FF0000000000000)
        else:
            ok = (ti.bit_cast(y, ti.i32) & 0x7F800000) != 0x7F800000
        return ok

    @ti.func
    def _finite_vector(self, v):
        ok = True
        for d in ti.static(range(self.p.dim)):
            ok = ok and self._finite(v[d])
        return ok

    @ti.func
    def reset(self):
        self.first_bad[None] = 4 * self.p.n

    @ti.func
    def check(self, i):
        """Flag particle i where a quantity is not finite (the first particle and quantity win)."""
        quantity = -1
        if not self._finite(self.p.rho[i]):
            quantity = 2
        if not self._finite_vector(self.p.vel[i]):
            quantity = 1
        if not self._finite_vector(self.p.pos[i]):
            quantity = 0
        if quantity >= 0:
            ti.atomic_min(self.first_bad[None], 4 * i + quantity)

    @ti.func
    def deepest(self):
        """The deepest wall penetration beyond the tolerance seen (0: none, or no walls)."""
        d = 0.0
        if ti.static(self.has_crossing):
            d = self.crossing.deepest[None]
        return d

    @ti.func
    def crowded(self):
        """The most neighbours of a particle beyond the force pass's buffer, else 0."""
        c = 0
        if ti.static(self.grid.buffered):
            c = self.grid.crowded[None]
        return c

    def message(self, flags: dict, t: float):
        """None when the flags read with a diagnostics row say the state is usable, else what went wrong."""
        bad, n = int(flags["bad"]), self.p.n
        if bad < 4 * n:
            k, quantity = divmod(bad, 4)
            name = QUANTITIES[quantity]
            return f"{name} of particle {k} is not finite ({getattr(self.p, name).to_numpy()[k]}) at t = {t:.6g}"
        if flags["deepest"] > 0.0:
            return self._crossed(t)
        if flags["escaped"] >= 0:
            lo, hi = self.domain
            pos = self.p.pos.to_numpy()
            closed = ~np.asarray(self.grid.periodic)
            out = np.any(((pos < lo) | (pos >= hi))[:, closed], axis=1)
            k = int(np.argmax(out))
            return f"particle {k} left the domain [{lo}, {hi}] at position {pos[k]} (t = {t:.6g})"
        if flags["crowded"] > 0:
            return (
                f"a particle had {flags['crowded']} neighbours within the kernel support"
                f"{' and the skin its lists keep' if self.grid.listed else ''}, more than the force pass's buffer "
                f"holds ({self.grid.capacity}: twice a lattice's within the support, and 16): the fluid is "
                f"compressed {'nearly ' if self.grid.listed else ''}twice over (t = {t:.6g})"
            )
        return None

    def _crossed(self, t: float) -> str:
        k, deepest = self.crossing.crossed()
        where = f"particle {k} is inside at {self.p.pos.to_numpy()[k]}" if k >= 0 else "it has left the wall again"
        return (
            f"a fluid particle crossed a wall: it went {deepest / self.dx:.3g} dx into wall material "
            f"(stop_if.wall_penetration = {self.crossing.tolerance / self.dx:g} dx); {where} (t = {t:.6g})"
        )
