"""Offscreen PNG frames: Taichi GGUI (``ti.ui.Window(show_window=False)``), or Taichi's CPU ``ti.GUI`` where no
Vulkan driver exists. Particles are coloured by one field over a fixed range (viridis; the cool-warm diverging
map for a signed field), walls grey. Below the
particles a strip holds the colour bar, its range at its ends, the field with its unit and the time (text drawn
with Pillow, which also writes the PNG); the range is stated in ``frames/legend.json`` too. The picture is drawn
and read back on the calling thread; its caption and PNG are written by one writer thread, in order, while the run
steps on (``flush`` waits for them and raises a writer's error). 3-D scenes are drawn
through GGUI's 3-D scene (lit spheres, a camera in front of the box looking at its middle, the walls in the front
half of the box left out so the fluid shows), or, on ti.GUI, in an oblique projection (x to the right, y up, z
receding at 30 degrees) with the same walls left out.
"""

import math
import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import taichi as ti
from PIL import Image, ImageDraw, ImageFont

from . import ggui
from .particles import WALL

# viridis at 0, 1/4, 1/2, 3/4, 1 (matplotlib's table)
_VIRIDIS = (
    (0.267, 0.005, 0.329),
    (0.230, 0.322, 0.546),
    (0.128, 0.567, 0.551),
    (0.369, 0.789, 0.383),
    (0.993, 0.906, 0.144),
)
# Moreland 2009's cool-warm diverging map at 0, 1/4, 1/2, 3/4, 1 (for a signed field, its centre at 0)
_COOLWARM = (
    (0.230, 0.299, 0.754),
    (0.552, 0.690, 0.996),
    (0.865, 0.865, 0.865),
    (0.958, 0.604, 0.482),
    (0.706, 0.016, 0.150),
)
COLORMAPS = ("viridis", "coolwarm")
_BAR = 64  # colour-bar swatches
_BAR_SPAN = (0.35, 0.65)  # the bar's ends, as fractions of the image width
_STRIP = 0.1  # the share of the image height below the particles: colour bar and text
_OBLIQUE = 0.5 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
_FOV = 40.0  # the 3-D camera's vertical field of view, degrees


@ti.func
def shade(s, diverging):
    """The colour at s in [0, 1] of viridis, or of the cool-warm map where ``diverging`` (a runtime flag)."""
    s = ti.min(ti.max(s, 0.0), 1.0) * 4.0
    k = ti.min(ti.cast(ti.floor(s), ti.i32), 3)
    f = s - k
    c = ti.Vector([0.0, 0.0, 0.0])
    for m in ti.static(range(4)):
        if k == m:
            c = (1.0 - f) * ti.Vector(_VIRIDIS[m]) + f * ti.Vector(_VIRIDIS[m + 1])
            if diverging:
                c = (1.0 - f) * ti.Vector(_COOLWARM[m]) + f * ti.Vector(_COOLWARM[m + 1])
    return c


