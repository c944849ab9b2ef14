"""Frames rendered offscreen are valid, non-blank PNGs, through GGUI and through the ti.GUI fallback."""
import json
import os

import numpy as np
import pytest

from helpers import run_case
from png import read_png


@pytest.mark.parametrize("renderer", ["ggui", "gui"])
def test_frames_are_valid_and_not_blank(tmp_path, renderer):
    try:
        result = run_case("dam_break", tmp_path, "params.a_over_dx=10", "time.end=0.02", "output.frame_interval=0.01",
                          f"output.renderer={renderer}", "output.image_size=[320, 240]")
    except RuntimeError as err:
        if "Vulkan" in str(err) and not os.environ.get("CI"):  # CI installs Mesa's software Vulkan
            pytest.skip(f"no Vulkan driver here: {err}")
        raise
    frames = sorted((result.folder / "frames").glob("frame_*.png"))
    assert len(frames) == 3
    for frame in frames:
        img = read_png(frame)
        assert img.shape == (240, 320, 3)
        background = np.all(img > 245, axis=-1)
        assert 0.02 < 1.0 - background.mean() < 0.9  # particles cover part of the picture
        colours = {tuple(c) for c in img.reshape(-1, 3)[::7]}
        assert len(colours) > 10  # walls, fluid and the colour bar
    legend = json.loads((result.folder / "frames" / "legend.json").read_text())
    assert legend["renderer"] == renderer and legend["range"] == [0.0, 3.0]
