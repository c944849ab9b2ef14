"""Case configuration: typed dataclasses, YAML loading, ``--set`` overrides, errors that name the key path.

Numbers may be written as arithmetic on the case's ``params`` (``hi: ["4*a", "3*a"]``), so one
``--set params.a=0.0572`` rescales a whole geometry.
"""
from __future__ import annotations

import ast
import dataclasses
import difflib
import math
import operator
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated as A
from typing import Any, Literal, Optional

import yaml

from .viscosity import ADDONS as VISCOSITY_ADDONS
from .viscosity import REGISTRY as VISCOSITY_MODELS
from .viscosity import bulk as bulk_term


class ConfigError(ValueError):
    """A case file or override that cannot be used; the message names the key path."""


# ---------------------------------------------------------------- sections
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
    velocity: A[Optional[list[float]], "velocity of a plate moving in its own plane (m/s); the particles stay put"] \
        = None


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
    type: A[Literal["rest", "hydrostatic", "taylor_green", "extensional", "acoustic_wave", "elliptical_drop"],
            "named initial field"] = "rest"
    U: A[float, "amplitude of the analytic field (m/s; 1/s for extensional)"] = 1.0


@dataclass
class WallsConfig:
    slip: A[Literal["no_slip", "free_slip"], "wall condition of the viscous term (Adami et al. 2012)"] = "no_slip"
    repulsion: A[float, "strength K / c0^2 of the short-range wall repulsion phi = K (1 - r / dx)^2 (0: off)"] = 0.0


@dataclass
class DiffusionConfig:
    type: A[Literal["none", "molteni", "antuono"], "delta-SPH density diffusion"] = "none"
    delta: A[float, "delta-SPH coefficient"] = 0.1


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


@dataclass
class OutputConfig:
    frame_interval: A[Optional[float], "simulated seconds between PNG frames (null: none)"] = None
    snapshot_interval: A[Optional[float], "simulated seconds between snapshots (null: the final one only)"] = None
    vtk: A[bool, "a ParaView .vtu beside every snapshot"] = True
    diagnostics_every: A[int, "steps between diagnostics rows (and blow-up checks)"] = 10
    progress_interval: A[float, "wall seconds between progress lines"] = 2.0
    color_by: A[Literal["speed", "pressure", "density", "vorticity"], "field that colours the frames"] = "speed"
    color_range: A[Optional[list[float]], "[low, high] of the colour map (default from c0)"] = None
    image_size: A[list[int], "frame size (pixels)"] = field(default_factory=lambda: [800, 600])
    renderer: A[Literal["auto", "ggui", "gui"], "GGUI offscreen, Taichi's CPU ti.GUI, or GGUI where Vulkan exists"] \
        = "auto"


@dataclass
class StopConfig:
    """Blow-up detection: the run stops when one of these is crossed."""
    density_deviation: A[float, "largest allowed max abs(rho - rho0) / rho0"] = 0.2
    dt_fraction: A[float, "smallest allowed dt over the first dt"] = 1e-3
    energy_growth: A[float, "largest allowed gain of the energy budget, in units of the energy that moved"] = 10.0
    wall_penetration: A[float, "deepest a fluid particle may sit inside wall material (in dx) before it counts "
                               "as crossing the wall"] = 0.5


@dataclass
class ReferenceConfig:
    U: A[Optional[float], "reference speed (m/s) for Re = U L / nu"] = None
    L: A[Optional[float], "reference length (m)"] = None


@dataclass
class FrontProbe:
    a: A[float, "column width (m): Z = x_front / a, T = t sqrt(2 g / a)"]


@dataclass
class ChannelProbe:
    flow: A[Literal["poiseuille", "couette"], "which start-up flow: body force gravity[0], or a moving wall"]
    L: A[float, "plate distance (m): plates at y = 0 and y = L"]


