"""The Taichi fields an object holds: its attributes, the tuples among them and, recursively, the taichi_sph
objects it holds (each field once). For memory accounting (tools/bench.py) and layout checks (tests)."""

import taichi as ti


def reachable_fields(obj, seen=None, prefix=""):
    """Yield (dotted name, field) for every field reachable from obj."""
    seen = set() if seen is None else seen
    items = list(vars(obj).items())
    items += [(f"{name}[{k}]", v) for name, t in items if isinstance(t, tuple) for k, v in enumerate(t)]
    for name, value in items:
        if id(value) in seen:
            continue
        seen.add(id(value))
        if isinstance(value, (ti.Field, ti.MatrixField)):
            yield prefix + name, value
        elif hasattr(value, "__dict__") and type(value).__module__.startswith("taichi_sph"):
            yield from reachable_fields(value, seen, f"{prefix}{name}.")
