"""A headless run: config -> scene -> solver -> run folder (frames, diagnostics, snapshots, metrics)."""
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import taichi as ti

from . import config as config_mod
from . import output
from .probes import make_probes
from .render import FrameRenderer, write_legend
from .scene import build
from .solver import Solver


class SimulationError(RuntimeError):
    """The run became unusable (NaN, escape, dt collapse); the run folder keeps the last good state."""


def init_taichi(cfg) -> None:
    arch = ti.gpu if cfg.arch == "gpu" else ti.cpu
    ti.init(arch=arch, default_fp=ti.f64 if cfg.precision == "f64" else ti.f32, offline_cache=True,
            log_level=ti.WARN)


def make_solver(cfg):
    init_taichi(cfg)
    scene = build(cfg)
    return scene, Solver(cfg, scene)


def describe(cfg, scene, solver) -> list[str]:
    """What the run will compute: particles, resolution, time step and the physics switched on."""
    lines = [f"case {cfg.name}: {cfg.dim}-D, {len(scene.pos)} particles ({scene.n_fluid} fluid, {scene.n_wall} wall), "
             f"dx = {cfg.dx:.4g} m, h = {cfg.h:.4g} m ({cfg.kernel.type}), {cfg.precision}, arch {cfg.arch}",
             f"state equation p = c0^2 (rho - rho0) + p_b: c0 = {cfg.fluid.c0:g} m/s, rho0 = {cfg.fluid.rho0:g}, "
             f"p_b = {cfg.fluid.p_b:g}"]
    physics = []
    if solver.has_gravity:
        physics.append(f"gravity {cfg.gravity}")
    if solver.walls is not None:
        physics.append(f"Adami walls ({cfg.walls.slip})")
    if any(scene.periodic):
        physics.append(f"periodic axes {[a for a, p in enumerate(scene.periodic) if p]}")
    if solver.has_diffusion:
        physics.append(f"delta-SPH {cfg.density_diffusion.type} (delta = {cfg.density_diffusion.delta:g})")
    lines.append("physics: " + (", ".join(physics) if physics else "none beyond pressure"))
    lines.append(viscosity_line(cfg, solver.effective))
    dt = solver.time_step()
    lines.append(f"time step {dt:.4g} s (limited by {solver.dt_limit}); about {math.ceil(cfg.time.end / dt)} steps "
                 f"to t = {cfg.time.end:g} s")
    return lines


def viscosity_line(cfg, eff) -> str:
    if eff is None:
        return f"viscosity: {cfg.viscosity.model} (inviscid)"
    name = cfg.viscosity.model + (" + bulk term (Avalos et al. 2020)" if cfg.viscosity.bulk is not None else "")
    text = (f"viscosity: {name}: shear nu = {eff.nu:.4g} m^2/s (mu = {eff.mu:.4g} Pa s), "
            f"second viscosity lambda = {eff.lam:.4g} Pa s, bulk kappa = {eff.kappa:.4g} Pa s")
    re = reynolds(cfg, eff)
    if re is not None:
        text += f"; Re = U L / nu = {re:.4g}"
    return text


def reynolds(cfg, eff):
    U, L = cfg.reference.U, cfg.reference.L
    if eff is None or eff.nu <= 0 or U is None or L is None:
        return None
    return U * L / eff.nu


@dataclass
class RunResult:
    folder: Path
    metrics: dict


class _Schedule:
    """Fires once each time t passes the next multiple of interval (never when interval is None)."""

    def __init__(self, interval):
        self.interval, self.next = interval, 0.0

    def due(self, t: float) -> bool:
        if self.interval is None or t < self.next - 1e-12:
            return False
        self.next = (math.floor(t / self.interval + 1e-9) + 1) * self.interval
        return True


def _view_box(cfg, scene):
    """The frame shows the initial particles (tank and fluid) with a margin, or the whole periodic domain."""
    if any(scene.periodic):
        return scene.lo, scene.hi
    lo, hi = scene.pos.min(axis=0), scene.pos.max(axis=0)
    margin = 0.05 * (hi - lo).max()
    return lo - margin, hi + margin


def _color_values(cfg, solver, state):
    field = cfg.output.color_by
    if field == "speed":
        values, unit, default = np.linalg.norm(state["vel"], axis=1), "m/s", (0.0, 0.1 * cfg.fluid.c0)
    elif field == "pressure":
        values, unit, default = solver.pressure(state["rho"]), "Pa", (0.0, 0.01 * cfg.fluid.rho0 * cfg.fluid.c0**2)
    else:
        values, unit, default = state["rho"], "kg/m^3", (0.99 * cfg.fluid.rho0, 1.01 * cfg.fluid.rho0)
    return values, unit, cfg.output.color_range or default