@dataclass
class ProbesConfig:
    front: A[Optional[FrontProbe], "dam-break surge front in front.csv, errors against Martin & Moyce"] = None
    extensional: A[bool, "free-patch dissipation against 4 mu A0^2 area (initial.type: extensional)"] = False
    acoustic_decay: A[bool, "fitted decay rate against (lambda + 2 mu) k^2 / (2 rho0)"] = False
    channel: A[Optional[ChannelProbe], "profile against the Poiseuille/Couette series (channel.csv)"] = None
    taylor_green: A[bool, "velocity errors and decay rate against the exact vortex (taylor_green.csv)"] = False
    elliptical_drop: A[bool, "semi-axes against the Monaghan 1994 ODE (semi_axes.csv)"] = False
    standing_wave: A[bool, "decay of the kinetic-energy maxima against 4 nu k^2 (geometry.fluid.0.wave)"] = False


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
    arch: A[Literal["cpu", "gpu", "cuda", "vulkan", "metal"],
            "Taichi backend (gpu: the first GPU backend found)"] = "cpu"
    kernel: KernelConfig = field(default_factory=KernelConfig)
    pressure_gradient: A[Literal["symmetric", "conjugate"],
                         "p_a/rho_a^2 + p_b/rho_b^2, or (p_a + p_b)/(rho_a rho_b): the energy-conserving pair"] \
        = "symmetric"
    gravity: A[Optional[list[float]], "body force per unit mass (m/s^2); null for none"] = None
    domain: DomainConfig = field(default_factory=DomainConfig)
    initial: InitialConfig = field(default_factory=InitialConfig)
    walls: WallsConfig = field(default_factory=WallsConfig)
    density_diffusion: DiffusionConfig = field(default_factory=DiffusionConfig)
    shifting: ShiftingConfig = field(default_factory=ShiftingConfig)
    viscosity: ViscosityConfig = field(default_factory=ViscosityConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    stop_if: StopConfig = field(default_factory=StopConfig)
    reference: ReferenceConfig = field(default_factory=ReferenceConfig)
    probes: ProbesConfig = field(default_factory=ProbesConfig)

    @property
    def h(self) -> float:
        return self.kernel.h_over_dx * self.dx


# ---------------------------------------------------------------- expressions
_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_FUNCS = {"sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "exp": math.exp, "tanh": math.tanh}


def evaluate(expr: str, names: dict[str, float], path: str) -> float:
    """Arithmetic on numbers, ``params`` names, ``pi`` and a few functions; nothing else is allowed."""
    scope = {"pi": math.pi, **names}

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)  # float arithmetic: 9**9**9 overflows at once instead of running for ever
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            return -ev(node.operand) if isinstance(node.op, ast.USub) else ev(node.operand)
        if isinstance(node, ast.Name):
            if node.id not in scope:
                raise ConfigError(f"{path}: '{expr}' is not a number, and '{node.id}' is not a name in params"
                                  f"{_suggest(node.id, scope)}")
            return scope[node.id]
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCS:
            return _FUNCS[node.func.id](*[ev(a) for a in node.args])
        raise ConfigError(f"{path}: '{expr}' is not a number or an arithmetic expression of params")

    try:
        value = float(ev(ast.parse(expr, mode="eval")))
    except ConfigError:
        raise
    except SyntaxError:
        raise ConfigError(f"{path}: '{expr}' is not a number or an arithmetic expression of params") from None
    except OverflowError:
        raise ConfigError(f"{path}: '{expr}' is too large a number") from None
    except (ZeroDivisionError, ValueError, TypeError) as err:
        raise ConfigError(f"{path}: '{expr}' cannot be evaluated ({err})") from None
    if not math.isfinite(value):
        raise ConfigError(f"{path}: '{expr}' is not a finite number (it evaluates to {value})")
    return value


def _suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


# ---------------------------------------------------------------- typed conversion
def _describe(tp) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if origin in (typing.Union, types.UnionType):
        return " or ".join("null" if a is type(None) else _describe(a) for a in typing.get_args(tp))
    if origin is list:
        item = typing.get_args(tp)[0]
        plural = {float: "numbers", int: "integers", bool: "true/false values"}.get(item, "mappings")
        return f"a list of {plural}"
    if origin is dict:
        return "a mapping of names to numbers"
    if dataclasses.is_dataclass(tp):
        return "a mapping"
    return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}.get(tp, str(tp))


def convert(tp, value, path: str, names: dict[str, float]):
    """Turn raw YAML ``value`` into type ``tp``; raise ConfigError naming ``path`` when it does not fit."""
    origin = typing.get_origin(tp)
    bad = ConfigError(f"{path}: expected {_describe(tp)}, got {value!r}")
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return convert(inner[0], value, path, names)
    if origin is Literal:
        if value not in typing.get_args(tp):
            raise ConfigError(f"{path}: expected {_describe(tp)}, got {value!r}{_suggest(str(value), map(str, typing.get_args(tp)))}")
        return value
    if origin is list:
        if not isinstance(value, list):
            raise bad
        return [convert(typing.get_args(tp)[0], v, f"{path}.{k}", names) for k, v in enumerate(value)]
    if origin is dict:
        if not isinstance(value, dict):
            raise bad
        return {str(k): convert(float, v, f"{path}.{k}", names) for k, v in value.items()}
    if tp is ViscosityConfig:
        return _viscosity(value, path, names)
    if dataclasses.is_dataclass(tp):
        return _dataclass(tp, value, path, names)
    if tp is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if tp is float:
        if isinstance(value, bool):
            raise bad
        if isinstance(value, (int, float)):
            return float(value)
        if isinstance(value, str):
            return evaluate(value, names, path)
        raise bad
    if tp is str:
        if not isinstance(value, str):
            raise bad
        return value
    raise TypeError(f"no conversion for {tp}")