@ti.data_oriented
class FrameRenderer:
    def __init__(
        self, n_particles: int, dim: int, lo, hi, dx: float, size, renderer: str = "auto", window=None, canvas=None
    ):
        """Offscreen frames, or drawing into ``window`` (a shown ti.ui.Window) for the interactive viewer, whose
        canvas may be larger than the picture (``canvas``: its pixels; the picture at its top left)."""
        self.size = tuple(int(s) for s in size)
        self.canvas_size = tuple(int(s) for s in (canvas or size))
        self.dim = dim
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        corners = self._project(np.array(np.meshgrid(*zip(lo, hi))).reshape(dim, -1).T)
        self.view_lo, view_hi = corners.min(axis=0), corners.max(axis=0)
        width, height = self.size
        self.strip = max(16, int(round(_STRIP * height)))  # pixels below the particles
        above = height - self.strip
        self.scale = 0.96 * min(width / (view_hi[0] - self.view_lo[0]), above / (view_hi[1] - self.view_lo[1]))
        self.offset = 0.5 * (np.array([width, above]) - self.scale * (view_hi - self.view_lo)) + [0.0, self.strip]
        self.radius_px = max(1.0, 0.5 * dx * self.scale)
        self.front_z = 0.5 * (lo[2] + hi[2]) if dim == 3 else 0.0  # 3-D: walls beyond it are left out
        self.window, self.backend, self.offscreen = window, "gui", None
        if window is not None:
            self.canvas, self.backend = window.get_canvas(), "ggui"
        elif renderer in ("auto", "ggui"):
            try:
                self.offscreen = ggui.Window("taichi-sph", self.size, keep_layout=False, show_window=False)
                self.window = self.offscreen.window
                self.canvas = self.window.get_canvas()
                self.backend = "ggui"
            except RuntimeError as err:
                if renderer == "ggui":
                    raise
                print(f"[taichi-sph] no Vulkan for GGUI ({err}); frames use Taichi's CPU ti.GUI renderer")
        self.in_3d = dim == 3 and self.backend == "ggui"
        self.xy = ti.Vector.field(2, ti.f32, n_particles)
        self.rgb = ti.Vector.field(3, ti.f32, n_particles)
        if self.in_3d:
            self.xyz = ti.Vector.field(3, ti.f32, n_particles)
            self.radius = ti.field(ti.f32, n_particles)
            self._camera(lo, hi, 0.5 * dx)
        self.bar_xy = ti.Vector.field(2, ti.f32, _BAR)
        self.bar_rgb = ti.Vector.field(3, ti.f32, _BAR)
        self.bar_radius_px = 0.6 * (_BAR_SPAN[1] - _BAR_SPAN[0]) * width / _BAR
        self.colormap = "viridis"
        self._fill_bar(0.5 * self.strip, 0)
        self.font_size = max(9, int(0.42 * self.strip))
        self.font = _font(self.font_size)
        self.writer = ThreadPoolExecutor(max_workers=1, thread_name_prefix="taichi-sph-frames")
        self.pending = []  # the writer's jobs not yet seen finished

    def _camera(self, lo, hi, radius: float) -> None:
        """A camera in front of the box (+z), a little above its middle, at the distance that fits the box into the
        picture above the strip; where the canvas is larger than the picture (the viewer's), aimed so that the box
        sits in the picture (GGUI's 3-D scene spans the whole canvas)."""
        width, height = self.size
        canvas_h = self.canvas_size[1]
        centre, extent = 0.5 * (lo + hi), hi - lo
        self.tan = math.tan(math.radians(0.5 * _FOV))
        # world length per pixel at distance d: 2 d tan / canvas height
        distance = 0.5 * canvas_h / self.tan * max(extent[0] / width, extent[1] / (height - self.strip))
        distance = 1.1 * distance + 0.5 * extent[2]  # the box's near face, nearer, shows larger
        self.scene = self.window.get_scene()
        self.camera = ti.ui.Camera()
        self.target = centre - np.array([0.0, 0.1 * extent[1], 0.0])
        self.arm, self.angles = np.array([0.0, 0.4 * extent[1], distance]), np.zeros(2)  # eye - target; azimuth,
        # elevation of the arm from it
        self.camera.up(0.0, 1.0, 0.0)
        self.camera.fov(_FOV)
        self._place(self.arm)
        self.light = tuple(self.target + self.arm + np.array([0.0, extent[1], 0.0]))
        self.radius_3d = radius

    def _place(self, arm) -> None:
        """The eye at target + arm, looking at the target shifted so that the target shows at the picture's middle
        (above the strip) rather than the canvas's."""
        width, height = self.size
        canvas_w, canvas_h = self.canvas_size
        forward = -arm / np.linalg.norm(arm)
        right = np.cross(forward, (0.0, 1.0, 0.0))
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        per_pixel = 2.0 * np.linalg.norm(arm) * self.tan / canvas_h
        dx, dy = 0.5 * (width - canvas_w), 0.5 * (canvas_h - (height - self.strip))  # pixels (x right, y up)
        look = self.target - per_pixel * (dx * right + dy * up)
        self.camera.position(*(look + arm))
        self.camera.lookat(*look)

    def orbit(self, d_azimuth: float, d_elevation: float) -> None:
        """3-D: the camera turned about the point it looks at (radians; elevation kept within +-80 degrees)."""
        self.angles += (d_azimuth, d_elevation)
        self.angles[1] = np.clip(self.angles[1], -1.4, 1.4)
        azimuth, elevation = self.angles
        arm = self.arm
        c, s = math.cos(azimuth), math.sin(azimuth)
        arm = np.array([c * arm[0] + s * arm[2], arm[1], -s * arm[0] + c * arm[2]])
        across = np.cross(arm, (0.0, 1.0, 0.0))
        across /= np.linalg.norm(across)
        c, s = math.cos(elevation), math.sin(elevation)  # Rodrigues' rotation of the arm about ``across``
        self._place(c * arm + s * np.cross(across, arm) + (1.0 - c) * across * across.dot(arm))

    def to_world(self, cursor) -> np.ndarray:
        """2-D: the point of the domain under a cursor at canvas fractions (x, y up)."""
        width, height = self.canvas_size
        pixels = np.array([cursor[0] * width, cursor[1] * height - (height - self.size[1])])
        return self.view_lo + (pixels - self.offset) / self.scale

    def _project(self, x: np.ndarray) -> np.ndarray:
        if self.dim == 2:
            return x[:, :2]
        return x[:, :2] + x[:, 2:3] * _OBLIQUE

    def _fill_bar(self, y: float, diverging: int) -> None:
        """The colour bar at height y (pixels above the picture's bottom)."""
        width, height = self.size
        self._fill_bar_at(width, y + self.canvas_size[1] - height, *self.canvas_size, diverging)

    @ti.kernel
    def _fill_bar_at(self, width: float, y: float, canvas_w: float, canvas_h: float, diverging: ti.i32):
        for k in self.bar_xy:
            s = (k + 0.5) / _BAR
            x = (_BAR_SPAN[0] + (_BAR_SPAN[1] - _BAR_SPAN[0]) * s) * width
            self.bar_xy[k] = ti.Vector([x / canvas_w, y / canvas_h])
            self.bar_rgb[k] = shade(s, diverging)

    @ti.kernel
    def _fill(
        self,
        pos: ti.template(),
        kind: ti.template(),
        value: ti.types.ndarray(),
        lo: float,
        hi: float,
        scale: float,
        ox: float,
        oy: float,
        vx: float,
        vy: float,
        w: float,
        hgt: float,
        diverging: ti.i32,
    ):
        for i in self.xy:
            x = pos[i]
            px = ti.cast(x[0], ti.f32)
            py = ti.cast(x[1], ti.f32)
            shown = True
            if ti.static(self.dim == 3):
                px += ti.cast(x[2], ti.f32) * _OBLIQUE[0]
                py += ti.cast(x[2], ti.f32) * _OBLIQUE[1]
                shown = kind[i] != WALL or x[2] < self.front_z
            self.xy[i] = ti.Vector([(ox + scale * (px - vx)) / w, (oy + scale * (py - vy)) / hgt])
            if not shown:
                self.xy[i] = ti.Vector([-1.0, -1.0])  # off the picture
            if ti.static(self.in_3d):
                self.xyz[i] = ti.cast(x, ti.f32)
                self.radius[i] = self.radius_3d if shown else 0.0
            self.rgb[i] = ti.Vector([0.6, 0.6, 0.6])
            if kind[i] != WALL:
                self.rgb[i] = shade((value[i] - lo) / (hi - lo), diverging)

    def draw(self, pos, kind, value: np.ndarray, value_range, colormap: str = "viridis") -> None:
        """Colour the particles on ``colormap`` (one of COLORMAPS); on GGUI, draw them and the colour bar."""
        lo, hi = map(float, value_range)
        diverging = COLORMAPS.index(colormap)
        if colormap != self.colormap:
            self.colormap = colormap
            self._fill_bar(0.5 * self.strip, diverging)
        self._fill(
            pos,
            kind,
            value.astype(np.float32),
            lo,
            hi if hi > lo else lo + 1.0,
            self.scale,
            self.offset[0],
            self.offset[1] + self.canvas_size[1] - self.size[1],
            *self.view_lo,
            *self.canvas_size,
            diverging,
        )
        if self.backend == "ggui":
            self.canvas.set_background_color((1.0, 1.0, 1.0))
            if self.in_3d:
                self.scene.set_camera(self.camera)
                self.scene.ambient_light((0.55, 0.55, 0.55))
                self.scene.point_light(pos=self.light, color=(0.6, 0.6, 0.6))
                self.scene.particles(
                    self.xyz, radius=self.radius_3d, per_vertex_color=self.rgb, per_vertex_radius=self.radius
                )
                self.canvas.scene(self.scene)
            else:
                self.canvas.circles(self.xy, radius=self.radius_px / self.canvas_size[1], per_vertex_color=self.rgb)
            radius = self.bar_radius_px / self.canvas_size[1]
            self.canvas.circles(self.bar_xy, radius=radius, per_vertex_color=self.bar_rgb)

    def render(
        self,
        pos,
        kind,
        value: np.ndarray,
        value_range,
        path: Path,
        field: str,
        unit: str,
        t: float,
        colormap: str = "viridis",
    ) -> None:
        """A PNG of the particles coloured by ``field`` (in ``unit``) at time t on ``colormap``, with the bar's range
        written out (by the writer thread: ``flush`` before reading it)."""
        self.draw(pos, kind, value, value_range, colormap)
        path.parent.mkdir(parents=True, exist_ok=True)
        columns = self._columns()
        self._collect(wait=len(self.pending) >= 2)  # at most two pictures in memory
        self.pending.append(self.writer.submit(self._write, columns, path, field, unit, tuple(value_range), t))

    def flush(self) -> None:
        """Wait until every frame is written; raise the first writer error."""
        self._collect(wait=True)

    def close(self) -> None:
        """Write the frames still pending and close the offscreen window (``ggui.py``)."""
        try:
            self.flush()
        finally:
            if self.offscreen is not None:
                self.offscreen.close()
                self.offscreen = self.window = None

    def _collect(self, wait: bool) -> None:
        for job in list(self.pending):
            if wait or job.done():
                self.pending.remove(job)
                job.result()

    def _write(self, columns: np.ndarray, path: Path, field: str, unit: str, value_range, t: float) -> None:
        rows = columns[:, :, :3].transpose(1, 0, 2)[::-1]  # a view: [y from the top, x, rgb]
        scaled = np.empty(rows.shape, np.float32)  # one contiguous buffer for the arithmetic
        np.multiply(rows, 255.0, out=scaled)
        np.clip(scaled, 0.0, 255.0, out=scaled)
        image = Image.fromarray((scaled + 0.5).astype(np.uint8))
        self._caption(ImageDraw.Draw(image), field, unit, value_range, t)
        image.save(path, compress_level=1)

    def _columns(self) -> np.ndarray:
        """The drawn picture as [x, y, rgb(a)] floats in [0, 1], y = 0 at the bottom."""
        if self.backend == "ggui":
            columns = self.window.get_image_buffer_as_numpy()  # [x, y, rgba], y = 0 at the bottom
        else:
            gui = ti.GUI("taichi-sph", res=self.size, show_gui=False, background_color=0xFFFFFF)
            for xy, rgb, radius in (
                (self.xy, self.rgb, self.radius_px),
                (self.bar_xy, self.bar_rgb, self.bar_radius_px),
            ):
                packed = (np.clip(rgb.to_numpy(), 0, 1) * 255).astype(np.uint32)
                gui.circles(
                    xy.to_numpy(), radius=radius, color=(packed[:, 0] << 16) + (packed[:, 1] << 8) + packed[:, 2]
                )
            gui.core.update()
            columns = gui.get_image()
        return columns

    def _caption(self, draw, field: str, unit: str, value_range, t: float) -> None:
        """One line across the strip: the field and unit, the bar's low and high ends, t."""
        width, height = self.size
        font, y, pad = self.font, height - 0.5 * self.strip, 0.3 * self.font_size
        left, right = _BAR_SPAN[0] * width - self.bar_radius_px, _BAR_SPAN[1] * width + self.bar_radius_px
        _text(draw, pad, y, f"{field} ({unit})", font, ends_at_x=False)
        _text(draw, left - pad, y, f"{value_range[0]:.3g}", font, ends_at_x=True)
        _text(draw, right + pad, y, f"{value_range[1]:.3g}", font, ends_at_x=False)
        _text(draw, width - pad, y, f"t = {t:.4g} s", font, ends_at_x=True)


def _text(draw, x: float, y: float, text: str, font, ends_at_x: bool) -> None:
    """Black text centred on height y, starting (or ending) at x."""
    x0, y0, x1, y1 = draw.textbbox((0, 0), text, font=font)
    draw.text((x - (x1 if ends_at_x else x0), y - 0.5 * (y0 + y1)), text, fill=(0, 0, 0), font=font)


def _font(size: int):
    try:
        return ImageFont.load_default(size=size)  # Pillow's own scalable font (FreeType)
    except (TypeError, OSError, ImportError):  # an older Pillow, or one built without FreeType
        return ImageFont.load_default()


def write_legend(folder: Path, field: str, unit: str, value_range, backend: str, colormap: str) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    legend = {
        "color_by": field,
        "unit": unit,
        "range": list(map(float, value_range)),
        "colormap": colormap,
        "colorbar": "below the particles, low at left, its range written at its ends",
        "walls": "grey",
        "renderer": backend,
    }
    (folder / "legend.json").write_text(json.dumps(legend, indent=2))