def run(cfg, out_dir, overwrite: bool = False, echo=print) -> RunResult:
    scene, solver = make_solver(cfg)
    folder = output.unique_folder(Path(out_dir), overwrite)
    (folder / "config.yaml").write_text(config_mod.dump(cfg))
    for line in describe(cfg, scene, solver):
        echo(line)
    echo(f"run folder: {folder}")

    renderer = None
    if cfg.output.frame_interval is not None:
        renderer = FrameRenderer(len(scene.pos), cfg.dim, *_view_box(cfg, scene), cfg.dx, cfg.output.image_size,
                                 cfg.output.renderer)
    diag = output.CsvLog(folder / "diagnostics.csv")
    probes = make_probes(cfg, solver, folder)
    frames, snaps = _Schedule(cfg.output.frame_interval), _Schedule(cfg.output.snapshot_interval)
    n_total = len(scene.pos)
    frame_count, snap_count = 0, 0
    wall0 = time.perf_counter()
    last_progress = wall0
    last_good = solver.p.state()
    error = None
    try:
        while True:
            state = None
            if solver.steps % cfg.output.diagnostics_every == 0 or solver.t >= cfg.time.end:
                row = solver.diagnostics()
                diag.write(row)
                problem = solver.health() or _limits_crossed(cfg.stop_if, solver, row)
                if problem is not None:
                    error = problem
                    break
                state = solver.p.state()
                last_good = state
                if probes:
                    state["acc"] = solver.p.acc.to_numpy()
                for probe in probes:
                    probe.record(solver.t, row, state)
            if renderer is not None and frames.due(solver.t):
                state = state or solver.p.state()
                values, unit, vrange = _color_values(cfg, solver, state)
                if frame_count == 0:
                    write_legend(folder / "frames", cfg.output.color_by, unit, vrange, renderer.backend)
                renderer.render(solver.p.pos, solver.p.kind, values, vrange,
                                folder / "frames" / f"frame_{frame_count:05d}.png")
                frame_count += 1
            if snaps.due(solver.t):
                state = state or solver.p.state()
                output.write_snapshot(folder / "snapshots" / f"snap_{snap_count:05d}.npz", state,
                                      solver.pressure(state["rho"]), solver.t, solver.steps)
                snap_count += 1
            if solver.t >= cfg.time.end - 1e-12:
                break
            solver.step(max_dt=cfg.time.end - solver.t)
            now = time.perf_counter()
            if now - last_progress >= cfg.output.progress_interval:
                last_progress = now
                echo(_progress(solver, cfg, n_total, now - wall0))
    except KeyboardInterrupt:
        error = "interrupted by the user"
    finally:
        diag.close()
    wall = time.perf_counter() - wall0
    final = last_good if error else solver.p.state()
    output.write_snapshot(folder / "snapshots" / ("last_good.npz" if error else "final.npz"), final,
                          solver.pressure(final["rho"]), solver.t, solver.steps)
    metrics = {"case": cfg.name, "viscous_model": cfg.viscosity.model, "dim": cfg.dim, "dx": cfg.dx,
               "h": cfg.h, "particles": n_total, "fluid_particles": scene.n_fluid, "steps": solver.steps,
               "t_end": solver.t, "wall_s": wall, "particle_steps_per_s": n_total * solver.steps / max(wall, 1e-9),
               "frames": frame_count, "status": "failed" if error else "ok"}
    if solver.effective is not None:
        metrics.update(nu=solver.effective.nu, mu=solver.effective.mu, lambda_=solver.effective.lam,
                       kappa=solver.effective.kappa)
        metrics["Re"] = reynolds(cfg, solver.effective)
    for probe in probes:
        metrics.update(probe.finish())
    if error:
        metrics["error"] = error
    output.write_metrics(folder / "metrics.json", metrics)
    if error:
        raise SimulationError(f"{error}; run stopped at step {solver.steps}. Last good state: "
                              f"{folder / 'snapshots' / 'last_good.npz'}; diagnostics kept in {folder / 'diagnostics.csv'}")
    echo(f"done: {solver.steps} steps, {wall:.1f} s wall, {metrics['particle_steps_per_s']:.3g} particle-steps/s, "
         f"{frame_count} frames in {folder / 'frames'}")
    return RunResult(folder=folder, metrics=metrics)


def _limits_crossed(stop, solver, row):
    if row["max_density_deviation"] > stop.density_deviation:
        return (f"density deviation {row['max_density_deviation']:.3g} exceeds stop_if.density_deviation = "
                f"{stop.density_deviation:g} at t = {solver.t:.6g}")
    if solver.dt_limit != "fixed" and solver.steps > 0 and solver.dt < stop.dt_fraction * solver.dt0:
        return (f"time step collapsed to {solver.dt:.3g} s (initial {solver.dt0:.3g} s, limited by "
                f"{solver.dt_limit}) at t = {solver.t:.6g}")
    return None


def _progress(solver, cfg, n_total: int, wall: float) -> str:
    rate = n_total * solver.steps / wall
    eta = wall * (cfg.time.end - solver.t) / max(solver.t, 1e-30)
    return (f"t = {solver.t:.4g}/{cfg.time.end:g} s  step {solver.steps}  dt = {solver.dt:.3g} ({solver.dt_limit})  "
            f"{rate:.3g} particle-steps/s  ETA {eta:.0f} s")
