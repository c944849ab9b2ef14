"""Seed state equation ``p = c0^2 (rho - rho0) + p_b`` and its internal energy: the one place it is written; its
pressure and density work in Taichi kernels and on numpy arrays alike (``ti.pyfunc``)."""

import taichi as ti


@ti.data_oriented
class StateEquation:
    def __init__(self, rho0: float, c0: float, p_b: float):
        self.rho0, self.c0, self.p_b = rho0, c0, p_b

    @ti.pyfunc
    def pressure(self, rho):
        return self.c0**2 * (rho - self.rho0) + self.p_b

    @ti.pyfunc
    def density(self, p):
        return self.rho0 + (p - self.p_b) / self.c0**2

    @ti.func
    def internal_energy(self, rho):
        """Specific internal energy e(rho) with de = p / rho^2 drho and e(rho0) = 0:
        ``e = c0^2 (ln x + 1/x - 1) + p_b (1 - 1/x) / rho0``, x = rho / rho0. With z = (x - 1) / (x + 1),
        ln x + 1/x - 1 = 2 z^2 / (1 + z) + 2 sum_(k >= 1) z^(2k+1) / (2k + 1): no cancellation near x = 1 (the
        log form loses all digits of f32 there) and no log (which SPIR-V has only in f32); 30 terms reach round-off
        for 1/3 < x < 3."""
        y = (rho - self.rho0) / self.rho0
        z = y / (2.0 + y)
        z2 = z * z
        f = 2.0 * z2 / (1.0 + z)
        power = z
        for k in range(1, 30):
            power *= z2
            f += 2.0 * power / (2 * k + 1)
        return self.c0**2 * f + self.p_b * y / ((1.0 + y) * self.rho0)
