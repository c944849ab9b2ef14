"""The run folder: config.yaml, diagnostics.csv, frames/, snapshots/, front.csv, metrics.json.

An existing, non-empty folder is never overwritten: the run goes to the next free ``NAME.1``, ``NAME.2``, ...
unless ``overwrite`` is asked for.
"""
import csv
import json
import shutil
from pathlib import Path

import numpy as np


class OutputError(OSError):
    """The run folder cannot take the run's output."""


def check_space(path: Path, need_bytes: float) -> None:
    """Fail before the run when the disk under ``path`` cannot hold about ``need_bytes``."""
    free = shutil.disk_usage(path).free
    if free < need_bytes:
        raise OutputError(f"{path}: {free / 1e6:.0f} MB free, the run's output needs about {need_bytes / 1e6:.0f} MB")


def unique_folder(path: Path, overwrite: bool = False) -> Path:
    try:
        return _unique_folder(Path(path), overwrite)
    except OSError as err:
        raise OutputError(f"{path}: cannot write the run folder ({err.strerror or err})") from None


def _unique_folder(path: Path, overwrite: bool) -> Path:
    if path.exists() and any(path.iterdir()):
        if overwrite:
            shutil.rmtree(path)
        else:
            k = 1
            while Path(f"{path}.{k}").exists():
                k += 1
            new = Path(f"{path}.{k}")
            print(f"[taichi-sph] {path} exists and is not empty: writing to {new} (use --overwrite to replace it)")
            path = new
    path.mkdir(parents=True, exist_ok=True)
    probe = path / ".write_test"
    probe.write_text("")
    probe.unlink()
    return path


class CsvLog:
    """Rows of a dict, header from the first row, flushed as written so a crash loses nothing."""

    def __init__(self, path: Path, append: bool = False):
        self.path, self.append = path, append and path.is_file()
        self._file = None
        self._writer = None

    def write(self, row: dict) -> None:
        if self._writer is None:
            self._file = open(self.path, "a" if self.append else "w", newline="")
            self._writer = csv.DictWriter(self._file, fieldnames=list(row))
            if not self.append:
                self._writer.writeheader()
        self._writer.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
        self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()


def write_snapshot(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **data)


def write_vtu(path: Path, data: dict) -> None:
    """A ParaView-readable point cloud (VTK unstructured grid of vertices) with every particle field."""
    import meshio

    pos = np.asarray(data["pos"], float)
    points = np.zeros((len(pos), 3))
    points[:, : pos.shape[1]] = pos
    fields = {}
    for name, value in data.items():
        value = np.asarray(value)
        if name != "pos" and value.ndim >= 1 and len(value) == len(pos):
            if value.ndim == 2 and value.shape[1] in (2, 3):  # vectors as 3-component arrays
                value = np.pad(value.astype(float), ((0, 0), (0, 3 - value.shape[1])))
            fields[name] = value.astype(float) if value.dtype.kind != "f" else value
    cells = [("vertex", np.arange(len(pos)).reshape(-1, 1))]
    meshio.write(path, meshio.Mesh(points, cells, point_data=fields), binary=True)


def write_metrics(path: Path, metrics: dict) -> None:
    path.write_text(json.dumps(metrics, indent=2, sort_keys=False))


def read_csv(path: Path) -> dict:
    """Columns of a CSV written by CsvLog (or a reference file with a '#' comment line) as float arrays."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln and not ln.startswith("#")]
    header = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:]]
    out = {}
    for k, name in enumerate(header):
        try:
            out[name] = np.array([float(r[k]) for r in rows])
        except ValueError:
            out[name] = np.array([r[k] for r in rows])
    return out
