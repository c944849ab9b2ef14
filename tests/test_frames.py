"""Frames rendered offscreen are valid, non-blank PNGs, through GGUI and through the ti.GUI fallback."""

import json
import os
import shutil

import numpy as np
import pytest

from conftest import CASES
from helpers import run_case
from png import read_png


SMALL = ["params.a_over_dx=10", "time.end=0.02", "output.frame_interval=0.01", "output.image_size=[320, 240]"]


def run_frames(tmp_path, *overrides):
    """The small dam break with frames; skipped where GGUI is asked for and there is no Vulkan (CI installs Mesa's
    software Vulkan)."""
    try:
        return run_case("dam_break", tmp_path, *SMALL, *overrides)
    except RuntimeError as err:
        if "Vulkan" in str(err) and not os.environ.get("CI"):
            pytest.skip(f"no Vulkan driver here: {err}")
        raise


@pytest.mark.parametrize("renderer", ["ggui", "gui"])
def test_frames_are_valid_and_not_blank(tmp_path, renderer):
    result = run_frames(tmp_path, f"output.renderer={renderer}")
    frames = sorted((result.folder / "frames").glob("frame_*.png"))
    assert len(frames) == 3
    for frame in frames:
        img = read_png(frame)
        assert img.shape == (240, 320, 3)
        particles, strip = img[:216], img[216:]  # the bottom 10 %: colour bar and text
        background = np.all(particles > 245, axis=-1)
        assert 0.02 < 1.0 - background.mean() < 0.9  # particles cover part of the picture
        assert background[-3:].all()  # ... and stop above the strip: the bar covers none of them
        bar = strip[:, 112:208].reshape(-1, 3)
        assert len({tuple(c) for c in bar if c.max() - c.min() > 60}) > 20  # the viridis bar
        ink = np.all(strip < 90, axis=-1)  # text: the field and unit at the left, t at the right, the bar's ends
        for columns in (slice(0, 80), slice(240, 320), slice(80, 112), slice(208, 240)):
            assert ink[:, columns].sum() > 10, columns
    legend = json.loads((result.folder / "frames" / "legend.json").read_text())
    assert legend["renderer"] == renderer and legend["range"] == [0.0, 3.0]


def test_a_signed_field_is_drawn_on_a_diverging_map_centred_at_zero(tmp_path):
    """velocity_x: the cool-warm map (blue at the bar's low end, grey in its middle, red at its high end) over a
    range symmetric about 0, stated in the legend."""
    sets = ["output.color_by=velocity_x", "output.color_range=null", "output.renderer=gui"]
    result = run_case("dam_break", tmp_path, *SMALL, *sets)
    legend = json.loads((result.folder / "frames" / "legend.json").read_text())
    low, high = legend["range"]
    assert legend["colormap"] == "coolwarm" and high > 0 and low == -high
    strip = read_png(sorted((result.folder / "frames").glob("frame_*.png"))[-1])[216:].astype(int)
    bar = strip[:, 112:208]  # the bar's span
    row = bar[np.argmax((np.ptp(bar, axis=-1) > 60).sum(axis=1))]  # its row: the one with most colour
    blue, grey, red = row[3], row[48], row[93]  # measured (226, 229, 246), (245, 245, 245), (239, 196, 201): the
    # bar's small circles blend with the white strip; viridis's middle is teal
    assert blue[2] > blue[0] + 10 and red[0] > red[2] + 10 and np.ptp(grey) < 20


def test_a_run_leaves_the_working_folder_as_it_found_it(tmp_path, monkeypatch):
    """GGUI writes imgui.ini into the working folder when its window closes: a run takes its own away and leaves
    one the folder had untouched."""
    monkeypatch.chdir(tmp_path)
    run_frames(tmp_path / "first", "output.renderer=ggui")
    assert not (tmp_path / "imgui.ini").exists()
    (tmp_path / "imgui.ini").write_text("[Window][another program's]\n")
    run_frames(tmp_path / "second", "output.renderer=ggui")
    assert (tmp_path / "imgui.ini").read_text() == "[Window][another program's]\n"


