"""A headless run: config -> scene -> solver -> run folder (frames, diagnostics, snapshots, metrics)."""

import math
import signal
import time
from dataclasses import dataclass
from pathlib import Path


from . import backend, case
from . import config as config_mod
from . import output
from .monitor import Monitor
from .probes import make_probes, sampled
from .render import write_legend
from .scene import build
from .solver import Solver
from .solver import make as make_solver  # noqa: F401 (scene and solver of a case, on its backend)
from .diffusion import REGISTRY as DIFFUSION_TERMS
from .viscosity import REGISTRY as VISCOUS_MODELS
from .viscosity import addons_of, needed_h_over_dx
from .visuals import color_values, renderer_for


class SimulationError(RuntimeError):
    """The run became unusable (NaN, escape, dt collapse); the run folder keeps the last good state."""


def init_taichi(cfg) -> None:
    backend.init(cfg.arch, cfg.precision)


def describe(cfg, scene, solver) -> list[str]:
    """What the run will compute: particles, resolution, time step and the physics switched on."""
    lines = [
        f"case {cfg.name}: {cfg.dim}-D, {len(scene.pos)} particles ({scene.n_fluid} fluid, {scene.n_wall} wall), "
        f"dx = {cfg.dx:.4g} m, h = {cfg.h:.4g} m ({cfg.kernel.type}), {cfg.precision}, arch {cfg.arch}",
        f"state equation p = c0^2 (rho - rho0) + p_b: c0 = {cfg.fluid.c0:g} m/s, rho0 = {cfg.fluid.rho0:g}, "
        f"p_b = {cfg.fluid.p_b:g}",
    ]
    resolved, physics = solver.physics, []
    if resolved.has("gravity"):
        physics.append(f"gravity {cfg.gravity}")
    if resolved.has("walls"):
        traits = [cfg.walls.slip]
        if not cfg.walls.tension:
            traits.append("taking no tension")
        if cfg.walls.repulsion > 0:
            traits.append(f"repulsion {cfg.walls.repulsion:g}")
        physics.append(f"Adami walls ({', '.join(traits)})")
    if any(resolved.periodic):
        physics.append(f"periodic axes {[a for a, p in enumerate(resolved.periodic) if p]}")
    if resolved.has("density_diffusion"):
        dd = cfg.density_diffusion
        term = DIFFUSION_TERMS[dd.type]
        physics.append(
            f"delta-SPH {dd.type} (delta = {dd.delta:g})" if term.READS_DELTA else f"{dd.type} density diffusion"
        )
    if resolved.has("body_force"):
        bf = cfg.body_force
        physics.append(
            f"body force {bf.type} (U0 = {bf.U0:g}, L = {bf.L:g}, x0 = {bf.x0:.4g}, nu = {bf.nu:g}, "
            f"sigma = {bf.sigma:g})"
        )
    if resolved.has("relaxation"):
        lo, hi = cfg.relaxation.interior
        physics.append(f"buffer zones at the exact flow outside {lo:.4g} <= x <= {hi:.4g}")
    lines.append("physics: " + (", ".join(physics) if physics else "none beyond pressure"))
    lines.append(viscosity_line(cfg, resolved.effective))
    clock = solver.clock()
    lines.append(
        f"time step {clock.dt:.4g} s (limited by {clock.dt_limit}); about "
        f"{math.ceil(cfg.time.end / clock.dt)} steps to t = {cfg.time.end:g} s"
    )
    return lines


def viscosity_line(cfg, eff) -> str:
    if eff is None:
        return f"viscosity: {cfg.viscosity.model} (inviscid)"
    name = " + ".join([cfg.viscosity.model] + [f"{key} term" for key in addons_of(cfg)])
    form = " (kinematic: nu, lambda / rho constant)" if eff.kinematic else ""
    text = (
        f"viscosity: {name}{form}: shear nu = {eff.nu:.4g} m^2/s (mu = {eff.mu:.4g} Pa s), "
        f"second viscosity lambda = {eff.lam:.4g} Pa s, bulk kappa = {eff.kappa:.4g} Pa s"
    )
    re = reynolds(cfg, eff)
    if re is not None:
        text += f"; Re = U L / nu = {re:.4g}"
    bound = getattr(VISCOUS_MODELS[cfg.viscosity.model], "bound", lambda params: "")(cfg.viscosity.params)
    text += f" ({bound})" if bound else ""
    needed = needed_h_over_dx(cfg)
    if needed is not None:
        text += f"; h = {cfg.kernel.h_over_dx:g} dx: this term's pair sum is within 0.5 % of nu from h = {needed:g} dx"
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
    """Fires once each time t passes the next multiple of interval (never when interval is None); the run's
    steps land on those times."""

    def __init__(self, interval):
        self.interval, self.next = interval, 0.0

    def upcoming(self) -> float:
        return math.inf if self.interval is None else self.next

    def due(self, t: float) -> bool:
        if self.interval is None or t < self.next - 1e-12:
            return False
        self.next = (math.floor(t / self.interval + 1e-9) + 1) * self.interval
        return True


