"""Taichi GGUI windows that leave the working folder as they found it.

Dear ImGui, inside GGUI, writes its window layout to ./imgui.ini when a window is destroyed, and Taichi 1.7 does not
expose that path. A window opened here puts the working folder back as it was when it closes: the file it wrote
goes to the user's config folder ($XDG_CONFIG_HOME/taichi-sph, default ~/.config/taichi-sph) where the layout is
worth keeping (the viewer's, put back when the next one opens), else away; an imgui.ini the folder already had
(another program's, which ImGui reads and rewrites) gets its own content back.
"""

import os
import shutil
from pathlib import Path

import taichi as ti

INI = "imgui.ini"


def config_folder() -> Path:
    return Path(os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config") / "taichi-sph"


class Window:
    """``ti.ui.Window(title, size, **options)`` as ``.window``; ``close()`` destroys it and settles imgui.ini."""

    def __init__(self, title: str, size, keep_layout: bool, **options):
        self.ini, self.keep_layout = Path.cwd() / INI, keep_layout
        self.found = self.ini.read_bytes() if self.ini.is_file() else None  # the folder's own
        kept = config_folder() / INI
        if self.found is None and keep_layout and kept.is_file():
            shutil.copyfile(kept, self.ini)
        try:
            self.window = ti.ui.Window(title, tuple(size), **options)
        except BaseException:
            self._settle()
            raise

    def close(self) -> None:
        if self.window is not None:
            self.window.destroy()
            self.window = None
            self._settle()

    def _settle(self) -> None:
        try:
            if self.found is not None:
                self.ini.write_bytes(self.found)
            elif self.ini.exists() and self.keep_layout:
                config_folder().mkdir(parents=True, exist_ok=True)
                shutil.move(self.ini, config_folder() / INI)
        except OSError:
            pass
        if self.found is None:
            self.ini.unlink(missing_ok=True)
