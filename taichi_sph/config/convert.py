"""Raw YAML values into the typed schema; every error names the key path and what was expected."""

from __future__ import annotations

import dataclasses
import types
import typing
from typing import Any, Literal

from ..viscosity import ADDONS as VISCOSITY_ADDONS
from ..viscosity import REGISTRY as VISCOSITY_MODELS
from .expressions import evaluate, suggest
from .schema import ConfigError, Registered, ViscosityConfig


def describe(tp) -> str:
    origin = typing.get_origin(tp)
    if _registered(tp):
        return "one of " + ", ".join(repr(a) for a in tp.registry)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if origin in (typing.Union, types.UnionType):
        return " or ".join("null" if a is type(None) else describe(a) for a in typing.get_args(tp))
    if origin is list:
        item = typing.get_args(tp)[0]
        plural = {float: "numbers", int: "integers", bool: "true/false values"}.get(item, "mappings")
        return f"a list of {plural}"
    if origin is dict:
        return "a mapping of names to numbers"
    if dataclasses.is_dataclass(tp):
        return "a mapping"
    return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}.get(tp, str(tp))


def _registered(tp) -> bool:
    return isinstance(tp, type) and issubclass(tp, Registered)


def convert(tp, value, path: str, names: dict[str, float]):
    """Turn raw YAML ``value`` into type ``tp``; raise ConfigError naming ``path`` when it does not fit."""
    origin = typing.get_origin(tp)
    bad = ConfigError(f"{path}: expected {describe(tp)}, got {value!r}")
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return convert(inner[0], value, path, names)
    if _registered(tp):
        if not isinstance(value, str) or value not in tp.registry:
            raise ConfigError(f"{path}: expected {describe(tp)}, got {value!r}{suggest(str(value), tp.registry)}")
        return value
    if origin is Literal:
        if value not in typing.get_args(tp):
            hint = suggest(str(value), map(str, typing.get_args(tp)))
            raise ConfigError(f"{path}: expected {describe(tp)}, got {value!r}{hint}")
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
        return as_dataclass(tp, value, path, names)
    if tp is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        if abs(value) > MAX_INT:
            raise ConfigError(f"{path}: expected an integer of magnitude at most {MAX_INT}, got {value}")
        return value
    if tp is float:
        if isinstance(value, bool):
            raise bad
        if isinstance(value, (int, float)):
            return _in_range(float(value), path)
        if isinstance(value, str):
            return _in_range(evaluate(value, names, path), path)
        raise bad
    if tp is str:
        if not isinstance(value, str):
            raise bad
        return value
    raise TypeError(f"no conversion for {tp}")


MAX_NUMBER = 1e100  # a case's numbers, their squares and their products stay finite in f64
MAX_INT = 2**31 - 1


def _in_range(value: float, path: str) -> float:
    if not abs(value) <= MAX_NUMBER:  # also NaN
        raise ConfigError(f"{path}: expected a finite number of magnitude at most {MAX_NUMBER:g}, got {value}")
    return value


def as_dataclass(cls, value, path: str, names: dict[str, float]):
    if value is None:
        value = {}
    if not isinstance(value, dict):
        raise ConfigError(f"{key_path(path)}: expected a mapping, got {value!r}")
    hints = typing.get_type_hints(cls)  # Annotated docs stripped
    known = {yaml_key(f): f for f in dataclasses.fields(cls)}
    for key in value:
        if key not in known:
            raise ConfigError(
                f"{key_path(path, key)}: unknown key{suggest(str(key), known)}; "
                + (f"known keys: {', '.join(known)}" if known else "this section takes no keys")
            )
    kwargs = {}
    for key, f in known.items():
        if key in value:
            kwargs[f.name] = convert(hints[f.name], value[key], key_path(path, key), names)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{key_path(path, key)}: missing required key ({describe(hints[f.name])})")
    return cls(**kwargs)


def yaml_key(f: dataclasses.Field) -> str:
    """The YAML key of a field (``metadata={"key": ...}`` where the name is a Python keyword)."""
    return f.metadata.get("key", f.name)


def _viscosity(value, path: str, names: dict[str, float]) -> ViscosityConfig:
    if not isinstance(value or {}, dict):
        raise ConfigError(f"{path}: expected a mapping, got {value!r}")
    value = dict(value or {})
    model = value.pop("model", "none")
    if not isinstance(model, str) or model not in VISCOSITY_MODELS:
        raise ConfigError(
            f"{path}.model: unknown viscous model {model!r}{suggest(str(model), VISCOSITY_MODELS)}; "
            f"known models: {', '.join(VISCOSITY_MODELS)}"
        )
    addons = {}
    for key, addon in VISCOSITY_ADDONS.items():
        given = value.pop(key, None)
        if given is not None:
            if model != addon.COMPLETES:
                raise ConfigError(
                    f"{path}.{key}: the {key} term completes the {addon.COMPLETES} stress; use it "
                    f"with model: {addon.COMPLETES} (got {model!r})"
                )
            addons[key] = as_dataclass(addon.Params, given, f"{path}.{key}", names)
    params = as_dataclass(VISCOSITY_MODELS[model].Params, value, path, names)
    return ViscosityConfig(model=model, params=params, **addons)


def key_path(path: str, key: str | None = None) -> str:
    if key is None:
        return path or "(top level)"
    return f"{path}.{key}" if path else str(key)
