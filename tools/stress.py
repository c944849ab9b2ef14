"""Numerical stability on the hard cases (cases/stress_*.yaml): each run to its end, one table.

    python tools/stress.py [--only NAME ...] [--out report/stress]

Prints case, model, variant, steps, wall s, energy-budget closure, outcome (ok, or the blow-up message). A run
that blows up must be stopped by the detection (NaN, density band, domain, wall crossing, dt collapse); a wrong
result that nothing reports is the one outcome not allowed, so the Poiseuille variants also print their error.
"""

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_sph.case import load as load_case  # noqa: E402
from taichi_sph.runner import SimulationError, run  # noqa: E402

RUNS = [  # (case, variant label, overrides)
    ("stress_dam_break_alpha", "", []),
    ("stress_dam_break_mg", "", []),
    ("stress_taylor_green_re1000", "shifting", []),
    ("stress_taylor_green_re1000", "no shifting", ["shifting.type=none"]),
    ("stress_taylor_green_re10000", "shifting", []),
    ("stress_taylor_green_re10000", "no shifting", ["shifting.type=none"]),
    ("stress_acoustic_mach05", "", []),
    ("stress_poiseuille_re001", "dt at the viscous limit", []),
    ("stress_poiseuille_re001", "2x that dt", ["time.viscous_factor=0.25"]),
    ("stress_poiseuille_re001", "4x that dt", ["time.viscous_factor=0.5"]),
    ("stress_standing_wave_morris", "H/dx = 20", []),
]
EXTRA = ("profile_error_final", "decay_rate_relative_error", "l1_velocity_error")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+")
    ap.add_argument("--out", default="report/stress")
    args = ap.parse_args()
    print(f"{'case':30s} {'model':17s} {'variant':24s} {'steps':>6s} {'wall s':>7s} {'closure':>9s}  outcome")
    for case, variant, overrides in RUNS:
        if args.only and case not in args.only:
            continue
        cfg = load_case(ROOT / "cases" / f"{case}.yaml", overrides + ["output.frame_interval=null"])
        folder = Path(args.out) / f"{case}_{variant.replace(' ', '_').replace('/', '') or 'run'}"
        try:
            m = run(cfg, folder, overwrite=True, echo=lambda *a: None).metrics
            outcome = "ok" + "".join(f", {k} = {m[k]:.3g}" for k in EXTRA if k in m)
        except SimulationError as err:
            m = json.loads((folder / "metrics.json").read_text())
            outcome = f"STOPPED: {str(err).split('; run stopped')[0]}"
        print(
            f"{case:30s} {cfg.viscosity.model:17s} {variant:24s} {m['steps']:6d} {m['wall_s']:7.1f} "
            f"{m.get('energy_budget_closure', float('nan')):9.3g}  {outcome}",
            flush=True,
        )


if __name__ == "__main__":
    main()