def _dataclass(cls, value, path: str, names: dict[str, float]):
    if value is None:
        value = {}
    if not isinstance(value, dict):
        raise ConfigError(f"{_p(path)}: expected a mapping, got {value!r}")
    hints = typing.get_type_hints(cls)  # Annotated docs stripped
    known = {_key(f): f for f in dataclasses.fields(cls)}
    for key in value:
        if key not in known:
            raise ConfigError(f"{_p(path, key)}: unknown key{_suggest(str(key), known)}; "
                              + (f"known keys: {', '.join(known)}" if known else "this section takes no keys"))
    kwargs = {}
    for key, f in known.items():
        if key in value:
            kwargs[f.name] = convert(hints[f.name], value[key], _p(path, key), names)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{_p(path, key)}: missing required key ({_describe(hints[f.name])})")
    return cls(**kwargs)


def _key(f: dataclasses.Field) -> str:
    """The YAML key of a field (``metadata={"key": ...}`` where the name is a Python keyword)."""
    return f.metadata.get("key", f.name)


def _viscosity(value, path: str, names: dict[str, float]) -> ViscosityConfig:
    if not isinstance(value or {}, dict):
        raise ConfigError(f"{path}: expected a mapping, got {value!r}")
    value = dict(value or {})
    model = value.pop("model", "none")
    if model not in VISCOSITY_MODELS:
        raise ConfigError(f"{path}.model: unknown viscous model {model!r}{_suggest(str(model), VISCOSITY_MODELS)}; "
                          f"known models: {', '.join(VISCOSITY_MODELS)}")
    addons = {}
    for key, addon in VISCOSITY_ADDONS.items():
        given = value.pop(key, None)
        if given is not None:
            if model != addon.COMPLETES:
                raise ConfigError(f"{path}.{key}: the {key} term completes the {addon.COMPLETES} stress; use it "
                                  f"with model: {addon.COMPLETES} (got {model!r})")
            addons[key] = _dataclass(addon.Params, given, f"{path}.{key}", names)
    params = _dataclass(VISCOSITY_MODELS[model].Params, value, path, names)
    return ViscosityConfig(model=model, params=params, **addons)


def _p(path: str, key: str | None = None) -> str:
    if key is None:
        return path or "(top level)"
    return f"{path}.{key}" if path else str(key)


# ---------------------------------------------------------------- overrides, loading, dumping
def apply_override(raw: dict, assignment: str) -> None:
    """Apply ``a.b.0.c=VALUE`` (VALUE parsed as YAML) to the raw case mapping in place."""
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment}: expected KEY=VALUE, e.g. time.end=0.1")
    key, text = assignment.split("=", 1)
    value = yaml.safe_load(text) if text.strip() else None
    parts = key.strip().split(".")
    node = raw
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[:depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"--set {key}: '{where}' needs an index below {len(node)}")
            part = int(part)
        elif not isinstance(node, dict):
            raise ConfigError(f"--set {key}: '{'.'.join(parts[:depth])}' is not a mapping")
        if last:
            if parts == ["viscosity", "model"]:
                _keep_known_params(node, value)
            node[part] = value
        else:
            if isinstance(node, dict) and node.get(part) is None:
                node[part] = {}
            node = node[part]


def _keep_known_params(section: dict, model) -> None:
    """A model switched by --set keeps the case's viscosity keys that the new model knows (and the bulk term);
    the old model's own parameters go, so the new one starts from its defaults."""
    if model == section.get("model") or model not in VISCOSITY_MODELS:
        return
    known = {_key(f) for f in dataclasses.fields(VISCOSITY_MODELS[model].Params)} | {"model", *VISCOSITY_ADDONS}
    for key in [k for k in section if k not in known]:
        del section[key]


def load_raw(path: str | Path) -> dict:
    return _read(Path(path))[0]


