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
        self._buffers = tuple(self._like(f) for f in self._state())  # reorder targets (more: reserve)
        self._permutations = {}

    def _state(self):
        return tuple(getattr(self, name) for name in STATE)

    def _like(self, f):
        return ti.Vector.field(f.n, f.dtype, self.n) if isinstance(f, ti.MatrixField) else ti.field(f.dtype, self.n)

    def reserve(self, carried: int) -> None:
        """Buffers for ``carried`` vector fields to ride along the reorder; call before the first kernel runs."""
        self._buffers += tuple(ti.Vector.field(self.dim, self.dtype, self.n) for _ in range(carried))

    def reorder(self, order, carried=()) -> None:
        """Permute the state, and the per-particle vector fields ``carried`` (values kept across the sort), so
        that new index k holds old particle order[k]: all fields in one pass, two parallel loops (on two cores a
        parallel loop costs about 0.1 ms however short it is)."""
        fields = self._state() + tuple(carried)
        if len(fields) > len(self._buffers):
            raise ValueError(f"reorder: {len(carried)} carried fields, buffers reserved for "
                             f"{len(self._buffers) - len(STATE)}")
        key = tuple(map(id, fields))
        if key not in self._permutations:
            self._permutations[key] = _permutation(tuple(zip(fields, self._buffers)))
        self._permutations[key](order)

    @property
    def real(self):
        """The numpy dtype of the real-valued fields."""
        return np.float64 if self.dtype == ti.f64 else np.float32

    def load(self, state: dict) -> None:
        for name in STATE:
            getattr(self, name).from_numpy(np.asarray(state[name], dtype=np.int8 if name == "kind" else self.real))

    def state(self) -> dict:
        return {name: getattr(self, name).to_numpy() for name in STATE}


def _permutation(pairs):
    """A kernel permuting every (field, buffer) pair: buffer[k] = field[order[k]], then field[k] = buffer[k]."""

    @ti.kernel
    def permute(order: ti.template()):
        for k in order:
            for m in ti.static(range(len(pairs))):
                pairs[m][1][k] = pairs[m][0][order[k]]
        for k in order:
            for m in ti.static(range(len(pairs))):
                pairs[m][0][k] = pairs[m][1][k]

    return permute
