"""``taichi-sph view CASE``: the case running live in a GGUI window, the picture on the left and a column on the
right (never over the fluid) with the controls above and the traces below.

Controls: run / pause, step, reset, the colouring; the viscous model, a button per model of the registry (a switch
restarts at the state the run has reached, at the same shear viscosity and form, with the case's bulk term where the
model takes it); a slider per key the case's terms declare live (``LIVE``: the viscosity on a log scale, alpha,
delta, cfl), applied from the next step without a restart (``Solver.tune``).
Traces: kinetic energy, energy dissipated and the drift of the energy budget against time.
Keys: space pause/resume, n (or right arrow) one step while paused, r reset, c next colouring, m next viscous model,
s screenshot, v record on/off, q or Escape quit. A left-button drag over the picture stirs the fluid (2-D: ``stir.py``,
radius and strength on the panel) or turns the camera (3-D).
Record: every frame to <shots>/record_NNN/frame_NNNNN.png, and at the stop record.mp4 (``movie.py``).
``--benchmark N``: N frames with no input, then frames/s, steps/frame and particle-steps/s.
"""

import math
import tempfile
import time
from dataclasses import dataclass, fields, replace
from functools import reduce
from pathlib import Path

import numpy as np
import taichi as ti

from . import clock, diffusion, ggui, movie
from .live import Range
from .runner import init_taichi
from .scene import build
from .probes import make_probes
from .solver import Solver
from .stir import Stirrer
from .traces import Traces
from .viscosity import ADDONS, REGISTRY, context
from .visuals import color_fields, color_values, renderer_for

MAX_BATCH = 200  # the most steps a frame
RECORD_FPS = 20  # the recorded MP4's frames a second
SIDE = 440  # pixels: the column right of the picture
MIN_HEIGHT = 860  # pixels: the window's least height (the column's)
# the column, as shares of the window's height from the top: the controls, then two plots (the energies, the case's
# probes), each under a caption of CAPTION
CONTROLS, CAPTION, PLOT = 0.52, 0.07, 0.16
COLOURS = {"blue": (0.12, 0.35, 0.85), "red": (0.85, 0.2, 0.15), "green": (0.1, 0.6, 0.2), "purple": (0.55, 0.25, 0.7),
           "orange": (0.9, 0.55, 0.0), "black": (0.0, 0.0, 0.0)}  # fmt: skip
TRACES = {"kinetic": "blue", "dissipated": "red", "budget drift": "black"}  # the energies' plot
TILT = 45.0  # degrees: the most the tank tilts either way


def viscosity_at(cfg, model: str, nu: float):
    """The viscosity section of the case ``cfg`` for ``model`` at shear viscosity nu, with the case's form (dynamic
    or kinematic) where the model has one and the case's addons that complete the model."""
    params = REGISTRY[model].at_nu(nu, context(cfg))
    form = getattr(cfg.viscosity.params, "form", None)
    if form is not None and hasattr(params, "form"):
        params = replace(params, form=form)
    kept = {key: getattr(cfg.viscosity, key) if ADDONS[key].COMPLETES == model else None for key in ADDONS}
    return replace(cfg.viscosity, model=model, params=params, **kept)


@dataclass(frozen=True)
class Control:
    """A live key of a case: its YAML name, where it sits in the validated config, its slider's range."""

    label: str
    path: tuple
    range: Range

    def value(self, cfg) -> float:
        return reduce(getattr, self.path, cfg)

    def set(self, cfg, value: float):
        """cfg with this key at value."""

        def put(obj, path):
            return value if not path else replace(obj, **{path[0]: put(getattr(obj, path[0]), path[1:])})

        return put(cfg, self.path)


def _yaml_keys(params) -> dict:
    return {f.name: f.metadata.get("key", f.name) for f in fields(params)}


