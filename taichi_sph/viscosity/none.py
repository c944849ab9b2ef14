"""No viscous term (inviscid)."""
from dataclasses import dataclass


@dataclass
class Params:
    pass


def check(params: Params, path: str) -> None:
    pass


def effective(params: Params, ctx):
    return None


Model = None
