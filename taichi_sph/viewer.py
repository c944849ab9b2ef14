"""``taichi-sph view CASE``: the case running live in a GGUI window.

Keys: space pause/resume, n (or right arrow) one step while paused, r reset, c next colouring
(speed, pressure, density, vorticity), m next viscous model (restart at the same shear viscosity and form, with
the bulk term where the model takes it), s screenshot,
q or Escape quit. The panel shows t, dt and its limit, particle-steps/s and the energy.
"""

import time
from dataclasses import replace
from pathlib import Path

import taichi as ti

from . import ggui
from .runner import init_taichi
from .visuals import color_fields, color_values, renderer_for
from .scene import build
from .solver import Solver
from .viscosity import ADDONS, REGISTRY, context

BATCH = 10  # steps between reads of the clock


def viscosity_at(cfg, model: str, nu: float):
    """The viscosity section of the case ``cfg`` for ``model`` at shear viscosity nu, with the case's form (dynamic
    or kinematic) where the model has one and the case's addons that complete the model."""
    params = REGISTRY[model].at_nu(nu, context(cfg))
    form = getattr(cfg.viscosity.params, "form", None)
    if form is not None and hasattr(params, "form"):
        params = replace(params, form=form)
    kept = {key: getattr(cfg.viscosity, key) if ADDONS[key].COMPLETES == model else None for key in ADDONS}
    return replace(cfg.viscosity, model=model, params=params, **kept)


class Viewer:
    def __init__(self, cfg, shots: Path, echo=print, budget_s: float = 0.03):
        self.cfg, self.shots, self.echo, self.budget_s = cfg, Path(shots), echo, budget_s
        self.case = cfg  # as loaded: a model switch takes its form and addons from it
        init_taichi(cfg)
        self.shown = ggui.Window(f"taichi-sph: {cfg.name}", cfg.output.image_size, keep_layout=True, vsync=False)
        self.window = self.shown.window
        self.gui = self.window.get_gui()
        self.field = cfg.output.color_by
        self.paused, self.shot_count, self.rate = False, 0, 0.0
        self.colour_unit, self.colour_range = "", (0.0, 1.0)  # of the frame drawn last, for the panel
        self._start(cfg)

    def _start(self, cfg) -> None:
        self.cfg = cfg
        self.scene = build(cfg)
        self.solver = Solver(cfg, self.scene)
        self.initial = self.solver.checkpoint()
        self.renderer = renderer_for(cfg, self.scene, window=self.window)
        self.diag = self.solver.diagnostics()

    # ------------------------------------------------------------ keys
    def _key(self, key) -> bool:
        """Act on one key; False to quit."""
        if key in (ti.ui.ESCAPE, "q"):
            return False
        if key == ti.ui.SPACE:
            self.paused = not self.paused
            self.echo("paused" if self.paused else "running")
        elif key in ("n", ti.ui.RIGHT) and self.paused:
            self._advance(single=True)
        elif key == "r":
            self.solver.restore(self.initial)
            self.diag = self.solver.diagnostics()
            self.echo("reset to t = 0")
        elif key == "c":
            fields = color_fields(self.cfg.dim)
            self.field = fields[(fields.index(self.field) + 1) % len(fields)]
            self.echo(f"colour by {self.field}")
        elif key == "m":
            models = tuple(REGISTRY)
            model = models[(models.index(self.cfg.viscosity.model) + 1) % len(models)]
            eff = self.solver.physics.effective
            nu = eff.nu if eff is not None else 1e-6
            self._start(replace(self.cfg, viscosity=viscosity_at(self.case, model, nu)))
            self.echo(f"viscous model {model} (nu = {nu:.3g} m^2/s), restarted")
        elif key == "s":
            self._screenshot = True
        return True

    def _advance(self, single: bool = False) -> None:
        """Steps for about budget_s of wall time (one with ``single``), in batches of BATCH between clock reads."""
        solver, end = self.solver, self.cfg.time.end
        solver.stop_at(end)
        start, first = time.perf_counter(), self.diag["step"]
        while not solver.row_clock.reached:
            for _ in range(1 if single else BATCH):
                solver.step()
            self.diag = solver.diagnostics()
            if single or time.perf_counter() - start >= self.budget_s:
                break
        if self.diag["step"] > first:
            self.rate = len(self.scene.pos) * (self.diag["step"] - first) / max(time.perf_counter() - start, 1e-9)

    # ------------------------------------------------------------ loop
    def _panel(self) -> None:
        d = self.diag
        energy = d["kinetic"] + d["potential"] + d["internal"]
        with self.gui.sub_window("taichi-sph", 0.0, 0.0, 0.6, 0.3) as w:
            low, high = self.colour_range
            w.text(f"{self.cfg.name}: {self.cfg.viscosity.model}")
            w.text(f"colour: {self.field} ({self.colour_unit}), bar {low:.3g} .. {high:.3g}")
            w.text(f"t = {d['t']:.4f} s   step {d['step']}" + ("   PAUSED" if self.paused else ""))
            w.text(f"dt = {d['dt']:.3g} s ({d['dt_limit']})   {self.rate:.3g} particle-steps/s")
            w.text(f"E_kin + E_pot + E_int = {energy:.5g} J, dissipated {d['dissipated']:.3g} J")
            w.text("space n r c m s q")

    def run(self, max_frames: int | None = None) -> None:
        """Draw and step until the window closes, q or Esc (or max_frames); the window closes with it."""
        try:
            self._loop(max_frames)
        finally:
            self.shown.close()

    def _loop(self, max_frames: int | None) -> None:
        frames = 0
        while self.window.running and (max_frames is None or frames < max_frames):
            self._screenshot = False
            for event in self.window.get_events(ti.ui.PRESS):
                if not self._key(event.key):
                    return
            if not self.paused:
                self._advance()
            state = self.solver.arrays()
            values, self.colour_unit, self.colour_range, cmap = color_values(
                self.cfg,
                self.solver,
                state,
                self.field,
                self.cfg.output.color_range if self.field == self.cfg.output.color_by else None,
            )
            self.renderer.draw(self.solver.p.pos, self.solver.p.kind, values, self.colour_range, cmap)
            self._panel()
            if self._screenshot:
                self.shots.mkdir(parents=True, exist_ok=True)
                path = self.shots / f"screenshot_{self.shot_count:03d}.png"
                self.window.save_image(str(path))
                self.shot_count += 1
                self.echo(f"screenshot {path}")
            self.window.show()
            frames += 1