def _read(path: Path):
    """The raw mapping of a case file and the line of every key path in it."""
    if not path.is_file():
        raise ConfigError(f"{path}: no such case file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError(f"{path}: not a YAML case file (not UTF-8 text: byte {err.start} is "
                          f"{err.object[err.start:err.start + 1]!r})") from None
    try:
        raw = yaml.safe_load(text)
        node = yaml.compose(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else str(path)
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ConfigError(f"{where}: malformed YAML: {problem}") from None
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: a case file must be a mapping of sections, got {type(raw).__name__}")
    lines: dict[str, int] = {}
    _key_lines(node, "", lines)
    return raw, lines


def _key_lines(node, prefix: str, lines: dict) -> None:
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            path = f"{prefix}.{key.value}" if prefix else str(key.value)
            lines[path] = key.start_mark.line + 1
            _key_lines(value, path, lines)
    elif isinstance(node, yaml.SequenceNode):
        for k, value in enumerate(node.value):
            path = f"{prefix}.{k}"
            lines[path] = value.start_mark.line + 1
            _key_lines(value, path, lines)


def _line_of(message: str, lines: dict) -> int | None:
    """Line of the longest key path that the message starts with."""
    path = message.split(":", 1)[0].strip()
    while path:
        if path in lines:
            return lines[path]
        path = path.rpartition(".")[0]
    return None


def from_raw(raw: dict) -> CaseConfig:
    params = raw.get("params") or {}
    if not isinstance(params, dict):
        raise ConfigError(f"params: expected a mapping of names to numbers, got {params!r}")
    names: dict[str, float] = {}
    for key, value in params.items():  # a param may use the params above it
        names[str(key)] = convert(float, value, f"params.{key}", names)
    cfg = _dataclass(CaseConfig, {**raw, "params": names}, "", names)
    validate(cfg)
    return cfg


def load(path: str | Path, overrides: list[str] = (), checks=()) -> CaseConfig:
    """A validated case. Errors read ``FILE:LINE: key.path: what is wrong (the value, what was expected)``.
    A case may start from another: ``extends: other.yaml`` (relative to its folder), its own keys merged over.
    ``checks``: more preconditions, functions of the config that raise ConfigError (``case.load`` adds those of
    the physics behind the config)."""
    raw, lines = _read(Path(path))
    raw = _extend(Path(path), raw)
    for assignment in overrides:
        apply_override(raw, assignment)
    try:
        cfg = from_raw(raw)
        for check in checks:
            check(cfg)
        return cfg
    except ConfigError as err:
        where = str(err).split(":", 1)[0].strip()
        related = [o for o in overrides if _related(o.split("=", 1)[0].strip(), where)]
        if related:  # the problem comes from the command line, not from a line of the file
            raise ConfigError(f"{path}: {err} (with --set {', --set '.join(related)})") from None
        line = _line_of(str(err), lines)
        raise ConfigError(f"{path}:{line}: {err}" if line else f"{path}: {err}") from None


def _related(key: str, path: str) -> bool:
    """One key path lies inside the other (``viscosity`` and ``viscosity.model``)."""
    return key == path or key.startswith(path + ".") or path.startswith(key + ".")


def _extend(path: Path, raw: dict, depth: int = 0) -> dict:
    base = raw.pop("extends", None)
    if base is None:
        return raw
    if not isinstance(base, str) or depth > 8:
        raise ConfigError(f"{path}: extends: expected the file name of another case, got {base!r}")
    base_path = path.parent / base
    parent = _extend(base_path, _read(base_path)[0], depth + 1)
    return _merge(parent, raw)


def _merge(base: dict, top: dict) -> dict:
    """Keys of ``top`` over ``base``, mappings merged, except a section that names another model or type."""
    out = dict(base)
    for key, value in top.items():
        old = out.get(key)
        same_kind = isinstance(old, dict) and all(value.get(k, old.get(k)) == old.get(k) for k in ("model", "type")) \
            if isinstance(value, dict) else False
        out[key] = _merge(old, value) if same_kind else value
    return out


def to_dict(cfg: CaseConfig) -> dict:
    out = _as_dict(cfg)
    visc = out.pop("viscosity")
    out["viscosity"] = {"model": visc["model"], **(visc["params"] or {})}
    for key in VISCOSITY_ADDONS:
        if visc[key] is not None:
            out["viscosity"][key] = visc[key]
    return out


def _as_dict(obj):
    if dataclasses.is_dataclass(obj):
        return {_key(f): _as_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, list):
        return [_as_dict(v) for v in obj]
    if isinstance(obj, dict):
        return {k: _as_dict(v) for k, v in obj.items()}
    return obj


def dump(cfg: CaseConfig) -> str:
    return yaml.safe_dump(to_dict(cfg), sort_keys=False)


# ---------------------------------------------------------------- key reference
def reference_rows():
    """(key, type, default, meaning) of every case key, from the config types (README's table)."""
    rows = []
    _rows(CaseConfig, "", rows)
    for name, module in VISCOSITY_MODELS.items():
        _rows(module.Params, f"viscosity ({name})", rows)
    return rows


def _rows(cls, prefix: str, rows: list) -> None:
    hints = typing.get_type_hints(cls, include_extras=True)
    for f in dataclasses.fields(cls):
        tp, key = hints[f.name], (f"{prefix}.{_key(f)}" if prefix else _key(f))
        meaning = " ".join(m for m in getattr(tp, "__metadata__", ()) if isinstance(m, str))
        bare = typing.get_args(tp)[0] if meaning else tp
        inner = [a for a in typing.get_args(bare) if a is not type(None)] or [bare]
        if key in ("viscosity.params",):
            continue
        if dataclasses.is_dataclass(inner[0]):
            if meaning:
                rows.append((key, _describe(bare), "null" if f.default is None else "required", meaning))
            _rows(inner[0], key + (".N" if typing.get_origin(bare) is list else ""), rows)
            continue
        if f.default is not dataclasses.MISSING:
            default = yaml.safe_dump(f.default, default_flow_style=True).strip().removesuffix("...").strip()
        elif f.default_factory is not dataclasses.MISSING:
            default = yaml.safe_dump(f.default_factory(), default_flow_style=True).strip()
        else:
            default = "required"
        rows.append((key, _describe(bare), default, meaning))


def reference_markdown() -> str:
    lines = ["| key | type | default | meaning |", "|---|---|---|---|"]
    for key, kind, default, meaning in reference_rows():
        lines.append(f"| `{key}` | {kind} | {default} | {meaning.replace('|', '/')} |")
    return "\n".join(lines)


# ---------------------------------------------------------------- physical sense
def validate(cfg: CaseConfig) -> None:
    n = cfg.dim
    if n not in (2, 3):
        raise ConfigError(f"dim: expected 2 or 3, got {n}")
    _positive(cfg.dx, "dx")
    _positive(cfg.fluid.c0, "fluid.c0")
    _positive(cfg.fluid.rho0, "fluid.rho0")
    if not cfg.kernel.h_over_dx >= 1.0:
        raise ConfigError(f"kernel.h_over_dx: expected a number >= 1 (h below dx leaves a particle with almost no "
                          f"neighbours inside the kernel support), got {cfg.kernel.h_over_dx}")
    _positive(cfg.time.end, "time.end")
    _positive(cfg.time.cfl, "time.cfl")
    if cfg.time.dt is not None:
        _positive(cfg.time.dt, "time.dt")
    if cfg.output.diagnostics_every < 1:
        raise ConfigError(f"output.diagnostics_every: expected an integer >= 1, got {cfg.output.diagnostics_every}")
    for key in ("frame_interval", "snapshot_interval"):
        if getattr(cfg.output, key) is not None:
            _positive(getattr(cfg.output, key), f"output.{key}")
    _length(cfg.gravity, n, "gravity")
    if not cfg.geometry.fluid:
        raise ConfigError("geometry.fluid: the case has no fluid block")
    for k, block in enumerate(cfg.geometry.fluid):
        _box(block.lo, block.hi, n, f"geometry.fluid.{k}")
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
            raise ConfigError(f"{path}: block {block.lo} .. {block.hi} lies outside geometry.tank "
                              f"{tank.lo} .. {tank.hi}")
        if d.lo is not None and any(block.lo[a] < d.lo[a] or block.hi[a] > d.hi[a] for a in range(n)):
            raise ConfigError(f"{path}: block {block.lo} .. {block.hi} lies outside the domain {d.lo} .. {d.hi}")
    for axis, periodic in enumerate(d.periodic or []):
        cells = (d.hi[axis] - d.lo[axis]) / dx
        if periodic and abs(cells - round(cells)) > 1e-6:
            raise ConfigError(f"domain.hi: periodic axis {axis} is {cells:.4g} dx long; expected a whole number of "
                              f"dx, or the lattice leaves a gap at the periodic seam")
    kind = cfg.initial.type
    if kind == "hydrostatic" and cfg.gravity is None:
        raise ConfigError("initial.type: 'hydrostatic' needs gravity")
    if kind in ("taylor_green", "extensional", "elliptical_drop") and n != 2:
        raise ConfigError(f"initial.type: {kind!r} is 2-D, the case has dim = {n}")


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
