"""No viscous term (inviscid)."""

from dataclasses import dataclass

from .base import Row

SAMPLE = None  # nothing to verify
ROW = Row("", "inviscid", "", "")
H_OVER_DX = None  # base.py
LIVE = {}


@dataclass
class Params:
    pass


def check(params: Params, path: str) -> None:
    pass


def effective(params: Params, ctx):
    return None


def at_nu(nu: float, ctx) -> Params:
    return Params()


Model = None
