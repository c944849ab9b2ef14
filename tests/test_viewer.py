"""The interactive viewer for real: under a virtual display (Xvfb), keys sent with xdotool, a screenshot checked."""

import os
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
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24"],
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


def test_viewer_keys_and_screenshot(tmp_path, display):
    """The keys act, a screenshot shows the fluid and the walls, and GGUI's imgui.ini lands in the user's config
    folder, not in the folder the viewer ran in."""
    here, config = tmp_path / "here", tmp_path / "config"
    here.mkdir()
    env = {**os.environ, "DISPLAY": display, "XDG_CONFIG_HOME": str(config)}
    viewer = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "taichi_sph",
            "view",
            str(CASES / "dam_break.yaml"),
            "--set",
            "params.a_over_dx=15",
            "--shots",
            str(tmp_path),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=here,
        env=env,
    )
    try:
        window = ""
        for _ in range(120):  # compile and open: wait for the window
            window = xdotool(display, "search", "--name", "taichi-sph").stdout.split()
            if window or viewer.poll() is not None:
                break
            time.sleep(0.5)
        assert window, (
            (
                f"the viewer exited with status {viewer.returncode}: stdout {viewer.stdout.read()[-2000:]!r}, "
                f"stderr {viewer.stderr.read()[-2000:]!r}"
            )
            if viewer.poll() is not None
            else "no window"
        )
        xdotool(display, "windowfocus", window[0])
        time.sleep(1.5)  # let it run a little
        for key in ("c", "m", "space", "n"):
            xdotool(display, "key", key)
            time.sleep(1.0)
        shot = tmp_path / "screenshot_000.png"
        for _ in range(10):  # a loaded machine can drop a synthetic key: send s until the screenshot is there
            xdotool(display, "key", "s")
            time.sleep(2.0)
            if shot.is_file():
                break
        xdotool(display, "key", "r")
        time.sleep(1.0)
        xdotool(display, "key", "Escape")
        out, err = viewer.communicate(timeout=60)
    finally:
        if viewer.poll() is None:
            viewer.kill()
    assert viewer.returncode == 0, err
    for line in ("colour by pressure", "viscous model morris", "paused", "screenshot", "reset to t = 0"):
        assert line in out, out
    img = read_png(tmp_path / "screenshot_000.png")
    coloured = (np.ptp(img.astype(int), axis=-1) > 60).mean()  # viridis particles
    grey = (np.all(np.abs(img.astype(int) - 153) < 12, axis=-1)).mean()  # the walls
    assert coloured > 0.01 and grey > 0.01
    assert not (here / "imgui.ini").exists() and (config / "taichi-sph" / "imgui.ini").is_file()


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
