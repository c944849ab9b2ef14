"""PNG frames to an MP4: through the ffmpeg on the PATH, or the one the optional extra ``movie`` (imageio-ffmpeg,
which ships its binary) brings."""

import shutil
import subprocess
from pathlib import Path

EXTRA = 'pip install "taichi-sph[movie]"'


def ffmpeg() -> str | None:
    found = shutil.which("ffmpeg")
    if found is not None:
        return found
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    return imageio_ffmpeg.get_ffmpeg_exe()


def encode(folder: Path, out: Path, fps: int = 10) -> str:
    """folder/frame_%05d.png -> out (H.264, even sides); the line to tell the user."""
    exe = ffmpeg()
    if exe is None:
        return f"no ffmpeg on this machine ({EXTRA} brings one): no MP4 (the PNG frames are there)"
    command = [exe, "-y", "-loglevel", "error", "-framerate", str(fps), "-i", str(Path(folder) / "frame_%05d.png"),
               "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", str(out)]  # fmt: skip
    subprocess.run(command, check=True)
    return f"movie: {out}"
