"""Seed state equation ``p = c0^2 (rho - rho0) + p_b`` and its internal energy."""
import taichi as ti


@ti.data_oriented
class StateEquation:
    def __init__(self, rho0: float, c0: float, p_b: float):
        self.rho0, self.c0, self.p_b = rho0, c0, p_b

    @ti.func
    def pressure(self, rho):
        return self.c0**2 * (rho - self.rho0) + self.p_b

    @ti.func
    def density(self, p):
        return self.rho0 + (p - self.p_b) / self.c0**2

    @ti.func
    def internal_energy(self, rho):
        """Specific internal energy e(rho) with de = p / rho^2 drho and e(rho0) = 0:
        ``e = c0^2 (ln(rho/rho0) + rho0/rho - 1) + p_b (1/rho0 - 1/rho)``; evaluate in f64."""
        x = rho / self.rho0
        return self.c0**2 * (ti.log(x) + 1.0 / x - 1.0) + self.p_b * (1.0 - 1.0 / x) / self.rho0
