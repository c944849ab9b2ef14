"""Case files: reading (with the line of every key), ``extends``, ``--set`` overrides, loading with the checks, and
dumping the resolved case."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import yaml

from ..viscosity import ADDONS as VISCOSITY_ADDONS
from ..viscosity import REGISTRY as VISCOSITY_MODELS
from .checks import validate
from .convert import as_dataclass, convert, yaml_key
from .schema import CaseConfig, ConfigError


def apply_override(raw: dict, assignment: str) -> None:
    """Apply ``a.b.0.c=VALUE`` (VALUE parsed as YAML) to the raw case mapping in place."""
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment}: expected KEY=VALUE, e.g. time.end=0.1")
    key, text = assignment.split("=", 1)
    try:
        value = yaml.safe_load(text) if text.strip() else None
    except yaml.YAMLError as err:
        problem = getattr(err, "problem", None) or "not YAML"
        raise ConfigError(f"--set {key}: the value {text!r} is not valid YAML ({problem})") from None
    parts = key.strip().split(".")
    node = raw
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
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
    known = {yaml_key(f) for f in dataclasses.fields(VISCOSITY_MODELS[model].Params)} | {"model", *VISCOSITY_ADDONS}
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
        raise ConfigError(
            f"{path}: not a YAML case file (not UTF-8 text: byte {err.start} is "
            f"{err.object[err.start : err.start + 1]!r})"
        ) from None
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
    cfg = as_dataclass(CaseConfig, {**raw, "params": names}, "", names)
    validate(cfg)
    return cfg


def parse(path: str | Path, overrides: list[str] = (), checks=()) -> CaseConfig:
    """A validated config; ``case.load``, the one public loader, adds the preconditions of the physics behind it
    (``checks``: functions of the config that raise ConfigError). Errors read ``FILE:LINE: key.path: what is wrong
    (the value, what was expected)``. A case may start from another: ``extends: other.yaml`` (relative to its
    folder), its own keys merged over."""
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
    try:
        found = base_path.is_file()
    except OSError as err:  # a name too long, say
        raise ConfigError(f"{path}: extends: cannot read {base[:60]!r}: {err.strerror}") from None
    if not found:
        raise ConfigError(f"{path}: extends: no such case file {base!r} (next to it)")
    parent = _extend(base_path, _read(base_path)[0], depth + 1)
    return _merge(parent, raw)


def _merge(base: dict, top: dict) -> dict:
    """Keys of ``top`` over ``base``, mappings merged, except a section that names another model or type."""
    out = dict(base)
    for key, value in top.items():
        old = out.get(key)
        same_kind = (
            isinstance(old, dict) and all(value.get(k, old.get(k)) == old.get(k) for k in ("model", "type"))
            if isinstance(value, dict)
            else False
        )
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
        return {yaml_key(f): _as_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, list):
        return [_as_dict(v) for v in obj]
    if isinstance(obj, dict):
        return {k: _as_dict(v) for k, v in obj.items()}
    return obj


def dump(cfg: CaseConfig) -> str:
    return yaml.safe_dump(to_dict(cfg), sort_keys=False)
