"""What a running case can change without a recompile: a term's coefficients held in 0-d fields (runtime values, not
compile-time constants), and the range a control offers for each key a term declares live (``LIVE``: key -> Range).
"""

from dataclasses import dataclass

import taichi as ti


@dataclass(frozen=True)
class Range:
    """A control's range for a key: [lo, hi], or [lo, hi] times the case's own value where ``relative``; on a log
    scale where ``log``."""

    lo: float
    hi: float
    log: bool = False
    relative: bool = False

    def around(self, value: float) -> tuple:
        if not self.relative:
            return self.lo, self.hi
        base = abs(value) if value else 1.0
        return self.lo * base, self.hi * base


VISCOSITY = Range(1e-2, 1e2, log=True, relative=True)  # two decades either side of the case's value


class Held:
    """A term whose ``COEFFICIENTS`` (names) are 0-d fields: made by ``hold``, written by ``set`` once every field of
    the solver exists (a field made after the first kernel runs lives in another SNode tree)."""

    COEFFICIENTS = ()

    def hold(self, dtype) -> None:
        for name in self.COEFFICIENTS:
            setattr(self, name, ti.field(dtype, ()))

    def set(self, values: dict) -> None:
        for name in self.COEFFICIENTS:
            getattr(self, name)[None] = values[name]
