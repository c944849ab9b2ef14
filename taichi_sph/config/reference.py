"""README's case-key table, from the schema's annotations."""

from __future__ import annotations

import dataclasses
import typing

import yaml

from ..viscosity import REGISTRY as VISCOSITY_MODELS
from .convert import describe, yaml_key
from .schema import CaseConfig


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
        tp, key = hints[f.name], (f"{prefix}.{yaml_key(f)}" if prefix else yaml_key(f))
        meaning = " ".join(m for m in getattr(tp, "__metadata__", ()) if isinstance(m, str))
        bare = typing.get_args(tp)[0] if meaning else tp
        inner = [a for a in typing.get_args(bare) if a is not type(None)] or [bare]
        if key in ("viscosity.params",):
            continue
        if dataclasses.is_dataclass(inner[0]):
            if meaning:
                rows.append((key, describe(bare), "null" if f.default is None else "required", meaning))
            _rows(inner[0], key + (".N" if typing.get_origin(bare) is list else ""), rows)
            continue
        if f.default is not dataclasses.MISSING:
            default = yaml.safe_dump(f.default, default_flow_style=True).strip().removesuffix("...").strip()
        elif f.default_factory is not dataclasses.MISSING:
            default = yaml.safe_dump(f.default_factory(), default_flow_style=True).strip()
        else:
            default = "required"
        rows.append((key, describe(bare), default, meaning))


def reference_markdown() -> str:
    lines = ["| key | type | default | meaning |", "|---|---|---|---|"]
    for key, kind, default, meaning in reference_rows():
        lines.append(f"| `{key}` | {kind} | {default} | {meaning.replace('|', '/')} |")
    return "\n".join(lines)
