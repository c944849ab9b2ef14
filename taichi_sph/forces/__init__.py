"""Force-pass registry: the terms of the momentum equation, and the riders of the force pass, in the order their
pair sums and accelerations are taken. ``pressure_gradient`` in a case names a form in ``PRESSURE``; every other
term's module decides from the case whether it is there (``make``). The contract of a term is in ``base.py``;
every list (config, the README's table) is derived from these two lines.
"""

from . import body_force, conjugate, gravity, repulsion, shifting, symmetric, viscous
from .base import Context, Row, Term  # noqa: F401 (the contract)

PRESSURE = {"symmetric": symmetric, "conjugate": conjugate}
TERMS = (shifting, repulsion, viscous, gravity, body_force)  # after the pressure form


def terms(ctx: Context) -> tuple:
    """The device terms of a case: its pressure form, then every term it asks for, each allocating its fields."""
    made = (PRESSURE[ctx.cfg.pressure_gradient].Model(ctx),) + tuple(module.make(ctx) for module in TERMS)
    return tuple(term for term in made if term is not None)


def pressure_table() -> str:
    """The README's table of pressure-gradient forms."""
    lines = ["| `pressure_gradient` | P_ij in a_i = -sum_j m_j P_ij grad_i W_ij | source |", "|---|---|---|"]
    lines += [f"| `{name}` | {m.ROW.pair} | {m.ROW.source} |" for name, m in PRESSURE.items()]
    return "\n".join(lines)