class LazyState(dict):
    """The solver's state by name, read from the device when first asked for (most diagnostics rows need none)."""

    def __init__(self, solver):
        super().__init__()
        self.solver = solver

    def __missing__(self, name):
        self.update(self.solver.arrays())
        return self[name]


class Run:
    """One run in its folder: the step loop with diagnostics, probes, frames and snapshots.

    Every snapshot holds the full solver state (rates included), so a run continues from any of them bit for bit
    on the same machine and settings. SIGINT and SIGTERM stop it after the current step with a snapshot.
    """

    def __init__(self, cfg, scene, folder: Path, echo=print, resume_from: Path | None = None):
        self.cfg, self.scene, self.folder, self.echo = cfg, scene, folder, echo
        self.solver = Solver(cfg, self.scene)
        self.resumed = resume_from is not None
        self.frames, self.snaps = _Schedule(cfg.output.frame_interval), _Schedule(cfg.output.snapshot_interval)
        self.gauge_rows = _Schedule(cfg.probes.pressure_interval if sampled(cfg) else None)
        self.frame_count = self.snap_count = 0
        if resume_from is not None:
            self._restore(resume_from)
        else:
            output.write_text(folder / "config.yaml", config_mod.dump(cfg))
        for line in describe(cfg, self.scene, self.solver):
            echo(line)
        echo(
            f"run folder: {folder}"
            + (f" (resumed from {resume_from.name}, t = {self.solver.t:.6g})" if self.resumed else "")
        )
        self.renderer = None
        if cfg.output.frame_interval is not None:
            self.renderer = renderer_for(cfg, self.scene)
        self.diag = output.CsvLog(folder / "diagnostics.csv", append=self.resumed)
        self.monitor = Monitor(cfg, self.solver, folder / "diagnostics.csv" if self.resumed else None)
        self.probes = make_probes(cfg, self.solver, folder, resume=self.resumed)
        self.signal = None

    # ------------------------------------------------------------ state
    def _checkpoint(self, name: str) -> Path:
        path = self.folder / "snapshots" / name
        state = self.solver.checkpoint()
        state["p"] = self.solver.eos.pressure(state["rho"])
        output.write_snapshot(
            path,
            {
                **state,
                "frame_count": self.frame_count,
                "snap_count": self.snap_count,
                "next_frame": self.frames.next,
                "next_snapshot": self.snaps.next,
                "next_gauge_row": self.gauge_rows.next,
            },
        )
        if self.cfg.output.vtk:
            output.write_vtu(path.with_suffix(".vtu"), state)
        return path

    def _restore(self, path: Path) -> None:
        data = output.read_snapshot(path)
        for log in self.folder.glob("*.csv"):  # rows written after the snapshot are written again from it
            output.trim_csv(log, float(data["t"]))
        self.solver.restore(data)
        self.frame_count, self.snap_count = int(data["frame_count"]), int(data["snap_count"])
        self.frames.next, self.snaps.next = float(data["next_frame"]), float(data["next_snapshot"])
        self.gauge_rows.next = float(data.get("next_gauge_row", 0.0))

    # ------------------------------------------------------------ loop
    def _on_signal(self, signum, frame):
        self.signal = signum

    def loop(self, max_steps: int | None = None) -> str:
        """Step to time.end; 'done', 'failed' (self.error says why) or 'interrupted' (signal or max_steps).

        The steps run in batches that end on a diagnostics row or an output time, with nothing read back inside
        a batch: the clock (t, dt) is read once a batch, the state only for an output."""
        cfg, solver = self.cfg, self.solver
        handlers = {sig: signal.signal(sig, self._on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
        self.wall0 = time.perf_counter()
        clock = solver.clock()
        self.steps0 = clock.steps
        last_progress, every = self.wall0, cfg.output.diagnostics_every
        since = None  # (wall, t) after the first batch, which pays for compiling the output kernels: the ETA's base
        self.error, self.write_fault = None, None
        first, t_stop = True, None
        try:
            while True:
                t = t_stop if clock.reached else clock.t  # a landing is on t_stop exactly, whatever the precision
                at_end = t >= cfg.time.end - 1e-12
                logged_before = first and self.resumed  # the interrupted run wrote this row already
                state = LazyState(solver)  # one read of the state at most, shared by the probes and a frame
                if not logged_before and (clock.steps % every == 0 or at_end):
                    self._diagnose(state)
                    if self.error:
                        return "failed"
                first = False
                self._outputs(t, state)
                if at_end:
                    return "done"
                taken = clock.steps - self.steps0
                if self.signal is not None or (max_steps is not None and taken >= max_steps):
                    return "interrupted"
                stop = min(self.frames.upcoming(), self.snaps.upcoming(), self.gauge_rows.upcoming(), cfg.time.end)
                if stop != t_stop:
                    solver.stop_at(stop)
                    t_stop = stop
                batch = every - clock.steps % every
                if max_steps is not None:
                    batch = min(batch, max_steps - taken)
                if stop - clock.t < batch * clock.dt:  # dt changes slowly: the steps that reach the stop
                    batch = max(1, math.ceil((stop - clock.t) / clock.dt))
                for _ in range(batch):
                    solver.step()
                clock = solver.clock()
                now = time.perf_counter()
                if now - last_progress >= cfg.output.progress_interval:
                    last_progress = now
                    self.echo(
                        _progress(
                            clock, cfg, len(self.scene.pos), now - self.wall0, clock.steps - self.steps0, since, now
                        )
                    )
                if since is None:
                    since = (now, clock.t)
        except OSError as err:  # a full disk, say: stop after this step, as an interrupt does
            self.write_fault = err
            return "failed"
        finally:
            for sig, handler in handlers.items():
                signal.signal(sig, handler)
            self._close_outputs()

    def _close_outputs(self) -> None:
        """Flush diagnostics.csv and the frames still being written, and close the frames' window; a write fault
        is kept for ``finish``."""
        try:
            self.diag.close()
            if self.renderer is not None:
                self.renderer.close()
        except OSError as err:
            self.write_fault = self.write_fault or err

    def _diagnose(self, state) -> None:
        solver = self.solver
        row = solver.diagnostics()
        self.diag.write(row)
        self.error = self.monitor.check(row)
        if self.error:
            return
        solver.keep_good()
        for probe in self.probes:
            probe.record(row["t"], row, state)

    def _outputs(self, t: float, state) -> None:
        solver, cfg = self.solver, self.cfg
        if self.renderer is not None and self.frames.due(t):
            values, unit, vrange, cmap = color_values(cfg, solver, state, cfg.output.color_by, cfg.output.color_range)
            if self.frame_count == 0:
                write_legend(self.folder / "frames", cfg.output.color_by, unit, vrange, self.renderer.backend, cmap)
            self.renderer.render(
                solver.p.pos,
                solver.p.kind,
                values,
                vrange,
                self.folder / "frames" / f"frame_{self.frame_count:05d}.png",
                cfg.output.color_by,
                unit,
                t,
                cmap,
            )
            self.frame_count += 1
        if self.gauge_rows.due(t):  # gauges at a rate of their own (probes.pressure_interval)
            for probe in self.probes:
                if getattr(probe, "interval", None) is not None:
                    probe.sample(t)
        if self.snaps.due(t):
            self.snap_count += 1
            self._checkpoint(f"snap_{self.snap_count - 1:05d}.npz")

    # ------------------------------------------------------------ end
    def _stop_on_write_fault(self, clock):
        """A write that failed (ENOSPC or any OSError): the state of this step saved if it can be, else the latest
        snapshot a resume starts from named; one SimulationError that says what failed and how to go on."""
        err = self.write_fault
        what = f"writing {err.filename}" if err.filename else "writing the run's output"
        try:
            kept = f"state saved in {self._checkpoint('interrupted.npz')}"
        except OSError:
            latest = latest_snapshot(self.folder)
            kept = f"the state could not be saved; a resume starts from {latest}" if latest else "no snapshot"
        error = f"{what} failed: {err.strerror or err}"
        metrics = {"case": self.cfg.name, "status": "failed", "error": error, "steps": clock.steps, "t_end": clock.t}
        try:
            output.write_metrics(self.folder / "metrics.json", metrics)
        except OSError:
            pass
        raise SimulationError(
            f"{error}; run stopped at t = {clock.t:.6g} (step {clock.steps}); {kept}; "
            f"diagnostics kept in {self.folder / 'diagnostics.csv'} up to the last row written. Free space, then "
            f"continue with: taichi-sph run --resume {self.folder}"
        )

    def finish(self, status: str) -> RunResult:
        cfg, solver = self.cfg, self.solver
        wall = time.perf_counter() - self.wall0
        clock = solver.clock()
        steps = clock.steps - self.steps0
        if self.write_fault is not None:
            return self._stop_on_write_fault(clock)
        if status == "failed":
            state = solver.last_good()
            if state is not None:
                output.write_snapshot(
                    self.folder / "snapshots" / "last_good.npz", {**state, "p": solver.eos.pressure(state["rho"])}
                )
        else:
            saved = self._checkpoint("final.npz" if status == "done" else "interrupted.npz")
        metrics = {
            "case": cfg.name,
            "viscous_model": cfg.viscosity.model,
            "dim": cfg.dim,
            "dx": cfg.dx,
            "h": cfg.h,
            "particles": len(self.scene.pos),
            "fluid_particles": self.scene.n_fluid,
            "steps": clock.steps,
            "t_end": clock.t,
            "wall_s": wall,
            "particle_steps_per_s": len(self.scene.pos) * steps / max(wall, 1e-9),
            "frames": self.frame_count,
            "status": {"done": "ok"}.get(status, status),
        }
        eff = solver.physics.effective
        if eff is not None:
            metrics.update(nu=eff.nu, mu=eff.mu, lambda_=eff.lam, kappa=eff.kappa, Re=reynolds(cfg, eff))
        metrics.update(self.monitor.finish())
        for probe in self.probes:
            metrics.update(probe.finish())
        if self.error:
            metrics["error"] = self.error
        output.write_metrics(self.folder / "metrics.json", metrics)
        if status == "failed":
            raise SimulationError(
                f"{self.error}; run stopped at step {clock.steps}. Last good state: "
                f"{self.folder / 'snapshots' / 'last_good.npz'}; diagnostics kept in "
                f"{self.folder / 'diagnostics.csv'}"
            )
        if status == "interrupted":
            self.echo(
                f"stopped at t = {clock.t:.6g} (step {clock.steps}); state saved in {saved}. "
                f"Continue with: taichi-sph run --resume {self.folder}"
            )
        else:
            self.echo(
                f"done: {steps} steps, {wall:.1f} s wall, {metrics['particle_steps_per_s']:.3g} "
                f"particle-steps/s, {self.frame_count} frames in {self.folder / 'frames'}"
            )
        return RunResult(folder=self.folder, metrics=metrics)


def run(cfg, out_dir, overwrite: bool = False, echo=print, max_steps: int | None = None) -> RunResult:
    """Run a case into a new run folder (never an existing one, unless overwrite)."""
    init_taichi(cfg)  # a backend, memory or disk that cannot take the case stops it before the folder exists
    scene = build(cfg)
    output.check_space(Path(out_dir), _output_bytes(cfg, len(scene.pos)))
    folder = output.unique_folder(Path(out_dir), overwrite)
    job = Run(cfg, scene, folder, echo)
    return job.finish(job.loop(max_steps))


def _output_bytes(cfg, n: int) -> float:
    """A generous estimate of what a run of n particles writes: snapshots of ~100 bytes a particle per dimension,
    200 kB frames."""
    end = cfg.time.end
    snaps = 2 + (end / cfg.output.snapshot_interval if cfg.output.snapshot_interval else 0)
    frames = 1 + end / cfg.output.frame_interval if cfg.output.frame_interval else 0
    return snaps * 2 * n * 50 * cfg.dim + frames * 2e5


def latest_snapshot(folder: Path, echo=None) -> Path | None:
    """The readable snapshot of a run folder with the most steps: the one a resume starts from."""
    latest = None
    for path in sorted(folder.glob("snapshots/*.npz")):
        data = output.read_snapshot(path)
        if data is None:
            if echo is not None:
                echo(f"[taichi-sph] {path} cannot be read (truncated or corrupt): skipped")
        elif "acc" in data and "steps" in data and (latest is None or int(data["steps"]) > latest[0]):
            latest = (int(data["steps"]), path)
    return None if latest is None else latest[1]


def resume(folder: Path, overrides=(), echo=print, max_steps: int | None = None) -> RunResult:
    """Continue a run from its latest snapshot, writing on into the same folder."""
    folder = Path(folder)
    if not (folder / "config.yaml").is_file():
        raise config_mod.ConfigError(f"--resume {folder}: not a run folder (no config.yaml)")
    cfg = case.load(folder / "config.yaml", list(overrides))
    latest = latest_snapshot(folder, echo)
    if latest is None:
        raise config_mod.ConfigError(f"--resume {folder}: no readable snapshot to continue from")
    init_taichi(cfg)
    job = Run(cfg, build(cfg), folder, echo, resume_from=latest)
    return job.finish(job.loop(max_steps))


def _progress(clock, cfg, n_total: int, wall: float, steps: int, since, now: float) -> str:
    """The progress line; the ETA extrapolates the pace since ``since`` = (wall, t) after the first batch."""
    rate = n_total * steps / wall
    eta = ""
    if since is not None and clock.t > since[1]:
        eta = f"  ETA {(now - since[0]) * (cfg.time.end - clock.t) / (clock.t - since[1]):.0f} s"
    return (
        f"t = {clock.t:.4g}/{cfg.time.end:g} s  step {clock.steps}  dt = {clock.dt:.3g} ({clock.dt_limit})  "
        f"{rate:.3g} particle-steps/s{eta}"
    )
