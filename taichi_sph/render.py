"""Offscreen PNG frames: Taichi GGUI (``ti.ui.Window(show_window=False)``), or Taichi's CPU ``ti.GUI`` where no
Vulkan driver exists. Particles are coloured by one field over a fixed range (viridis), walls grey; a colour bar
runs along the bottom edge, and the range is stated in ``frames/legend.json``. 3-D scenes are drawn in an oblique
projection (x to the right, y up, z receding at 30 degrees).
"""
import json
from pathlib import Path

import numpy as np
import taichi as ti

from .particles import WALL

# viridis at 0, 1/4, 1/2, 3/4, 1 (matplotlib's table)
_VIRIDIS = ((0.267, 0.005, 0.329), (0.230, 0.322, 0.546), (0.128, 0.567, 0.551), (0.369, 0.789, 0.383),
            (0.993, 0.906, 0.144))
_BAR = 64  # colour-bar swatches
_OBLIQUE = 0.5 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])


@ti.func
def viridis(s):
    s = ti.min(ti.max(s, 0.0), 1.0) * 4.0
    k = ti.min(ti.cast(ti.floor(s), ti.i32), 3)
    f = s - k
    c = ti.Vector([0.0, 0.0, 0.0])
    for m in ti.static(range(4)):
        if k == m:
            c = (1.0 - f) * ti.Vector(_VIRIDIS[m]) + f * ti.Vector(_VIRIDIS[m + 1])
    return c


@ti.data_oriented
class FrameRenderer:
    def __init__(self, n_particles: int, dim: int, lo, hi, dx: float, size, renderer: str = "auto", window=None):
        """Offscreen frames, or drawing into ``window`` (a shown ti.ui.Window) for the interactive viewer."""
        self.size = tuple(int(s) for s in size)
        self.dim = dim
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        corners = self._project(np.array(np.meshgrid(*zip(lo, hi))).reshape(dim, -1).T)
        self.view_lo, view_hi = corners.min(axis=0), corners.max(axis=0)
        width, height = self.size
        self.scale = 0.96 * min(width / (view_hi[0] - self.view_lo[0]), height / (view_hi[1] - self.view_lo[1]))
        self.offset = 0.5 * (np.array([width, height]) - self.scale * (view_hi - self.view_lo))
        self.radius_px = max(1.0, 0.5 * dx * self.scale)
        total = n_particles + _BAR
        self.xy = ti.Vector.field(2, ti.f32, total)
        self.rgb = ti.Vector.field(3, ti.f32, total)
        self.window, self.backend = window, "gui"
        if window is not None:
            self.canvas, self.backend = window.get_canvas(), "ggui"
        elif renderer in ("auto", "ggui"):
            try:
                self.window = ti.ui.Window("taichi-sph", self.size, show_window=False)
                self.canvas = self.window.get_canvas()
                self.backend = "ggui"
            except RuntimeError as err:
                if renderer == "ggui":
                    raise
                print(f"[taichi-sph] no Vulkan for GGUI ({err}); frames use Taichi's CPU ti.GUI renderer")

    def _project(self, x: np.ndarray) -> np.ndarray:
        if self.dim == 2:
            return x[:, :2]
        return x[:, :2] + x[:, 2:3] * _OBLIQUE

    @ti.kernel
    def _fill(self, pos: ti.template(), kind: ti.template(), value: ti.types.ndarray(), lo: float, hi: float,
              scale: float, ox: float, oy: float, vx: float, vy: float, w: float, hgt: float):
        n = pos.shape[0]
        for i in self.xy:
            if i < n:
                x = pos[i]
                px = ti.cast(x[0], ti.f32)
                py = ti.cast(x[1], ti.f32)
                if ti.static(self.dim == 3):
                    px += ti.cast(x[2], ti.f32) * _OBLIQUE[0]
                    py += ti.cast(x[2], ti.f32) * _OBLIQUE[1]
                self.xy[i] = ti.Vector([(ox + scale * (px - vx)) / w, (oy + scale * (py - vy)) / hgt])
                self.rgb[i] = ti.Vector([0.6, 0.6, 0.6])
                if kind[i] != WALL:
                    self.rgb[i] = viridis((value[i] - lo) / (hi - lo))
            else:  # colour bar along the bottom edge
                s = (i - n + 0.5) / _BAR
                self.xy[i] = ti.Vector([0.1 + 0.8 * s, 0.012])
                self.rgb[i] = viridis(s)

    def draw(self, pos, kind, value: np.ndarray, value_range) -> None:
        """Colour the particles; on GGUI, draw them on the canvas."""
        lo, hi = map(float, value_range)
        self._fill(pos, kind, value.astype(np.float32), lo, hi if hi > lo else lo + 1.0, self.scale,
                   *self.offset, *self.view_lo, *self.size)
        if self.backend == "ggui":
            self.canvas.set_background_color((1.0, 1.0, 1.0))
            self.canvas.circles(self.xy, radius=self.radius_px / self.size[1], per_vertex_color=self.rgb)

    def render(self, pos, kind, value: np.ndarray, value_range, path: Path) -> None:
        self.draw(pos, kind, value, value_range)
        path.parent.mkdir(parents=True, exist_ok=True)
        if self.backend == "ggui":
            self.window.save_image(str(path))
        else:
            gui = ti.GUI("taichi-sph", res=self.size, show_gui=False, background_color=0xFFFFFF)
            rgb = (np.clip(self.rgb.to_numpy(), 0, 1) * 255).astype(np.uint32)
            gui.circles(self.xy.to_numpy(), radius=self.radius_px, color=(rgb[:, 0] << 16) + (rgb[:, 1] << 8) + rgb[:, 2])
            gui.show(str(path))


def write_legend(folder: Path, field: str, unit: str, value_range, backend: str) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    legend = {"color_by": field, "unit": unit, "range": list(map(float, value_range)), "colormap": "viridis",
              "colorbar": "bottom edge, low at left", "walls": "grey", "renderer": backend}
    (folder / "legend.json").write_text(json.dumps(legend, indent=2))
