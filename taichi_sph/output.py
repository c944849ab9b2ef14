"""The run folder: config.yaml, diagnostics.csv, frames/, snapshots/, front.csv, metrics.json.

An existing, non-empty folder is never overwritten: the run goes to the next free ``NAME.1``, ``NAME.2``, ...
unless ``overwrite`` is asked for. Files that a later step reads (snapshots, .vtu, metrics.json, config.yaml) are
written under a temporary name and renamed into place, so a crash mid-write leaves the old file or none, never a
truncated one.
"""

import csv
import json
import os
import shutil
import zipfile
import zlib
from contextlib import contextmanager
from pathlib import Path

import numpy as np


class OutputError(OSError):
    """The run folder cannot take the run's output."""


def check_space(path: Path, need_bytes: float) -> None:
    """Fail before the run when the disk under ``path`` (or its nearest existing parent) cannot hold about
    ``need_bytes``."""
    path = Path(path).absolute()
    while not path.exists() and path.parent != path:
        path = path.parent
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


@contextmanager
def replacing(path: Path):
    """A temporary path beside ``path`` to write; renamed over ``path`` once the block completes."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.partial")
    try:
        yield partial
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)


def write_text(path: Path, text: str) -> None:
    with replacing(path) as partial:
        partial.write_text(text)


def write_snapshot(path: Path, data: dict) -> None:
    with replacing(path) as partial, open(partial, "wb") as file:
        np.savez_compressed(file, **data)


def read_snapshot(path: Path) -> dict | None:
    """Every array of a snapshot, or None where the file cannot be read whole (truncated, corrupt)."""
    try:
        with np.load(path) as data:
            return {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error):
        return None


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
    with replacing(path) as partial:
        meshio.write(partial, meshio.Mesh(points, cells, point_data=fields), file_format="vtu", binary=True)


def write_metrics(path: Path, metrics: dict) -> None:
    write_text(path, json.dumps(metrics, indent=2, sort_keys=False))


def trim_csv(path: Path, t_max: float) -> None:
    """Drop the rows of a CSV with a ``t`` column later than ``t_max`` (written after the snapshot a run resumes
    from); rows are written with 10 digits, hence the tolerance."""
    lines = Path(path).read_text().splitlines(keepends=True)
    if not lines or "t" not in lines[0].strip().split(","):
        return
    header = lines[0].strip().split(",")
    limit = t_max + 1e-9 * abs(t_max) + 1e-15
    kept = [line for line in lines[1:] if _row_time(line, header) <= limit]
    if len(kept) < len(lines) - 1:
        write_text(path, "".join(lines[:1] + kept))


def _row_time(line: str, header: list) -> float:
    """The row's t; infinity for a line cut short by a crash (dropped with the later rows)."""
    cells = line.rstrip("\n").split(",")
    if not line.endswith("\n") or len(cells) != len(header):
        return float("inf")
    try:
        return float(cells[header.index("t")])
    except ValueError:
        return float("inf")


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
