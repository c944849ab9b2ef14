"""Particle state in Taichi fields (struct of arrays), sized once per run."""
import numpy as np
import taichi as ti

FLUID, WALL = 0, 1
STATE = ("pos", "vel", "rho", "mass", "kind")


@ti.data_oriented
class Particles:
    """pos, vel, rho, mass, kind (FLUID/WALL) plus the rates acc = dv/dt and drho = drho/dt.

    Pressure is not stored: it follows from rho through the state equation.
    """

    def __init__(self, n: int, dim: int, dtype):
        self.n, self.dim, self.dtype = n, dim, dtype
        self.pos = ti.Vector.field(dim, dtype, n)
        self.vel = ti.Vector.field(dim, dtype, n)
        self.rho = ti.field(dtype, n)
        self.mass = ti.field(dtype, n)
        self.kind = ti.field(ti.i8, n)
        self.acc = ti.Vector.field(dim, dtype, n)
        self.drho = ti.field(dtype, n)
        self._tmp_vec = ti.Vector.field(dim, dtype, n)
        self._tmp_scalar = ti.field(dtype, n)
        self._tmp_kind = ti.field(ti.i8, n)

    @ti.kernel
    def _gather(self, f: ti.template(), tmp: ti.template(), order: ti.template()):
        for k in f:
            tmp[k] = f[order[k]]
        for k in f:
            f[k] = tmp[k]

    def reorder(self, order, carried=()) -> None:
        """Permute the state, and the per-particle vector fields ``carried`` (values kept across the sort), so
        that new index k holds old particle order[k]."""
        for f, tmp in ((self.pos, self._tmp_vec), (self.vel, self._tmp_vec), (self.rho, self._tmp_scalar),
                       (self.mass, self._tmp_scalar), (self.kind, self._tmp_kind)) + \
                tuple((f, self._tmp_vec) for f in carried):
            self._gather(f, tmp, order)

    @property
    def real(self):
        """The numpy dtype of the real-valued fields."""
        return np.float64 if self.dtype == ti.f64 else np.float32

    def load(self, state: dict) -> None:
        for name in STATE:
            getattr(self, name).from_numpy(np.asarray(state[name], dtype=np.int8 if name == "kind" else self.real))

    def state(self) -> dict:
        return {name: getattr(self, name).to_numpy() for name in STATE}