def controls(cfg) -> list:
    """The live keys of a validated case: those its viscous model and addons declare and it gives, delta where its
    density diffusion reads it, the cfl number where dt is not fixed."""
    out, vis = [], cfg.viscosity
    terms = [("params", REGISTRY[vis.model])] + [(key, ADDONS[key]) for key in ADDONS if getattr(vis, key) is not None]
    for key, module in terms:
        params = getattr(vis, key)
        names = _yaml_keys(params)
        prefix = "viscosity." if key == "params" else f"viscosity.{key}."
        for name, rng in getattr(module, "LIVE", {}).items():
            if getattr(params, name) is not None:
                out.append(Control(prefix + names[name], ("viscosity", key, name), rng))
    term = diffusion.REGISTRY[cfg.density_diffusion.type]
    if term.Model is not None and term.READS_DELTA:
        out.append(Control("density_diffusion.delta", ("density_diffusion", "delta"), diffusion.LIVE["delta"]))
    if cfg.time.dt is None:
        out.append(Control("time.cfl", ("time", "cfl"), clock.LIVE["cfl"]))
    return out


class Viewer:
    def __init__(self, cfg, shots: Path, echo=print, budget_s: float = 0.015):
        self.cfg, self.shots, self.echo, self.budget_s = cfg, Path(shots), echo, budget_s
        self.case = cfg  # as loaded: a model switch takes its form and addons from it, a slider its range
        init_taichi(cfg)
        width, height = cfg.output.image_size
        self.size = (width + SIDE, max(height, MIN_HEIGHT))
        self.column = width / self.size[0]  # where the column starts, as a share of the width
        self.shown = ggui.Window(f"taichi-sph: {cfg.name}", self.size, keep_layout=True, vsync=False)
        self.window = self.shown.window
        self.gui, self.canvas = self.window.get_gui(), self.window.get_canvas()
        self.field = cfg.output.color_by
        self.paused, self.shot_count, self.rate, self.steps_done, self.batch = False, 0, 0.0, 0, 1
        self.colour_unit, self.colour_range = "", (0.0, 1.0)  # of the frame drawn last, for the panel
        self.traces = Traces({name: COLOURS[c] for name, c in TRACES.items()}, self._plot_box(0))
        self.legends = [TRACES, {}]  # of the two plots: series -> colour
        self.folder = tempfile.TemporaryDirectory(prefix="taichi-sph-view-")  # what the probes write
        self.range_scale, self.tilt = 1.0, 0.0  # the colour range's factor; gravity turned by degrees about z
        self.power_before = None  # the dissipation power before a live change, reported at the next row
        self.frame, self.tuned_at = 0, -1  # frames drawn; the last in which a slider moved
        self.recording, self.recorded = None, 0  # the folder frames are recorded into, and how many so far
        self.stirred, self.cursor = 0.0, None  # the work the mouse did; the cursor (2-D) or its canvas point (3-D)
        self.stir_from = (0.0, 0.0)  # the kinetic energy and the work done when a drag began
        self.frame_clock = time.perf_counter()  # the wall time of the last frame's mouse
        self._start(cfg)
        extent = float(np.ptp(self.scene.pos, axis=0).max())
        self.stir_radius, self.stir_strength = 0.08 * extent, 50.0
        self.stir_radii = (2.0 * cfg.dx, 0.5 * extent)
        self.initial = self.solver.checkpoint()

    def _start(self, cfg, state=None) -> None:
        """A solver for cfg, from the case's initial state or from ``state`` (a checkpoint)."""
        self.cfg = cfg
        self.scene = build(cfg)
        self.solver = Solver(cfg, self.scene)
        if state is not None:
            self.solver.restore(state)
        self.renderer = renderer_for(cfg, self.scene, window=self.window, canvas=self.size)
        self.stirrer = Stirrer(self.solver.p)
        self.probes, self.probe_traces = make_probes(cfg, self.solver, Path(self.folder.name)), None
        self.sliders = [(c, *c.range.around(c.value(self.case) if _has(c, self.case) else c.value(cfg))) for c in
                        controls(cfg)]  # fmt: skip
        self.diag = self.solver.diagnostics()
        self.budget0 = self.diag["budget"] if state is None else self.budget0

    def _plot_box(self, k: int):
        """The canvas box (x0, y0, x1, y1; y up) of plot k (0: the energies, 1: the probes)."""
        pad = 0.04 * (1.0 - self.column)
        top = CONTROLS + CAPTION + k * (CAPTION + PLOT)
        return self.column + pad, 1.0 - top - PLOT + 0.01, 1.0 - pad, 1.0 - top - 0.01

    # ------------------------------------------------------------ actions
    def _key(self, key) -> bool:
        """Act on one key; False to quit."""
        if key in (ti.ui.ESCAPE, "q"):
            return False
        if key == ti.ui.SPACE:
            self._pause(not self.paused)
        elif key in ("n", ti.ui.RIGHT) and self.paused:
            self._advance(single=True)
        elif key == "r":
            self._reset()
        elif key == "c":
            self._next_colouring()
        elif key == "m":
            models = tuple(REGISTRY)
            self._switch(models[(models.index(self.cfg.viscosity.model) + 1) % len(models)])
        elif key == "s":
            self._screenshot = True
        elif key == "v":
            self._record(self.recording is None)
        return True

    def _pause(self, paused: bool) -> None:
        self.paused = paused
        self.echo("paused" if paused else "running")

    def _reset(self) -> None:
        """The case's initial state, under the keys as they are now; the traces start again."""
        self.solver.restore(self.initial)
        self.diag = self.solver.diagnostics()
        self.budget0, self.stirred = self.diag["budget"], 0.0
        self.traces.clear()
        self.probes, self.probe_traces = make_probes(self.cfg, self.solver, Path(self.folder.name)), None
        self.echo("reset to t = 0")

    def _record(self, on: bool) -> None:
        """Start writing every frame to a new folder of ``shots`` (record_NNN/frame_NNNNN.png), or stop and make
        its MP4 (``movie.py``)."""
        if on:
            k = 0
            while (self.shots / f"record_{k:03d}").exists():
                k += 1
            self.recording, self.recorded = self.shots / f"record_{k:03d}", 0
            self.recording.mkdir(parents=True)
            self.echo(f"recording into {self.recording}")
            return
        folder, self.recording = self.recording, None
        self.echo(f"{self.recorded} frames in {folder}")
        if self.recorded:
            self.echo(movie.encode(folder, folder / "record.mp4", fps=RECORD_FPS))

    def _next_colouring(self) -> None:
        names = color_fields(self.cfg.dim)
        self.field = names[(names.index(self.field) + 1) % len(names)]
        self.echo(f"colour by {self.field}")

    def _switch(self, model: str) -> None:
        """The run goes on from its state with another viscous model (a new solver: a compile)."""
        eff = self.solver.physics.effective
        nu = eff.nu if eff is not None else 1e-6
        state = self.solver.checkpoint()
        self._start(replace(self.cfg, viscosity=viscosity_at(self.case, model, nu)), state)
        self.echo(f"viscous model {model} (nu = {nu:.3g} m^2/s), going on from t = {self.diag['t']:.4g} s")

    def _tune(self, control: Control, value: float) -> None:
        """A live key at a new value, from the next step."""
        self._apply(control.set(self.cfg, value))
        self.echo(f"{control.label} = {value:.4g} from step {self.diag['step']}")

    def _tilt(self, degrees: float) -> None:
        """Gravity turned about z by ``degrees`` from the case's (the tank tilted the other way)."""
        self.tilt = degrees
        c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
        g = list(map(float, self.case.gravity))
        g[0], g[1] = c * g[0] - s * g[1], s * g[0] + c * g[1]
        self._apply(replace(self.cfg, gravity=g))
        self.echo(f"gravity {', '.join(f'{v:.3g}' for v in g)} m/s^2 (tilt {degrees:.1f} degrees)")

    def _apply(self, cfg) -> None:
        """cfg from the next step: on the running solver (``Solver.tune``), or a new one at the same state where the
        change needs it. A change of the energy's definition (gravity's potential) is not drift: the budget's
        trace starts again from the new value."""
        if self.power_before is None:
            self.power_before = self.diag["dissipation_power"]
        self.tuned_at = self.frame
        budget = self.diag["budget"]
        try:
            self.solver.tune(cfg)
            self.cfg = cfg
            self.diag = self.solver.diagnostics()
        except ValueError:
            self._start(cfg, self.solver.checkpoint())
        self.budget0 += self.diag["budget"] - budget

    def _advance(self, single: bool = False) -> None:
        """One batch of steps (one step with ``single``), as many as take about budget_s of wall time: the batch
        follows the last one's time a step."""
        solver = self.solver
        solver.stop_at(self.cfg.time.end)
        if solver.row_clock.reached:
            return
        start, first = time.perf_counter(), self.diag["step"]
        for _ in range(1 if single else self.batch):
            solver.step()
        self.diag = solver.diagnostics()
        seconds = time.perf_counter() - start
        if not single:
            self.batch = min(MAX_BATCH, max(1, round(self.batch * self.budget_s / max(seconds, 1e-9))))
        done = self.diag["step"] - first
        if done > 0:
            self.rate = len(self.scene.pos) * done / max(seconds, 1e-9)
            self.steps_done += done
            self._trace()
            if self.power_before is not None and self.frame > self.tuned_at:  # the first row after a slider is let go
                self.echo(f"dissipation power {self.power_before:.4g} -> {self.diag['dissipation_power']:.4g} W")
                self.power_before = None

    def _trace(self) -> None:
        d = self.diag
        self.traces.add(
            d["t"], {"kinetic": d["kinetic"], "dissipated": d["dissipated"], "budget drift": d["budget"] - self.budget0}
        )

    # ------------------------------------------------------------ the column
    def _controls(self) -> None:
        d, width = self.diag, 1.0 - self.column
        with self.gui.sub_window("controls", self.column, 0.0, width, CONTROLS) as w:
            paused = "  PAUSED" if self.paused else ""
            w.text(
                f"{self.cfg.name}: t = {d['t']:.4f} s, step {d['step']}, dt = {d['dt']:.3g} s ({d['dt_limit']}){paused}"
            )
            energy = d["kinetic"] + d["potential"] + d["internal"]
            w.text(f"{self.rate:.3g} particle-steps/s, E_kin + E_pot + E_int = {energy:.5g} J")
            if w.button("pause" if not self.paused else "run"):
                self._pause(not self.paused)
            if w.button("step") and self.paused:
                self._advance(single=True)
            if w.button("reset"):
                self._reset()
            if w.button("stop recording (PNG + MP4)" if self.recording else "record"):
                self._record(self.recording is None)
            low, high = self.colour_range
            if w.button(f"colour: {self.field} ({self.colour_unit}) {low:.3g} .. {high:.3g}"):
                self._next_colouring()
            w.text("viscous model (a switch goes on from this state):")
            for model in REGISTRY:
                if w.button(("> " if model == self.cfg.viscosity.model else "  ") + model):
                    if model != self.cfg.viscosity.model:
                        self._switch(model)
            for control, low, high in self.sliders:
                self._slider(w, control, low, high)
            if self.solver.physics.has("gravity"):
                tilt = w.slider_float("tilt (degrees)", self.tilt, -TILT, TILT)
                if _moved(tilt, self.tilt, 2.0 * TILT):
                    self._tilt(tilt)
            if self.cfg.dim == 2:
                w.text(f"drag over the fluid to stir it ({self.stirred:.3g} J put in so far):")
                w.text(f"radius {self.stir_radius:.3g} m, strength {self.stir_strength:.3g} 1/s")
                self.stir_radius = _log_slider(w, "log10 radius", self.stir_radius, *self.stir_radii)
                self.stir_strength = _log_slider(w, "log10 strength", self.stir_strength, 1.0, 1e3)
            else:
                w.text("drag to turn the camera")
            self.range_scale = _log_slider(w, "log10 colour range x", self.range_scale, 0.1, 10.0)

    def _slider(self, w, control: Control, low: float, high: float) -> None:
        value = control.value(self.cfg)
        if control.range.log:
            w.text(f"{control.label} = {value:.4g}")
            new = _log_slider(w, f"log10 {control.label.rsplit('.', 1)[-1]}", value, low, high)
            if new != value:
                self._tune(control, new)
        else:
            new = w.slider_float(control.label.rsplit(".", 1)[-1], value, low, high)
            if _moved(new, value, high - low):
                self._tune(control, new)

    def _captions(self) -> None:
        """The plots' captions (ranges, legend) and the colour bar's (field, unit, range) beside it."""
        plots = [("energies", self.traces, "J")]
        if self.probe_traces is not None:
            plots.append(("probes", self.probe_traces, ""))
        for k, (name, traces, unit) in enumerate(plots):
            legend = self.legends[k]
            top = CONTROLS + k * (CAPTION + PLOT)
            with self.gui.sub_window(name, self.column, top, 1.0 - self.column, CAPTION) as w:
                spans = traces.ranges()
                if spans is None:
                    w.text("no steps yet")
                else:
                    (t0, t1), (low, high) = spans
                    w.text(f"{low:.3g} .. {high:.3g} {unit} against t = {t0:.3g} .. {t1:.3g} s")
                w.text(", ".join(f"{series} ({colour})" for series, colour in legend.items()))
        width, height = self.cfg.output.image_size
        strip = self.renderer.strip
        low, high = self.colour_range
        with self.gui.sub_window("colour bar", 0.0, (height - strip) / self.size[1], 0.34 * width / self.size[0],
                                 strip / self.size[1]) as w:  # fmt: skip
            w.text(f"{self.field} ({self.colour_unit}): {low:.3g} .. {high:.3g}")

    # ------------------------------------------------------------ loop
    def run(self, max_frames: int | None = None) -> None:
        """Draw and step until the window closes, q or Esc (or max_frames); the window closes with it."""
        try:
            self._loop(max_frames)
        finally:
            if self.recording is not None:
                self._record(False)
            self.shown.close()
            self.folder.cleanup()  # the probes' CSVs (their metrics are a run's, not the viewer's)

    def benchmark(self, frames: int) -> dict:
        """``frames`` frames with no input: frames/s, steps/frame and particle-steps/s (printed and returned)."""
        start, steps = time.perf_counter(), self.steps_done
        self.run(max_frames=frames)
        wall = time.perf_counter() - start
        steps = self.steps_done - steps
        figures = {
            "frames": frames,
            "frames_per_s": frames / wall,
            "steps_per_frame": steps / frames,
            "particle_steps_per_s": len(self.scene.pos) * steps / wall,
        }
        self.echo(
            f"{frames} frames in {wall:.2f} s: {figures['frames_per_s']:.1f} frames/s, "
            f"{figures['steps_per_frame']:.1f} steps/frame, {figures['particle_steps_per_s']:.3g} particle-steps/s "
            f"({len(self.scene.pos)} particles)"
        )
        return figures

    def _loop(self, max_frames: int | None) -> None:
        frames = 0
        while self.window.running and (max_frames is None or frames < max_frames):
            self._screenshot = False
            for event in self.window.get_events(ti.ui.PRESS):
                if not self._key(event.key):
                    return
            t = self.diag["t"]
            if not self.paused:
                self._advance()
            self._mouse(self.diag["t"] - t)
            state = self.solver.arrays()
            if self.diag["t"] > t:
                self._probe(state)
            self._draw(state)
            if self.recording is not None:
                self.window.save_image(str(self.recording / f"frame_{self.recorded:05d}.png"))
                self.recorded += 1
            if self._screenshot:
                self.shots.mkdir(parents=True, exist_ok=True)
                path = self.shots / f"screenshot_{self.shot_count:03d}.png"
                self.window.save_image(str(path))
                self.shot_count += 1
                self.echo(f"screenshot {path}")
            self.window.show()
            frames += 1
            self.frame += 1

    def _mouse(self, dt: float) -> None:
        """A left-button drag over the picture: in 2-D it stirs the fluid over the frame's simulated time dt (paused:
        over the frame's wall time, the hand's own pace), the cursor's velocity capped at the design speed 0.1 c0; in
        3-D it turns the camera."""
        now = time.perf_counter()
        wall, self.frame_clock = now - self.frame_clock, now
        x, y = self.window.get_cursor_pos()
        if not self.window.is_pressed(ti.ui.LMB) or x >= self.column:
            if self.cursor is not None and self.cfg.dim == 2:
                kinetic, work = self.stir_from
                self.echo(f"stirred: {self.stirred - work:.4g} J put in, kinetic energy {kinetic:.4g} -> "
                          f"{self.diag['kinetic']:.4g} J")  # fmt: skip
            self.cursor = None
            return
        if self.cfg.dim == 3:
            if self.cursor is not None:
                self.renderer.orbit(-np.pi * (x - self.cursor[0]), np.pi * (y - self.cursor[1]))
            self.cursor = np.array([x, y])
            return
        here = self.renderer.to_world((x, y))
        if self.paused:
            dt = wall
        if self.cursor is None:
            self.stir_from = (self.diag["kinetic"], self.stirred)
        elif dt > 0.0:
            u = (here - self.cursor) / dt
            top = 0.1 * self.cfg.fluid.c0
            u *= min(1.0, top / max(float(np.linalg.norm(u)), 1e-30))
            self.stirrer.work[None] = 0.0
            self.stirrer.stir(here.astype(np.float64), u.astype(np.float64), self.stir_radius, self.stir_strength, dt)
            self.stirred += float(self.stirrer.work[None])
            if self.paused:
                self.diag = self.solver.diagnostics()  # the energies the stir left
        self.cursor = here

    def _probe(self, state) -> None:
        """The case's probes at this row (gauges sampled too), their latest values on the probe plot."""
        latest = {}
        for probe in self.probes:
            probe.record(self.diag["t"], self.diag, state)
            if getattr(probe, "interval", None) is not None:
                probe.sample(self.diag["t"])
            latest.update(probe.live() if hasattr(probe, "live") else {})
        if latest and self.probe_traces is None:
            self.legends[1] = {name: tuple(COLOURS)[k % (len(COLOURS) - 1)] for k, name in enumerate(latest)}
            self.probe_traces = Traces({name: COLOURS[c] for name, c in self.legends[1].items()}, self._plot_box(1))
        if self.probe_traces is not None:
            self.probe_traces.add(self.diag["t"], latest)

    def _draw(self, state) -> None:
        own_range = self.cfg.output.color_range if self.field == self.cfg.output.color_by else None
        values, self.colour_unit, colour_range, cmap = color_values(self.cfg, self.solver, state, self.field, own_range)
        self.colour_range = _scaled(colour_range, self.range_scale)
        self.renderer.draw(self.solver.p.pos, self.solver.p.kind, values, self.colour_range, cmap)
        self.traces.draw(self.canvas)
        if self.probe_traces is not None:
            self.probe_traces.draw(self.canvas)
        self._controls()
        self._captions()


def _has(control: Control, cfg) -> bool:
    """Whether the case as loaded has the key (a model switched to later may have keys it has not)."""
    try:
        return control.value(cfg) is not None
    except AttributeError:
        return False


def _scaled(value_range, factor: float):
    """A colour range widened (factor > 1) or narrowed: about its middle, or from 0 where it starts there."""
    low, high = value_range
    if low == 0.0:
        return 0.0, high * factor
    middle, half = 0.5 * (low + high), 0.5 * (high - low) * factor
    return middle - half, middle + half


def _log_slider(w, label: str, value: float, low: float, high: float) -> float:
    """A slider on a log scale; the value it is left at."""
    shown = math.log10(value)
    new = w.slider_float(label, shown, math.log10(low), math.log10(high))
    return 10.0**new if _moved(new, shown, math.log10(high / low)) else value


def _moved(new: float, old: float, span: float) -> bool:
    """Whether a slider moved (it hands back its value in f32)."""
    return abs(new - old) > 1e-6 * span
