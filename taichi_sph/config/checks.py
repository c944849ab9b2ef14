"""Physical sense of a converted case: positive sizes, boxes inside boxes, consistent dimensions, model checks."""

from __future__ import annotations

from ..initial import REGISTRY as INITIAL_FIELDS
from ..viscosity import ADDONS as VISCOSITY_ADDONS
from ..viscosity import REGISTRY as VISCOSITY_MODELS
from .schema import CaseConfig, ConfigError, color_fields


def validate(cfg: CaseConfig) -> None:
    n = cfg.dim
    if n not in (2, 3):
        raise ConfigError(f"dim: expected 2 or 3, got {n}")
    _positive(cfg.dx, "dx")
    _positive(cfg.fluid.c0, "fluid.c0")
    _positive(cfg.fluid.rho0, "fluid.rho0")
    if not cfg.kernel.h_over_dx >= 1.0:
        raise ConfigError(
            f"kernel.h_over_dx: expected a number >= 1 (h below dx leaves a particle with almost no "
            f"neighbours inside the kernel support), got {cfg.kernel.h_over_dx}"
        )
    _positive(cfg.time.end, "time.end")
    _positive(cfg.time.cfl, "time.cfl")
    if cfg.time.dt is not None:
        _positive(cfg.time.dt, "time.dt")
    if cfg.output.diagnostics_every < 1:
        raise ConfigError(f"output.diagnostics_every: expected an integer >= 1, got {cfg.output.diagnostics_every}")
    if cfg.output.color_by not in color_fields(n):
        raise ConfigError(f"output.color_by: {cfg.output.color_by} is a 3-D field, the case has dim = {n}")
    for key in ("frame_interval", "snapshot_interval"):
        if getattr(cfg.output, key) is not None:
            _positive(getattr(cfg.output, key), f"output.{key}")
    _length(cfg.gravity, n, "gravity")
    if not cfg.geometry.fluid:
        raise ConfigError("geometry.fluid: the case has no fluid block")
    for k, block in enumerate(cfg.geometry.fluid):
        _box(block.lo, block.hi, n, f"geometry.fluid.{k}")
        if block.wave is not None and (len(block.wave) != 2 or not block.wave[1] > 0):
            raise ConfigError(f"geometry.fluid.{k}.wave: expected [amplitude, wavelength > 0] (m), got {block.wave}")
    if cfg.geometry.tank is not None:
        _box(cfg.geometry.tank.lo, cfg.geometry.tank.hi, n, "geometry.tank")
    for k, wall in enumerate(cfg.geometry.walls):
        _box(wall.lo, wall.hi, n, f"geometry.walls.{k}")
        _length(wall.velocity, n, f"geometry.walls.{k}.velocity")
    d = cfg.domain
    for key in ("lo", "hi", "periodic"):
        _length(getattr(d, key), n, f"domain.{key}")
    if (d.lo is None) != (d.hi is None):
        raise ConfigError("domain: give both lo and hi, or neither")
    if d.periodic and any(d.periodic) and d.lo is None:
        raise ConfigError("domain.periodic: a periodic axis needs domain.lo and domain.hi")
    if d.lo is not None:
        _box(d.lo, d.hi, n, "domain")
    _geometry(cfg)
    _positive(cfg.stop_if.density_deviation, "stop_if.density_deviation")
    _positive(cfg.stop_if.dt_fraction, "stop_if.dt_fraction")
    _positive(cfg.stop_if.energy_growth, "stop_if.energy_growth")
    _positive(cfg.stop_if.wall_penetration, "stop_if.wall_penetration")
    if cfg.walls.repulsion < 0:
        raise ConfigError(f"walls.repulsion: expected a number >= 0, got {cfg.walls.repulsion}")
    if cfg.output.color_range is not None and len(cfg.output.color_range) != 2:
        raise ConfigError(f"output.color_range: expected [low, high], got {cfg.output.color_range}")
    try:
        VISCOSITY_MODELS[cfg.viscosity.model].check(cfg.viscosity.params, "viscosity")
        for key, addon in VISCOSITY_ADDONS.items():
            if getattr(cfg.viscosity, key) is not None:
                addon.check(getattr(cfg.viscosity, key), f"viscosity.{key}")
    except ValueError as err:
        raise ConfigError(str(err)) from None


