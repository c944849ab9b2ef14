"""Speed against error: sweep resolution x viscous model for a case; CSV and a log-log plot of error against wall
time and against particle count, one line per model.

    python tools/speed_vs_error.py [--case taylor_green standing_wave poiseuille] [--models morris ...]
                                   [--resolutions 20 30 50] [--out report/speed_vs_error]

Defaults: Taylor-Green (L1 velocity error at t = 2, shifting on) over nx = 20, 30, 50 and the standing wave
(energy-decay rate error) over H/dx = 20, 30, 40, each for Morris, Monaghan-Gingold and the artificial viscosity
with the same nu (alpha = 2 (n + 2) nu / (h c0)); Poiseuille (steady profile error) on request.
"""

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_sph.case import load as load_case  # noqa: E402
from taichi_sph.runner import run  # noqa: E402

SWEEPS = {  # case: (resolution param, default resolutions, error metric, nu expression, extra overrides)
    "taylor_green": ("nx", [20, 30, 50], "l1_velocity_error", "U * L / Re", []),
    "poiseuille": ("ny", [10, 20, 40], "profile_error_final", "nu", []),
    "standing_wave": ("H_over_dx", [20, 30, 40], "energy_decay_relative_error", "nu", []),
}
DEFAULT_CASES = ["taylor_green", "standing_wave"]


def viscosity(model: str, nu: str, dim: int) -> str:
    if model == "artificial":  # the same nu: alpha = 2 (n + 2) nu / (h c0), h = h_over_dx dx
        return f"viscosity={{model: artificial, alpha: 2 * {dim + 2} * ({nu}) / (HDX * DX * C0)}}"
    return f"viscosity={{model: {model}, nu: {nu}}}"


def sweep(case: str, models, resolutions, out: Path):
    param, default, metric, nu, extra = SWEEPS[case]
    rows = []
    for model in models:
        for res in resolutions or default:
            base = load_case(ROOT / "cases" / f"{case}.yaml", [f"params.{param}={res}"])
            visc = (
                viscosity(model, nu, base.dim)
                .replace("HDX", f"{base.kernel.h_over_dx}")
                .replace("DX", f"{base.dx}")
                .replace("C0", f"{base.fluid.c0}")
            )
            cfg = load_case(
                ROOT / "cases" / f"{case}.yaml", [f"params.{param}={res}", visc, "output.frame_interval=null"] + extra
            )
            result = run(cfg, out / "runs" / f"{case}_{model}_{res}", overwrite=True, echo=lambda *a: None)
            m = result.metrics
            row = {
                "case": case,
                "model": model,
                "resolution": res,
                "particles": m["particles"],
                "steps": m["steps"],
                "wall_s": m["wall_s"],
                "particle_steps_per_s": m["particle_steps_per_s"],
                "error": m.get(metric),
                "metric": metric,
            }
            rows.append(row)
            print(
                f"{case:14s} {model:18s} {param} = {res:<5d} N = {row['particles']:<7d} "
                f"{metric} = {row['error']:.4g}  wall {row['wall_s']:.1f} s",
                flush=True,
            )
    return rows


def plot(case: str, rows, out: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for model in dict.fromkeys(r["model"] for r in rows):
        mine = [r for r in rows if r["model"] == model]
        for ax, key in zip(axes, ("wall_s", "particles")):
            ax.loglog([r[key] for r in mine], [r["error"] for r in mine], "o-", label=model)
    axes[0].set_xlabel("wall time (s, 2-core CPU)")
    axes[1].set_xlabel("particles")
    for ax in axes:
        ax.set_ylabel(rows[0]["metric"])
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    fig.suptitle(f"{case}: error against cost")
    fig.tight_layout()
    path = out / f"{case}.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", nargs="+", default=DEFAULT_CASES, choices=list(SWEEPS))
    ap.add_argument("--models", nargs="+", default=["morris", "monaghan_gingold", "artificial"])
    ap.add_argument("--resolutions", type=int, nargs="+")
    ap.add_argument("--out", default="report/speed_vs_error")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for case in args.case:
        rows = sweep(case, args.models, args.resolutions, out)
        with open(out / f"{case}.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        print(f"{out / f'{case}.csv'}, {plot(case, rows, out)}")


if __name__ == "__main__":
    main()
