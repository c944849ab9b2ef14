"""Benchmark (not a test): particle-steps/s of the 2-D dam break and the split of a step between its parts.

    python tools/bench.py [--particles 1e5] [--steps 20] [--repeats 3] [--arch cpu|gpu] [--h-over-dx 2]

Median of the repeats after a warm-up; the JIT compile and warm-up time are printed apart.
"""
import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import taichi as ti

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_sph import config  # noqa: E402
from taichi_sph.runner import make_solver  # noqa: E402


def resolution_for(particles: float, h_over_dx: float) -> int:
    """a/dx giving about ``particles`` in the dam break (fluid 2 (a/dx)^2, walls ~4a+6a long, 2 h/dx layers)."""
    layers = math.ceil(2 * h_over_dx)
    n = 10
    while 2 * n * n + layers * 10 * n < particles:
        n += 1
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=float, default=1e5)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--arch", choices=["cpu", "gpu"], default="cpu")
    ap.add_argument("--h-over-dx", type=float, default=2.0)
    args = ap.parse_args()
    n = resolution_for(args.particles, args.h_over_dx)
    cfg = config.load(ROOT / "cases" / "dam_break.yaml",
                      [f"params.a_over_dx={n}", f"kernel.h_over_dx={args.h_over_dx}", f"arch={args.arch}"])
    start = time.perf_counter()
    scene, solver = make_solver(cfg)
    for _ in range(3):
        solver.step()
    ti.sync()
    warm = time.perf_counter() - start
    total = len(scene.pos)
    rates, splits = [], []
    for _ in range(args.repeats):
        ti.sync()
        t0 = time.perf_counter()
        for _ in range(args.steps):
            solver.step()
        ti.sync()
        rates.append(total * args.steps / (time.perf_counter() - t0))
    solver.profile = {}
    for _ in range(args.steps):
        solver.step()
    split = solver.profile
    busy = sum(split.values())
    print(f"2-D dam break, a/dx = {n}, h = {args.h_over_dx:g} dx, {total} particles ({scene.n_fluid} fluid), "
          f"arch {args.arch}")
    print(f"start-up (scene, fields, JIT compile or cache load, 3 steps): {warm:.2f} s")
    print(f"particle-steps/s: median {statistics.median(rates):.3g} of {args.repeats} x {args.steps} steps "
          f"(min {min(rates):.3g}, max {max(rates):.3g})")
    print("split of a step (synchronised timing, " + f"{1e3 * busy / args.steps:.1f} ms a step):")
    for part, seconds in sorted(split.items(), key=lambda kv: -kv[1]):
        print(f"  {part:11s} {100 * seconds / busy:5.1f} %  {1e3 * seconds / args.steps:7.2f} ms")


if __name__ == "__main__":
    main()
