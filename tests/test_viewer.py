"""The interactive viewer for real: under a virtual display (Xvfb), keys sent with xdotool, a screenshot checked."""

import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import CASES
from png import read_png

NEEDED = ("Xvfb", "xdotool")


@pytest.fixture
def display():
    missing = [tool for tool in NEEDED if shutil.which(tool) is None]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"CI must install {missing} (see .ci/run)")
        pytest.skip(f"needs {missing}")
    read, write = os.pipe()  # Xvfb picks a free display and writes its number here (test workers run side by side)
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1600x1000x24"],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as pipe:
        number = pipe.readline().strip()
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


def xdotool(disp, *args):
    return subprocess.run(["xdotool", *args], env={**os.environ, "DISPLAY": disp}, capture_output=True, text=True)


class Viewer:
    """``taichi-sph view`` of a case in its own process on the display, run from the folder ``here``; ``window`` once
    it is open; ``finish()`` quits it and returns its stdout."""

    def __init__(self, display, tmp_path, case, *sets):
        self.display, self.shots = display, tmp_path
        here, self.config = tmp_path / "here", tmp_path / "config"
        here.mkdir(exist_ok=True)
        env = {**os.environ, "DISPLAY": display, "XDG_CONFIG_HOME": str(self.config)}
        command = [sys.executable, "-m", "taichi_sph", "view", str(CASES / f"{case}.yaml"), "--shots", str(tmp_path)]
        self.process = subprocess.Popen(
            command + [arg for s in sets for arg in ("--set", s)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=here,
            env=env,
        )
        self.here, self.window, self.shot_count = here, "", 0
        for _ in range(120):  # compile and open: wait for the window
            self.window = xdotool(display, "search", "--name", "taichi-sph").stdout.split()
            if self.window or self.process.poll() is not None:
                break
            time.sleep(0.5)
        if not self.window:
            self.process.kill()
            out, err = self.process.communicate()
            pytest.fail(f"no window; status {self.process.returncode}: stdout {out[-2000:]!r}, stderr {err[-2000:]!r}")
        self.window = self.window[0]
        self.do("windowfocus", self.window)

    def do(self, *args):
        return xdotool(self.display, *args)

    def screenshot(self, until=lambda img: True) -> np.ndarray:
        """A screenshot (key s) that satisfies ``until`` (a loaded machine can drop a synthetic key, and the first
        frames have no panel yet: try again)."""
        for _ in range(15):
            shot = self.shots / f"screenshot_{self.shot_count:03d}.png"
            self.do("key", "s")
            time.sleep(1.5)
            if shot.is_file():
                self.shot_count += 1
                img = read_png(shot).astype(int)
                if until(img):
                    return img
        pytest.fail("no screenshot with what was waited for")

    def drag(self, start, end, steps=20):
        """A left-button drag in window pixels."""
        self.do("mousemove", "--window", self.window, str(start[0]), str(start[1]), "mousedown", "1")
        for k in range(1, steps + 1):
            x, y = (round(a + (b - a) * k / steps) for a, b in zip(start, end))
            self.do("mousemove", "--window", self.window, str(x), str(y))
            time.sleep(0.05)
        self.do("mouseup", "1")

    def finish(self) -> str:
        self.do("key", "Escape")
        try:
            out, err = self.process.communicate(timeout=60)
        finally:
            if self.process.poll() is None:
                self.process.kill()
        assert self.process.returncode == 0, err
        return out


PICTURE_WIDTH = 800  # the cases' output.image_size: the column starts there
GRAB = (61, 133, 224)  # Dear ImGui's slider grab


def dark(img):
    return np.all(img < 45, axis=-1)  # the panels' background


def sliders(img):
    """(x, y) of each slider's grab in the column, top to bottom."""
    ys, xs = np.nonzero(np.all(np.abs(img - GRAB) < 20, axis=-1) & (np.arange(img.shape[1]) >= PICTURE_WIDTH))
    rows = np.split(np.arange(len(ys)), np.nonzero(np.diff(ys) > 1)[0] + 1) if len(ys) else []
    return [(int(xs[r].mean()), int(ys[r].mean())) for r in rows]


def test_viewer_keys_stir_screenshot_and_record(tmp_path, display):
    """The keys act; paused, a left-button drag across the fluid puts kinetic energy in (the stir's work is printed,
    and it is what the budget's trace leaves out); a screenshot shows the fluid and the walls, and no panel inside the
    tank's box; v records PNG frames and an MP4 of them; GGUI's imgui.ini lands in the user's config folder, not in
    the folder the viewer ran in."""
    viewer = Viewer(display, tmp_path, "dam_break", "params.a_over_dx=15")
    viewer.do("key", "space")  # paused from the first frames: the column at rest
    viewer.screenshot(until=lambda img: dark(img).mean() > 0.05)  # the panels are drawn
    viewer.drag((180, 300), (280, 400), steps=15)  # across the column
    time.sleep(0.5)
    for key in ("space", "v", "v", "c", "m", "space", "n"):  # v: start and stop recording
        viewer.do("key", key)
        time.sleep(0.6)
    img = viewer.screenshot(until=lambda img: dark(img).mean() > 0.05)
    viewer.do("key", "r")
    time.sleep(0.6)
    out = viewer.finish()
    for line in ("paused", "colour by pressure", "viscous model morris", "screenshot_001", "reset to t = 0",
                 "recording into"):  # fmt: skip
        assert line in out, out
    found = re.findall(r"stirred: ([0-9.e+-]+) J put in, kinetic energy ([0-9.e+-]+) -> ([0-9.e+-]+) J", out)
    assert found, out
    work, before, after = map(float, found[-1])
    assert work > 0 and after > before + 0.5 * work  # paused: the work is all kinetic energy, less what the
    # pressure of the next rows takes
    coloured = (np.ptp(img, axis=-1) > 60).mean()  # the particles
    walls = np.all(np.abs(img - 153) < 12, axis=-1)  # the tank (grey), which holds the fluid
    assert coloured > 0.01 and walls.mean() > 0.01
    walls &= (walls.sum(axis=0) >= 20)[None, :] & (walls.sum(axis=1) >= 20)[:, None]  # not the panels' text
    wy, wx = np.nonzero(walls)
    assert dark(img).mean() > 0.05 and not dark(img)[wy.min() : wy.max() + 1, wx.min() : wx.max() + 1].any()
    frames = sorted((tmp_path / "record_000").glob("frame_*.png"))
    assert len(frames) >= 3 and read_png(frames[0]).shape == img.shape
    if os.environ.get("CI") or (tmp_path / "record_000" / "record.mp4").exists():
        assert (tmp_path / "record_000" / "record.mp4").read_bytes()[4:8] == b"ftyp"
    assert not (viewer.here / "imgui.ini").exists() and (viewer.config / "taichi-sph" / "imgui.ini").is_file()


def test_a_viscosity_slider_changes_the_dissipation_from_the_next_row(tmp_path, display):
    """Paused, a drag of the viscosity's slider (log scale) to the right raises nu on the running solver, no
    restart; one step on, the diagnostics row's dissipation power has grown by the same factor (the viscous power is
    nu times a function of the state, which one step hardly moves)."""
    viewer = Viewer(display, tmp_path, "taylor_green", "params.nx=20", "time.end=100")
    viewer.do("key", "space")
    grabs = sliders(viewer.screenshot(until=lambda img: len(sliders(img)) >= 2))
    x, y = grabs[0]  # the first: viscosity.nu
    viewer.drag((x, y), (x + 60, y), steps=1)
    time.sleep(1.0)
    viewer.do("key", "n")
    time.sleep(1.0)
    out = viewer.finish()
    changes = re.findall(r"viscosity\.nu = ([0-9.e+-]+) from step", out)
    powers = re.findall(r"dissipation power ([0-9.e+-]+) -> ([0-9.e+-]+) W", out)
    assert changes and powers and "going on from" not in out, out
    nu, (before, after) = float(changes[-1]), map(float, powers[0])
    assert nu > 3 * 0.01, out  # 60 px of a slider four decades wide: x 6.5
    assert after / before == pytest.approx(nu / 0.01, rel=0.05), out


def test_view_benchmark_prints_frames_per_second(tmp_path, display):
    env = {**os.environ, "DISPLAY": display, "XDG_CONFIG_HOME": str(tmp_path)}
    # the keys test's size: its kernels, no compile of their own
    command = [sys.executable, "-m", "taichi_sph", "view", str(CASES / "dam_break.yaml"), "--set",
               "params.a_over_dx=15", "--benchmark", "30"]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    figures = re.search(
        r"30 frames in [0-9.]+ s: ([0-9.]+) frames/s, ([0-9.]+) steps/frame, ([0-9.e+]+) particle", done.stdout
    )
    assert figures, done.stdout
    assert all(float(v) > 0 for v in figures.groups())


def test_a_model_switch_keeps_the_form_and_the_addons_of_the_case():
    """The viewer's m key: the next model at the same nu, in the case's form where the model has one, with the
    case's bulk term where the model takes it (MG), whatever models came between."""
    from taichi_sph.case import load as load_case
    from taichi_sph.viewer import viscosity_at
    from conftest import CASES

    case = load_case(CASES / "decelerating_channel.yaml")  # MG + bulk, kinematic
    morris = viscosity_at(case, "morris", 0.02)
    assert morris.model == "morris" and morris.params.form == "kinematic" and morris.bulk is None
    assert viscosity_at(case, "artificial", 0.02).bulk is None
    mg = viscosity_at(case, "monaghan_gingold", 0.02)
    assert mg.params.form == "kinematic" and mg.params.nu == 0.02 and mg.bulk == case.viscosity.bulk
