"""Probe registry: ``probes.<name>`` in a case turns on the module registered here under that name. The contract of
a module is in ``base.py``; the ``probes`` section of the schema (``ProbesConfig``), the load-time checks and the
run's probes are derived from this one line."""

from dataclasses import field, make_dataclass
from typing import Annotated as A
from typing import Optional

from . import (
    abc_flow,
    acoustic_decay,
    channel,
    channel_decay,
    duct,
    elliptical_drop,
    extensional,
    front,
    height,
    pressure,
    standing_wave,
    taylor_green,
)
from .base import growth_rate  # noqa: F401 (the one decay fit)

REGISTRY = {
    "front": front,
    "extensional": extensional,
    "acoustic_decay": acoustic_decay,
    "channel": channel,
    "taylor_green": taylor_green,
    "elliptical_drop": elliptical_drop,
    "channel_decay": channel_decay,
    "standing_wave": standing_wave,
    "pressure": pressure,
    "height": height,
    "abc_flow": abc_flow,
    "duct": duct,
}

INTERVAL = A[
    Optional[float],
    "simulated seconds between rows of pressure.csv and height.csv (default: every diagnostics row)",
]  # probes.pressure_interval, read by every gauge probe (base.GaugeLog)


def _field(module):
    if module.DEFAULT is list:
        return field(default_factory=list)
    return field(default=module.DEFAULT)


def config_class() -> type:
    """The ``probes`` section of the schema: one key per registered probe, and ``pressure_interval``."""
    cls = make_dataclass(
        "ProbesConfig",
        [(name, module.KEY, _field(module)) for name, module in REGISTRY.items()]
        + [("pressure_interval", INTERVAL, field(default=None))],
    )
    cls.__module__ = __name__
    return cls


ProbesConfig = config_class()


def problems(cfg, physics):
    """(name, what the case lacks) of every probe the case asks for that it cannot run."""
    for name, module in REGISTRY.items():
        if getattr(cfg.probes, name):
            problem = module.requires(cfg, physics)
            if problem:
                yield name, problem


def sampled(cfg) -> bool:
    """Whether the case has a gauge probe (one that samples every ``probes.pressure_interval``)."""
    return any(getattr(cfg.probes, name) and hasattr(m.Probe, "sample") for name, m in REGISTRY.items())


def make_probes(cfg, solver, folder, resume: bool = False):
    return [m.Probe(cfg, solver, folder, resume) for name, m in REGISTRY.items() if getattr(cfg.probes, name)]
