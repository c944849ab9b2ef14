"""What a person sees of a run: the colouring of the particles (field, unit, range), the view box of the frames,
the renderer of a case, and frames drawn anew from a run's snapshots."""

from pathlib import Path

import numpy as np

from . import case, config, movie, output
from .config.schema import color_fields
from . import solver as solver_mod
from .particles import FLUID
from .render import FrameRenderer, write_legend


def view_box(cfg, scene):
    """The frame shows the initial particles (tank and fluid) with a margin, or the whole periodic domain."""
    if any(scene.periodic):
        return scene.lo, scene.hi
    lo, hi = scene.pos.min(axis=0), scene.pos.max(axis=0)
    margin = 0.05 * (hi - lo).max()
    return lo - margin, hi + margin


def signed(field: str, dim: int) -> bool:
    """A field of either sign, drawn on a diverging map centred at 0: a velocity component, the 2-D vorticity, the
    pressure's deviation."""
    return field.startswith("velocity_") or field == "pressure_deviation" or (field == "vorticity" and dim == 2)


def pressure_deviation(cfg, pressure, state) -> np.ndarray:
    """p less the hydrostatic pressure under the highest fluid particle, rho0 g . (x - x_top) (the dynamic part of
    a flow under gravity); without gravity, p less the fluid's mean pressure."""
    fluid = state["kind"] == FLUID
    if cfg.gravity is None or not any(cfg.gravity):
        return pressure - pressure[fluid].mean()
    g = np.asarray(cfg.gravity, float)
    height = -state["pos"] @ g / np.linalg.norm(g)  # along -g
    return pressure - cfg.fluid.rho0 * np.linalg.norm(g) * (height[fluid].max() - height)


def color_values(cfg, solver, state, field: str, value_range=None):
    """Values, unit, colour range and colour map of a field. Default ranges: from c0 (design Mach 0.1) for speed,
    pressure and density; +-99th percentile of |value| over the fluid for a signed field (symmetric about 0), the
    99th percentile for the 3-D vorticity's magnitude."""
    u = 0.1 * cfg.fluid.c0
    if field == "speed":
        values, unit, default = np.linalg.norm(state["vel"], axis=1), "m/s", (0.0, u)
    elif field == "pressure":
        values, unit, default = solver.eos.pressure(state["rho"]), "Pa", (0.0, cfg.fluid.rho0 * u**2)
    elif field == "density":
        values, unit, default = state["rho"], "kg/m^3", (0.99 * cfg.fluid.rho0, 1.01 * cfg.fluid.rho0)
    else:
        if field == "vorticity":
            values, unit, fallback = solver.vorticity(), "1/s", 1.0
        elif field == "pressure_deviation":
            values = pressure_deviation(cfg, solver.eos.pressure(state["rho"]), state)
            unit, fallback = "Pa", cfg.fluid.rho0 * u**2
        else:
            values, unit, fallback = state["vel"][:, "xyz".index(field[-1])].copy(), "m/s", u
        scale = float(np.percentile(np.abs(values[state["kind"] == FLUID]), 99)) or fallback
        default = (-scale, scale) if signed(field, cfg.dim) else (0.0, scale)
    colormap = "coolwarm" if signed(field, cfg.dim) else "viridis"
    return values, unit, value_range or default, colormap


def renderer_for(cfg, scene, window=None, canvas=None) -> FrameRenderer:
    """The case's frame renderer (offscreen, or into a shown ``window`` whose canvas is ``canvas`` pixels)."""
    return FrameRenderer(
        len(scene.pos),
        cfg.dim,
        *view_box(cfg, scene),
        cfg.dx,
        cfg.output.image_size,
        cfg.output.renderer,
        window=window,
        canvas=canvas,
    )


def rerender(folder: Path, field: str, value_range=None, mp4: bool = False, echo=print) -> Path:
    """Frames of a run folder's snapshots, coloured by ``field`` over one range (``value_range``, or the widest of
    the snapshots' own default ranges), into frames_<field>/ (and an MP4: ``movie.py``)."""
    folder = Path(folder)
    cfg = case.load(folder / "config.yaml")
    snaps = sorted(folder.glob("snapshots/snap_*.npz")) + sorted(folder.glob("snapshots/final.npz"))
    if not snaps:
        raise config.ConfigError(f"{folder}: no snapshots to draw (set output.snapshot_interval)")
    if field not in color_fields(cfg.dim):
        raise config.ConfigError(
            f"--color-by {field}: the run is {cfg.dim}-D; one of {', '.join(color_fields(cfg.dim))}"
        )
    scene, solver = solver_mod.make(cfg)
    readable = []
    for path in snaps:
        data = output.read_snapshot(path)
        if data is None:
            echo(f"[taichi-sph] {path} cannot be read (truncated or corrupt): skipped")
        else:
            readable.append(path)

    def colouring(path, value_range):
        data = output.read_snapshot(path)
        solver.restore(data)
        return float(data["t"]), color_values(cfg, solver, solver.arrays(), field, value_range)

    if value_range is None:  # one range for the whole sequence: the widest of the snapshots' own
        ranges = [vrange for _, (values, _, vrange, _) in map(lambda p: colouring(p, None), readable) if values.any()]
        value_range = (min(r[0] for r in ranges), max(r[1] for r in ranges)) if ranges else None
    renderer = renderer_for(cfg, scene)
    out = folder / f"frames_{field}"
    for k, path in enumerate(readable):
        t, (values, unit, value_range, cmap) = colouring(path, value_range)
        if k == 0:
            write_legend(out, field, unit, value_range, renderer.backend, cmap)
        renderer.render(solver.p.pos, solver.p.kind, values, value_range, out / f"frame_{k:05d}.png", field, unit, t,
                        cmap)  # fmt: skip
    k = len(readable)
    renderer.close()
    echo(f"{k} frames in {out}")
    if mp4:
        echo(movie.encode(out, out / f"{field}.mp4"))
    return out
