"""The Taichi backend a case runs on (``arch``): cpu, gpu (the first of CUDA, Vulkan, Metal, OpenGL that works),
or one named GPU backend. 64-bit floats only where Taichi's backend has them (its ``data64`` extension: CPU and
CUDA); elsewhere the solver's running sums are compensated f32 sums and ``precision: f64`` is refused.
"""

import gc
import math
import os
from dataclasses import dataclass

import taichi as ti
from taichi.lang import impl

ARCHS = {"cpu": ti.cpu, "gpu": ti.gpu, "cuda": ti.cuda, "vulkan": ti.vulkan, "metal": ti.metal}
# set (by tests/conftest.py): kernels compiled without Taichi's advanced IR optimisations, which cost compile time
# and save step time; the same code, f32 results within round-off
QUICK_COMPILE = "TAICHI_SPH_QUICK_COMPILE"
# the offline cache's size before Taichi evicts its least recently used quarter: a step kernel takes about 1 MB
# there, so Taichi's default, 100 MB, holds about a hundred (the test suite compiles more); the user's
# TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES, where set, wins
CACHE_BYTES = 1 << 30


class BackendError(RuntimeError):
    """The asked-for backend cannot run this case (absent, or without what the case needs)."""


def has_f64() -> bool:
    """The running Taichi backend computes in 64-bit floats."""
    return _has_f64(impl.current_cfg().arch)


def _has_f64(arch) -> bool:
    return bool(ti._lib.core.is_extension_supported(arch, ti._lib.core.Extension.data64))


def init(arch: str, precision: str) -> None:
    """ti.init on ``arch``; a backend that is not there, or f64 where the backend has none, is a BackendError."""
    gc.collect()  # a previous run's fields (say, held by a traceback) must go while their runtime still exists
    wanted = ARCHS[arch]
    for _ in range(2):
        # fast_math off without f64: the compensated sums must not be reassociated
        exact = wanted != ti.gpu and not _has_f64(wanted)
        ti.init(
            arch=wanted,
            default_fp=ti.f64 if precision == "f64" else ti.f32,
            offline_cache=True,
            log_level=ti.ERROR,
            fast_math=not exact,
            advanced_optimization=not os.environ.get(QUICK_COMPILE),
            **cache_size(),
        )
        got = impl.current_cfg().arch
        if wanted != ti.gpu or _has_f64(got):
            break
        wanted = got  # gpu found a backend without f64: again, with fast_math off
    if arch != "cpu" and got == ti.cpu:
        raise BackendError(f"arch {arch}: no such backend on this machine (Taichi fell back to the CPU); use arch: cpu")
    if precision == "f64" and not has_f64():
        raise BackendError(
            f"precision f64: the {got.name} backend has no 64-bit floats; use precision: f32 (or arch: cpu)"
        )


def cache_size() -> dict:
    """ti.init's offline-cache size, unless the environment sets it."""
    return (
        {} if os.environ.get("TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES") else {"offline_cache_max_size_of_files": CACHE_BYTES}
    )


def on_cpu() -> bool:
    """The running Taichi backend is the CPU."""
    return impl.current_cfg().arch == ti.cpu


@dataclass
class LoopPolicy:
    """How loops run, from their size and the backend: the CPU tuning, in one place (``POLICY``).

    - ``serial_below``: below it the light loops of a step (kicks, drifts, sort, reorder) run serially on the
      calling thread of the CPU backend, where a parallel loop costs a thread-pool round trip whatever its size
      (tools/bench.py). On a GPU backend no loop runs serially: one GPU thread is slow, and Mesa's software Vulkan
      (lavapipe) ends every loop of a shader invocation after 65 535 iterations in all
      (LP_MAX_TGSI_LOOP_ITERATIONS), with no error.
    - ``buffer_max``: the largest neighbour buffer kept on the stack (CPU only: ``neighbors.py``).
    - ``branchless``: a scan calls a body marked ``everywhere`` for every candidate, with no branch on the
      distance; False: for the neighbours only, as any other body (the reference the marks are tested against).
    - ``list_max_bytes``: the largest neighbour list kept from the force pass for the next density pass (CPU, with
      a buffer: ``neighbors.py``), which then reads the list in place of a scan of every candidate; 0: never.
    """

    serial_below: int = 30000
    buffer_max: int = 256
    branchless: bool = True
    list_max_bytes: int = 1 << 30

    def serial(self, n: int) -> bool:
        """A light loop over n elements runs serially (``ti.loop_config(serialize=serial(n))``)."""
        return on_cpu() and n < self.serial_below

    def buffered(self, capacity: int) -> bool:
        """A neighbour buffer of ``capacity`` entries is kept."""
        return on_cpu() and capacity <= self.buffer_max

    def listed(self, n: int, capacity: int) -> bool:
        """The neighbours of n particles, ``capacity`` a particle, are kept from one pass for the next."""
        return on_cpu() and 4 * n * capacity <= self.list_max_bytes

    def everywhere(self, body) -> bool:
        """The scans call ``body`` for every candidate."""
        return self.branchless and getattr(body, "everywhere", False)

    def vanishing(self, body) -> bool:
        """A list's traversal calls ``body`` for every listed neighbour, the skin beyond the support included."""
        return self.branchless and (getattr(body, "vanishing", False) or getattr(body, "everywhere", False))


POLICY = LoopPolicy()


def chunk_length(n: int) -> int:
    """The length of the chunks a scan over n elements runs in: about sqrt(n), so that the serial pass over the
    chunks and each chunk's pass stay far below lavapipe's 65 535 iterations (n up to 4e9)."""
    return max(1, int(math.sqrt(n)))