def _geometry(cfg: CaseConfig) -> None:
    n, dx, tank, d = cfg.dim, cfg.dx, cfg.geometry.tank, cfg.domain
    for k, block in enumerate(cfg.geometry.fluid):
        path = f"geometry.fluid.{k}"
        side = min(block.hi[a] - block.lo[a] for a in range(n))
        if dx > side:
            raise ConfigError(f"dx: {dx:g} is larger than {path} (smallest side {side:g}); expected dx <= {side:g}")
        if tank is not None and any(block.lo[a] < tank.lo[a] or block.hi[a] > tank.hi[a] for a in range(n)):
            raise ConfigError(
                f"{path}: block {block.lo} .. {block.hi} lies outside geometry.tank {tank.lo} .. {tank.hi}"
            )
        if d.lo is not None and any(block.lo[a] < d.lo[a] or block.hi[a] > d.hi[a] for a in range(n)):
            raise ConfigError(f"{path}: block {block.lo} .. {block.hi} lies outside the domain {d.lo} .. {d.hi}")
    for axis, periodic in enumerate(d.periodic or []):
        cells = (d.hi[axis] - d.lo[axis]) / dx
        if periodic and abs(cells - round(cells)) > 1e-6:
            raise ConfigError(
                f"domain.hi: periodic axis {axis} is {cells:.4g} dx long; expected a whole number of "
                f"dx, or the lattice leaves a gap at the periodic seam"
            )
    problem = INITIAL_FIELDS[cfg.initial.type].requires(cfg)
    if problem:
        raise ConfigError(f"initial.type: {problem}")
    _body_force(cfg)


def _body_force(cfg: CaseConfig) -> None:
    """A body force field is 2-D, with positive scales; its exact flow is what the initial field and the relaxation
    zones take, so these need it (the initial field's own check: ``initial/``); the zones straddle the seam of a
    periodic x axis."""
    bf = cfg.body_force
    if bf is None:
        if cfg.relaxation is not None:
            raise ConfigError("relaxation: needs body_force (type: decelerating_channel): the exact flow it takes")
        return
    if cfg.dim != 2:
        raise ConfigError(f"body_force.type: {bf.type!r} is 2-D, the case has dim = {cfg.dim}")
    for key in ("U0", "L", "x0", "nu"):
        _positive(getattr(bf, key), f"body_force.{key}")
    if not bf.sigma > -2:
        raise ConfigError(
            f"body_force.sigma: expected a number > -2 (alpha^2 = (sigma + 2) / (sigma + 3) > 0), got {bf.sigma}"
        )
    relax = cfg.relaxation
    if relax is not None:
        if len(relax.interior) != 2 or not relax.interior[1] > relax.interior[0]:
            raise ConfigError(f"relaxation.interior: expected [x_lo, x_hi] with x_hi > x_lo, got {relax.interior}")
        if cfg.domain.lo is None or not (cfg.domain.periodic or [False])[0]:
            raise ConfigError(
                "relaxation: the buffer zones straddle the seam of a periodic x axis (domain.periodic: [true, ...])"
            )


def _positive(value: float, path: str) -> None:
    if not value > 0:
        raise ConfigError(f"{path}: expected a positive number, got {value}")


def _length(vec, n: int, path: str) -> None:
    if vec is not None and len(vec) != n:
        raise ConfigError(f"{path}: expected {n} components (dim = {n}), got {len(vec)}")


def _box(lo, hi, n: int, path: str) -> None:
    _length(lo, n, f"{path}.lo")
    _length(hi, n, f"{path}.hi")
    for axis in range(n):
        if not hi[axis] > lo[axis]:
            raise ConfigError(f"{path}: hi[{axis}] = {hi[axis]} must exceed lo[{axis}] = {lo[axis]}")