def test_frame_text_tells_the_time(tmp_path):
    """Two frames differ in the strip only where t is written (same field, same range)."""
    result = run_case("dam_break", tmp_path, *SMALL, "output.renderer=gui")
    first, last = (read_png(p)[216:] for p in sorted((result.folder / "frames").glob("frame_*.png"))[::2])
    changed = np.any(first != last, axis=-1)
    assert changed[:, 240:].any() and not changed[:, :240].any()


def test_a_frame_the_writer_cannot_save_raises_its_error(taichi_cpu, tmp_path):
    """Frames are captioned and saved by a writer thread: its failure is raised on the calling thread, not lost
    (here the frame's path is a folder), and the frames before it are written."""
    import taichi as ti

    from taichi_sph.render import FrameRenderer

    pos, kind = ti.Vector.field(2, ti.f32, 4), ti.field(ti.i8, 4)
    pos.from_numpy(np.array([[0.2, 0.2], [0.4, 0.6], [0.6, 0.4], [0.8, 0.8]], np.float32))
    renderer = FrameRenderer(4, 2, [0.0, 0.0], [1.0, 1.0], 0.05, (64, 48), renderer="gui")
    (tmp_path / "frame_1.png").mkdir()
    with pytest.raises(IsADirectoryError):  # by the next render or the flush
        for k in range(3):
            renderer.render(pos, kind, np.zeros(4), (0.0, 1.0), tmp_path / f"frame_{k}.png", "speed", "m/s", 0.1 * k)
        renderer.flush()
    assert (tmp_path / "frame_0.png").is_file()


def test_vorticity_frames_spread_over_the_bar_and_make_an_mp4(tmp_path):
    """``frames --color-by vorticity --mp4``: the default range comes from the data (+-99th percentile), so few fluid
    particles sit at either end of the bar (on a fixed +-1 1/s nearly all did); the MP4 is written through the ffmpeg
    of the extra ``movie`` where the machine has none."""
    from taichi_sph import movie
    from taichi_sph.visuals import rerender

    later = ["time.end=0.2", "output.frame_interval=0.1", "output.snapshot_interval=0.1", "output.renderer=gui"]
    result = run_case("dam_break", tmp_path, *SMALL, *later)
    if movie.ffmpeg() is None and not os.environ.get("CI"):
        pytest.skip(f"no ffmpeg: {movie.EXTRA}")
    out = rerender(result.folder, "vorticity", mp4=True, echo=lambda line: None)
    img = read_png(sorted(out.glob("frame_*.png"))[-1])[:216].astype(int)
    fluid = (np.ptp(img, axis=-1) > 30) | (np.abs(img - 221).max(axis=-1) < 12)  # cool-warm's grey middle too
    ends = np.zeros(fluid.shape, bool)
    for end in ((59, 76, 192), (180, 4, 38)):  # the map's two ends
        ends |= np.abs(img - end).max(axis=-1) < 25
    assert fluid.sum() > 500 and ends.sum() <= 0.1 * fluid.sum()  # measured 2.5 %; over +-1 1/s (the range of
    # the first snapshot, at rest): 28 %
    mp4 = (out / "vorticity.mp4").read_bytes()
    assert mp4[4:8] == b"ftyp" and len(mp4) > 1000
    assert shutil.which("ffmpeg") or "imageio_ffmpeg" in movie.ffmpeg()


def test_the_pressure_deviation_of_a_tank_at_rest_is_its_surface_offset():
    """pressure_deviation takes the hydrostatic pressure under the highest fluid particle away: in a tank at rest
    what is left is rho0 g dx / 2 (the top particle sits half a dx under the surface), and it is drawn signed."""
    from taichi_sph.case import load as load_case
    from taichi_sph.runner import make_solver
    from taichi_sph.visuals import color_values

    cfg = load_case(CASES / "hydrostatic_tank.yaml", ["params.H_over_dx=20"])
    _, solver = make_solver(cfg)
    state = solver.arrays()
    fluid = state["kind"] == 0
    values, unit, (low, high), cmap = color_values(cfg, solver, state, "pressure_deviation")
    pressure = solver.eos.pressure(state["rho"])[fluid]
    offset = cfg.fluid.rho0 * abs(cfg.gravity[1]) * 0.5 * cfg.dx
    assert np.abs(values[fluid] - offset).max() < 0.2 * offset < 0.05 * pressure.max()
    assert cmap == "coolwarm" and unit == "Pa" and low == -high
