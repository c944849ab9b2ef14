"""The case schema: one dataclass per YAML section, each field annotated with its meaning (README's key table)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated as A
from typing import Any, Literal, Optional

from ..diffusion import REGISTRY as DIFFUSION_TERMS
from ..forces import PRESSURE as PRESSURE_FORMS
from ..initial import REGISTRY as INITIAL_FIELDS
from ..probes import ProbesConfig
from ..slip import REGISTRY as WALL_CONDITIONS
from ..viscosity import REGISTRY as VISCOSITY_MODELS
from ..viscosity import bulk as bulk_term


class ConfigError(ValueError):
    """A case file or override that cannot be used; the message names the key path."""


class Registered(str):
    """A key that names an entry of a registry (read when a case is loaded: a term registered later counts)."""

    registry: dict = {}


def registered(registry: dict) -> type:
    return type("Registered", (Registered,), {"registry": registry})


DiffusionType = registered(DIFFUSION_TERMS)
PressureForm = registered(PRESSURE_FORMS)
InitialField = registered(INITIAL_FIELDS)
WallCondition = registered(WALL_CONDITIONS)


# Each key's meaning and unit is its Annotated text: README's key reference is generated from it.
@dataclass
class KernelConfig:
    type: A[Literal["wendland_c2", "cubic_spline", "quintic_spline"], "smoothing kernel"] = "wendland_c2"
    h_over_dx: A[float, "smoothing length h over the particle spacing"] = 2.0


@dataclass
class FluidConfig:
    c0: A[float, "numerical sound speed (m/s) of p = c0^2 (rho - rho0) + p_b"]
    rho0: A[float, "reference density (kg/m^3)"] = 1000.0
    p_b: A[float, "background pressure (Pa)"] = 0.0


@dataclass
class Block:
    lo: A[list[float], "lower corner (m)"]
    hi: A[list[float], "upper corner (m)"]
    shape: A[Literal["box", "ellipse"], "the box, or the ellipse (ellipsoid) inscribed in it"] = "box"
    wave: A[Optional[list[float]], "[amplitude, wavelength] (m): top surface y = hi + A cos(2 pi (x - lo) / L)"] = None


@dataclass
class WallBlock:
    lo: A[list[float], "lower corner (m)"]
    hi: A[list[float], "upper corner (m)"]
    velocity: A[Optional[list[float]], "velocity of a plate moving in its own plane (m/s); the particles stay put"] = (
        None
    )


@dataclass
class Tank:
    lo: A[list[float], "lower corner of the inner wall surface (m)"]
    hi: A[list[float], "upper corner (m)"]
    layers: A[Optional[int], "rows of wall particles (default: enough to fill the kernel support)"] = None
    open_top: A[bool, "no wall at the top (y = hi)"] = True


@dataclass
class GeometryConfig:
    fluid: A[list[Block], "fluid blocks, filled on the dx lattice"]
    tank: A[Optional[Tank], "dummy-particle walls around a box"] = None
    walls: A[list[WallBlock], "blocks filled with wall particles (plates of a channel)"] = field(default_factory=list)


@dataclass
class DomainConfig:
    lo: A[Optional[list[float]], "lower corner of the neighbour grid (m; default: the particles' box, padded)"] = None
    hi: A[Optional[list[float]], "upper corner (m)"] = None
    periodic: A[Optional[list[bool]], "periodic axes (each a whole number of dx long)"] = None


@dataclass
class InitialConfig:
    type: A[InitialField, "named initial field (the guide's table of initial fields)"] = "rest"
    U: A[float, "amplitude of the analytic field (m/s; 1/s for extensional)"] = 1.0
    coefficients: A[
        Optional[list[float]], "a field's own coefficients in units of U (abc_flow: A, B, C; default 1, 1, 1)"
    ] = None


@dataclass
class BodyForceConfig:
    """A body force that is a field of position and time, with the exact flow it drives."""

    type: A[
        Literal["decelerating_channel"],
        "named field: the seed's compression-expansion flow "
        "u = U0 cosh(b x) / cosh(b x0) sin(pi y / L) exp(-nu alpha^2 (pi / L)^2 t), v = 0, "
        "rho = rho0 cosh(b x0) / cosh(b x)",
    ]
    U0: A[float, "velocity amplitude at x = x0 (m/s)"]
    L: A[float, "half the period in y (m): u = 0 at y = 0 and L"]
    x0: A[float, "where rho = rho0 (m); b x0 <= 0.5 keeps the x-spacing within ~13 %"]
    nu: A[float, "the flow's kinematic shear viscosity (m^2/s)"]
    sigma: A[float, "the flow's lambda' / nu (second over shear viscosity): alpha^2 = (sigma + 2) / (sigma + 3)"]


@dataclass
class RelaxationConfig:
    interior: A[
        list[float],
        "[x_lo, x_hi] (m): every step, fluid particles outside it take body_force's exact "
        "u, v and rho (buffer zones; at least one kernel support wide up to the periodic seam)",
    ]


@dataclass
class WallsConfig:
    slip: A[WallCondition, "wall condition of the viscous terms (Adami et al. 2012; the guide's table)"] = "no_slip"
    repulsion: A[float, "strength K / c0^2 of the short-range wall repulsion phi = K (1 - r / dx)^2 (0: off)"] = 0.0
    tension: A[
        bool,
        "false: a wall's pressure is held at >= 0, p_w = max(p_w, 0) (a spray particle or a film in tension is "
        "not held to the wall by a negative wall pressure)",
    ] = True


@dataclass
class DiffusionConfig:
    type: A[DiffusionType, "density diffusion: delta-SPH, or the Riemann solver's continuity part (method.md)"] = "none"
    delta: A[float, "delta-SPH coefficient (molteni, antuono)"] = 0.1


@dataclass
class ShiftingConfig:
    type: A[Literal["none", "sun2017"], "particle shifting (Sun et al. 2017 delta+-SPH)"] = "none"
    R: A[float, "anti-clumping weight R in 1 + R (W / W(dx))^n"] = 0.2
    n: A[int, "its exponent n"] = 4


@dataclass
class ViscosityConfig:
    model: A[str, "viscous term: " + ", ".join(VISCOSITY_MODELS)] = "none"
    params: A[Any, "the model's own keys"] = None
    bulk: A[Optional[bulk_term.Params], "Avalos et al. 2020 bulk term (monaghan_gingold only)"] = None  # ADDONS


@dataclass
class TimeConfig:
    end: A[float, "end time (s)"]
    cfl: A[float, "C in dt <= C h / (c0 + max abs(v))"] = 0.25
    viscous_factor: A[float, "C in dt <= C h^2 / max(nu, (lambda + 2 mu) / rho0)"] = 0.125
    force_factor: A[float, "C in dt <= C sqrt(h / max abs(a))"] = 0.25
    dt: A[Optional[float], "fixed time step (s); default adaptive"] = None


COLOR_FIELDS = (
    "speed",
    "pressure",
    "pressure_deviation",
    "density",
    "vorticity",
    "velocity_x",
    "velocity_y",
    "velocity_z",
)


def color_fields(dim: int) -> tuple:
    """The fields a frame of a case of dimension ``dim`` may be coloured by (velocity_z in 3-D only)."""
    return tuple(f for f in COLOR_FIELDS if f != "velocity_z" or dim == 3)


@dataclass
class OutputConfig:
    frame_interval: A[Optional[float], "simulated seconds between PNG frames (null: none)"] = None
    snapshot_interval: A[Optional[float], "simulated seconds between snapshots (null: the final one only)"] = None
    vtk: A[bool, "a ParaView .vtu beside every snapshot"] = True
    diagnostics_every: A[int, "steps between diagnostics rows (and blow-up checks)"] = 10
    progress_interval: A[float, "wall seconds between progress lines"] = 2.0
    color_by: A[Literal[COLOR_FIELDS], "field that colours the frames"] = "speed"
    color_range: A[
        Optional[list[float]],
        "[low, high] of the colour map (default: from c0 for speed, pressure and density; for a signed field, "
        "vorticity in 2-D, a velocity component and the pressure's deviation from hydrostatics, +-99th percentile "
        "of its magnitude, on a diverging map)",
    ] = None
    image_size: A[list[int], "frame size (pixels)"] = field(default_factory=lambda: [800, 600])
    renderer: A[Literal["auto", "ggui", "gui"], "GGUI offscreen, Taichi's CPU ti.GUI, or GGUI where Vulkan exists"] = (
        "auto"
    )


@dataclass
class StopConfig:
    """Blow-up detection: the run stops when one of these is crossed."""

    density_deviation: A[float, "largest allowed max abs(rho - rho0) / rho0"] = 0.2
    dt_fraction: A[float, "smallest allowed dt over the first dt"] = 1e-3
    energy_growth: A[float, "largest allowed gain of the energy budget, in units of the energy that moved"] = 10.0
    wall_penetration: A[
        float, "deepest a fluid particle may sit inside wall material (in dx) before it counts as crossing the wall"
    ] = 0.5


@dataclass
class ReferenceConfig:
    U: A[Optional[float], "reference speed (m/s) for Re = U L / nu"] = None
    L: A[Optional[float], "reference length (m)"] = None


@dataclass
class CaseConfig:
    name: A[str, "case name (default run folder runs/NAME)"]
    dim: A[int, "2 or 3"]
    dx: A[float, "particle spacing (m)"]
    fluid: FluidConfig
    geometry: GeometryConfig
    time: TimeConfig
    description: A[str, "what the case shows"] = ""
    params: A[dict[str, float], "named numbers that other values may use in arithmetic"] = field(default_factory=dict)
    precision: A[Literal["f32", "f64"], "floating-point precision"] = "f32"
    arch: A[Literal["cpu", "gpu", "cuda", "vulkan", "metal"], "Taichi backend (gpu: the first GPU backend found)"] = (
        "cpu"
    )
    kernel: KernelConfig = field(default_factory=KernelConfig)
    pressure_gradient: A[
        PressureForm, "p_a/rho_a^2 + p_b/rho_b^2, or (p_a + p_b)/(rho_a rho_b): the energy-conserving pair"
    ] = "symmetric"
    gravity: A[Optional[list[float]], "body force per unit mass (m/s^2); null for none"] = None
    body_force: A[Optional[BodyForceConfig], "a body force field of position and time (beside gravity)"] = None
    relaxation: A[Optional[RelaxationConfig], "buffer zones held at body_force's exact flow"] = None
    domain: DomainConfig = field(default_factory=DomainConfig)
    initial: InitialConfig = field(default_factory=InitialConfig)
    walls: WallsConfig = field(default_factory=WallsConfig)
    density_diffusion: DiffusionConfig = field(default_factory=DiffusionConfig)
    shifting: ShiftingConfig = field(default_factory=ShiftingConfig)
    viscosity: ViscosityConfig = field(default_factory=ViscosityConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    stop_if: StopConfig = field(default_factory=StopConfig)
    reference: ReferenceConfig = field(default_factory=ReferenceConfig)
    probes: ProbesConfig = field(default_factory=lambda: ProbesConfig())  # the name read when a case is made

    @property
    def h(self) -> float:
        return self.kernel.h_over_dx * self.dx
