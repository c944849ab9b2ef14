"""Scene: particles and initial fields, as numpy arrays, built from a validated case.

Geometry primitives: fluid blocks (boxes or inscribed ellipses) filled on a lattice of spacing dx (particle centres
at lo + (k + 1/2) dx), wall blocks (plates, optionally sliding in their plane) and a
tank whose walls are ``layers`` lattice rows of dummy particles outside its box. Named initial fields:
``rest``, ``hydrostatic`` (p = p_b + rho0 |g| (y_top - y) in each block), ``taylor_green``, ``extensional``
(u = U (x - x_c), v = -U (y - y_c) about the centre of the fluid), ``elliptical_drop`` (u = -U x, v = U y,
p = rho0 U^2 (R^2 - r^2) / 2), ``acoustic_wave`` (u = U sin(k (x - x_lo)),
k = 2 pi / domain length, rho = rho0: a standing acoustic wave) and ``decelerating_channel`` (the exact flow of
``body_force`` at t = 0, on a lattice stretched along x so that the spacing is 1 / rho: equal masses).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from .body_force import exact_flow
from .config import CaseConfig, ConfigError
from .eos import StateEquation
from .neighbors import SKIN, cells_along
from .particles import FLUID, WALL
from .resolved import Solid, fluid_span, lattice_axes, resolve

# memory a particle takes, per dimension in f32 (Taichi fields and the numpy scene; twice in f64): the slope of peak
# RSS over a_over_dx = 50, 200, 400 of the 2-D dam break is 243 bytes a particle
BYTES_PER_PARTICLE = 125


@dataclass
class Scene:
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    lo: np.ndarray  # neighbour-grid domain
    hi: np.ndarray
    periodic: tuple
    solids: list = field(default_factory=list)  # Solid boxes of the walls (for the wall-crossing check)

    @property
    def n_fluid(self) -> int:
        return int(np.sum(self.kind == FLUID))

    @property
    def n_wall(self) -> int:
        return int(np.sum(self.kind == WALL))

    def state(self) -> dict:
        return {"pos": self.pos, "vel": self.vel, "rho": self.rho, "mass": self.mass, "kind": self.kind}


def lattice(lo, hi, dx: float) -> np.ndarray:
    """Cell-centred lattice points filling the box [lo, hi]."""
    return np.stack(np.meshgrid(*lattice_axes(lo, hi, dx), indexing="ij"), axis=-1).reshape(-1, len(lo))


def tank_walls(cfg: CaseConfig, solid: Solid) -> np.ndarray:
    pts = lattice(solid.lo, solid.hi, cfg.dx)
    inside = np.all((pts > np.asarray(solid.hollow_lo)) & (pts < np.asarray(solid.hollow_hi)), axis=1)
    return pts[~inside]


def surface(block, x: np.ndarray) -> np.ndarray:
    """Height of the block's top surface above x (a cosine wave where ``wave`` is given)."""
    if block.wave is None:
        return np.full(len(x), block.hi[1])
    amplitude, length = block.wave
    return block.hi[1] + amplitude * np.cos(2.0 * np.pi * (x[:, 0] - block.lo[0]) / length)


def fluid_points(block, dx: float) -> np.ndarray:
    lo, hi = list(block.lo), list(block.hi)
    if block.wave is not None:
        hi[1] += abs(block.wave[0])
    pts = lattice(lo, hi, dx)
    if block.wave is not None:
        pts = pts[pts[:, 1] < surface(block, pts)]
    if block.shape == "ellipse":
        centre = 0.5 * (np.asarray(block.lo) + np.asarray(block.hi))
        semi = 0.5 * (np.asarray(block.hi) - np.asarray(block.lo))
        pts = pts[np.sum(((pts - centre) / semi) ** 2, axis=1) <= 1.0]
    return pts


def estimate_count(cfg: CaseConfig) -> int:
    """The particles of the case, from its geometry alone (nothing allocated): blocks as full boxes of lattice
    points, a tank as its wall shell."""

    def points(lo, hi) -> int:
        return math.prod(max(1, round((b - a) / cfg.dx)) for a, b in zip(lo, hi))

    count = sum(points(block.lo, block.hi) for block in cfg.geometry.fluid)
    count += sum(points(block.lo, block.hi) for block in cfg.geometry.walls)
    if cfg.geometry.tank is not None:
        solid = resolve(cfg).solids[0]
        count += points(solid.lo, solid.hi) - points(solid.hollow_lo, solid.hollow_hi)
    return count


def check_memory(cfg: CaseConfig) -> None:
    """Stop before anything is allocated when the case cannot fit in the machine's memory, or its neighbour grid
    in a Taichi field (indexed by i32)."""
    count = estimate_count(cfg)
    physics = resolve(cfg)
    cells = math.prod(cells_along(b - a, physics.support, SKIN * cfg.h) for a, b in zip(physics.lo, physics.hi))
    need = count * BYTES_PER_PARTICLE * cfg.dim * (2 if cfg.precision == "f64" else 1) + 16 * cells
    available = _available_memory()
    if available is not None and need > 0.8 * available:
        raise ConfigError(
            f"dx: at dx = {cfg.dx:g} the case has about {count:.3g} particles, about "
            f"{need / 2**30:.3g} GiB of memory; this machine has {available / 2**30:.3g} GiB "
            f"available (a larger dx, or a smaller geometry, fits)"
        )
    if 2 * cells >= 2**31:  # fluid and wall lists
        key = "domain" if cfg.domain.lo is not None else "geometry"
        raise ConfigError(
            f"{key}: the neighbour grid of the case's box would have {cells:.3g} cells, more than a Taichi field "
            f"indexes (2^31 lists, two per cell): a smaller box or a larger h"
        )


