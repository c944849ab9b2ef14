"""A case ready to run: the validated config and the preconditions of the physics behind it (what each probe
needs, the shortest periodic axis the neighbour grid can wrap), checked when the case is loaded, so that
``taichi-sph check`` rejects whatever ``run`` would, with ``FILE:LINE: key.path: what``."""
from . import config
from .kernels import Q_MAX
from .neighbors import SKIN, can_wrap, min_periodic_length
from .probes import check as check_probes


def check_periodic_span(cfg) -> None:
    support, skin = Q_MAX[cfg.kernel.type] * cfg.h, SKIN * cfg.h
    for axis, periodic in enumerate(cfg.domain.periodic or []):
        length = cfg.domain.hi[axis] - cfg.domain.lo[axis]
        if periodic and not can_wrap(length, support, skin):
            raise config.ConfigError(
                f"domain.hi: periodic axis {axis} is {length:g} long; the neighbour grid needs at least "
                f"{min_periodic_length(support, skin):g} "
                f"(2.5 kernel supports of {support:g} and a margin): a longer axis or a smaller h")


def check_body_force(cfg) -> None:
    """A body force field is 2-D and fits its domain; its exact flow is what the initial field and the relaxation
    zones take, so these need it; a relaxation zone reaches one kernel support to the seam of a periodic x axis."""
    bf = cfg.body_force
    needs = [key for key, used in (("initial.type", cfg.initial.type == "decelerating_channel"),
                                   ("relaxation", cfg.relaxation is not None)) if used]
    if bf is None:
        if needs:
            raise config.ConfigError(f"{needs[0]}: needs body_force (type: decelerating_channel): the exact flow "
                                     f"it takes")
        return
    if cfg.dim != 2:
        raise config.ConfigError(f"body_force.type: {bf.type!r} is 2-D, the case has dim = {cfg.dim}")
    for key in ("U0", "L", "x0", "nu"):
        if not getattr(bf, key) > 0:
            raise config.ConfigError(f"body_force.{key}: expected a positive number, got {getattr(bf, key)}")
    if not bf.sigma > -2:
        raise config.ConfigError(f"body_force.sigma: expected a number > -2 (alpha^2 = (sigma + 2) / (sigma + 3) "
                                 f"> 0), got {bf.sigma}")
    if cfg.relaxation is not None:
        lo, hi = cfg.relaxation.interior if len(cfg.relaxation.interior) == 2 else (None, None)
        if lo is None or not hi > lo:
            raise config.ConfigError(f"relaxation.interior: expected [x_lo, x_hi] with x_hi > x_lo, got "
                                     f"{cfg.relaxation.interior}")
        support = Q_MAX[cfg.kernel.type] * cfg.h
        d = cfg.domain
        if d.lo is None or not (d.periodic or [False])[0]:
            raise config.ConfigError("relaxation: the buffer zones straddle the seam of a periodic x axis "
                                     "(domain.periodic: [true, ...])")
        gap = min(lo - d.lo[0], d.hi[0] - hi)
        if gap < support - 1e-9 * support:
            raise config.ConfigError(f"relaxation.interior: the buffers between it and the seam are {gap:g} wide; "
                                     f"expected at least one kernel support, {support:g}, or the interior sees "
                                     f"across the seam")


CHECKS = (check_periodic_span, check_body_force, check_probes)


def load(path, overrides=()) -> config.CaseConfig:
    """``config.load`` with the preconditions above."""
    return config.load(path, overrides, checks=CHECKS)