def _available_memory() -> float | None:
    try:
        with open("/proc/meminfo") as info:
            for line in info:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def build(cfg: CaseConfig) -> Scene:
    check_memory(cfg)
    n, dx, rho0 = cfg.dim, cfg.dx, cfg.fluid.rho0
    blocks = [fluid_points(b, dx) for b in cfg.geometry.fluid]
    fluid = np.concatenate(blocks)
    tops = np.concatenate([surface(b, p) for p, b in zip(blocks, cfg.geometry.fluid)])
    physics = resolve(cfg)
    walls = [tank_walls(cfg, physics.solids[0])] if cfg.geometry.tank is not None else []
    wall_vel = [np.zeros_like(walls[0])] if walls else []
    for block in cfg.geometry.walls:
        pts = lattice(block.lo, block.hi, dx)
        walls.append(pts)
        wall_vel.append(np.tile(np.asarray(block.velocity or [0.0] * n, float), (len(pts), 1)))
    walls = np.concatenate(walls) if walls else np.zeros((0, n))
    wall_vel = np.concatenate(wall_vel) if wall_vel else np.zeros((0, n))
    lo, hi, periodic = np.asarray(physics.lo), np.asarray(physics.hi), physics.periodic

    mass_f = None
    if cfg.initial.type == "decelerating_channel":
        fluid, mass_f = channel_lattice(cfg, fluid)
    p, vel = _initial(cfg, fluid, tops, lo, hi)
    rho_f = _state_equation(cfg).density(p)
    pos = np.concatenate([fluid, walls])
    rho = np.concatenate([rho_f, np.full(len(walls), rho0)])
    vel = np.concatenate([vel, wall_vel])
    kind = np.concatenate([np.full(len(fluid), FLUID), np.full(len(walls), WALL)]).astype(np.int8)
    mass = rho * dx**n
    if mass_f is not None:
        mass[: len(fluid)] = mass_f
    return Scene(
        pos=pos, vel=vel, rho=rho, mass=mass, kind=kind, lo=lo, hi=hi, periodic=periodic, solids=list(physics.solids)
    )


def channel_lattice(cfg: CaseConfig, x: np.ndarray):
    """The fluid lattice stretched along x so that each column carries the same mass of the exact density
    rho = rho0 cosh(b x0) / cosh(b x): the mass coordinate int rho dx = rho0 cosh(b x0) gd(b x) / b (gd, the
    Gudermannian 2 atan(tanh(z / 2))) is uniform over the columns. Returns the points and their (equal) masses."""
    flow, (lo, hi) = exact_flow(cfg), fluid_span(cfg)
    b = flow.b
    gd = lambda z: 2.0 * np.arctan(np.tanh(0.5 * z))  # noqa: E731
    share = (x[:, 0] - lo) / (hi - lo)  # the cell-centred columns' share of the span
    phi = gd(b * lo) + share * (gd(b * hi) - gd(b * lo))
    out = x.copy()
    out[:, 0] = 2.0 * np.arctanh(np.tan(0.5 * phi)) / b
    mean_rho = flow.rho0 * math.cosh(b * flow.x0) * (gd(b * hi) - gd(b * lo)) / (b * (hi - lo))
    return out, np.full(len(x), mean_rho * cfg.dx**cfg.dim)


def _initial(cfg: CaseConfig, x: np.ndarray, tops: np.ndarray, lo, hi):
    init, rho0, p_b = cfg.initial, cfg.fluid.rho0, cfg.fluid.p_b
    vel = np.zeros_like(x)
    p = np.full(len(x), p_b)
    if init.type == "hydrostatic":
        p = p_b + rho0 * abs(cfg.gravity[1]) * (tops - x[:, 1])
    elif init.type == "taylor_green":
        k = 2.0 * math.pi / (hi[0] - lo[0])
        X, Y = x[:, 0] - lo[0], x[:, 1] - lo[1]
        vel[:, 0] = -init.U * np.cos(k * X) * np.sin(k * Y)
        vel[:, 1] = init.U * np.sin(k * X) * np.cos(k * Y)
        p = p_b - 0.25 * rho0 * init.U**2 * (np.cos(2 * k * X) + np.cos(2 * k * Y))
    elif init.type in ("extensional", "elliptical_drop"):
        centre = 0.5 * (x.min(axis=0) + x.max(axis=0))
        sign = 1.0 if init.type == "extensional" else -1.0
        vel[:, 0] = sign * init.U * (x[:, 0] - centre[0])
        vel[:, 1] = -sign * init.U * (x[:, 1] - centre[1])
        if init.type == "elliptical_drop":  # p = rho0 A0^2 (R^2 - r^2) / 2 (Monaghan 1994)
            R = 0.5 * (x[:, 0].max() - x[:, 0].min() + cfg.dx)
            p = p_b + 0.5 * rho0 * init.U**2 * (R**2 - np.sum((x - centre) ** 2, axis=1))
    elif init.type == "acoustic_wave":  # a wavelength across the fluid: u = 0 at walls bounding it, or periodic
        x_lo, x_hi = fluid_span(cfg)
        vel[:, 0] = init.U * np.sin(2.0 * math.pi * (x[:, 0] - x_lo) / (x_hi - x_lo))
    elif init.type == "decelerating_channel":
        flow = exact_flow(cfg)
        vel[:, 0] = flow.velocity(x[:, 0], x[:, 1], 0.0)
        p = _state_equation(cfg).pressure(flow.density(x[:, 0]))
    return p, vel


def _state_equation(cfg) -> StateEquation:
    return StateEquation(cfg.fluid.rho0, cfg.fluid.c0, cfg.fluid.p_b)
