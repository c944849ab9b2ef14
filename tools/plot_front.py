"""Dam-break front of a run against Martin & Moyce 1952 and Koshizuka & Oka 1996, and its height gauges scored
against Martin & Moyce's residual column (``reference: martin_moyce``): RUN_DIR/front.png.

    python tools/plot_front.py RUN_DIR [RUN_DIR ...]      (needs matplotlib: pip install -e ".[plots]")
"""

import json
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from figures import main, save  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from taichi_sph.case import load as load_case  # noqa: E402
from taichi_sph.output import read_csv  # noqa: E402
from taichi_sph.resolved import fluid_span  # noqa: E402
from taichi_sph.references import (  # noqa: E402
    KOSHIZUKA_OKA_FRONT,
    MARTIN_MOYCE_FRONT,
    MARTIN_MOYCE_HEIGHT,
    front_reference,
)


def plot(run: Path) -> Path:
    front = read_csv(run / "front.csv")
    metrics = json.loads((run / "metrics.json").read_text())
    scored = [k.removesuffix("_height_error_mean") for k in metrics if k.endswith("_height_error_mean")]
    fig, axes = plt.subplots(1, 1 + bool(scored), figsize=(6 * (1 + bool(scored)), 4.5), squeeze=False)
    ax = axes[0, 0]
    ax.plot(
        front["T"],
        front["Z"],
        "-",
        color="C0",
        label=f"taichi-sph, {metrics['viscous_model']}, dx = {metrics['dx']:.3g} m",
    )
    for path, marker, label in (
        (MARTIN_MOYCE_FRONT, "o", "Martin & Moyce 1952"),
        (KOSHIZUKA_OKA_FRONT, "s", "Koshizuka & Oka 1996"),
    ):
        T, Z = front_reference(path)
        ax.plot(T, Z, marker, mfc="none", color="k" if marker == "o" else "C3", label=label)
    ax.set_xlabel(r"$T = n\,t\,\sqrt{g/a}$ ($= t\,\sqrt{2g/a}$ for $n^2 = 2$)")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_xlim(0, max(3.5, front["T"].max()))
    ax.set_ylim(1, 4.2)
    if metrics.get("front_error_mean") is not None:
        ax.set_title(f"mean error vs Martin & Moyce (T <= 2.5): {100 * metrics['front_error_mean']:.1f} %")
    ax.grid(alpha=0.3)
    ax.legend()
    if scored:
        residual_column(axes[0, 1], run, scored, metrics)
    return save(fig, run / "front.png")


def residual_column(ax, run: Path, gauges, metrics) -> None:
    """Height gauges scored against Martin & Moyce's residual column: H / (n^2 a) against t sqrt(g / a)."""
    cfg = load_case(run / "config.yaml")
    a, g = cfg.probes.front.a, float(np.linalg.norm(cfg.gravity))
    bottom, top = fluid_span(cfg, 1)
    column = top - bottom
    height = read_csv(run / "height.csv")
    for name in gauges:
        ax.plot(
            height["t"] * np.sqrt(g / a),
            (height[name] - bottom) / column,
            "-",
            label=f"taichi-sph {name}: mean error {100 * metrics[f'{name}_height_error_mean']:.1f} %",
        )
    table = read_csv(MARTIN_MOYCE_HEIGHT)
    ax.plot(table["tau"], table["H"], "o", mfc="none", color="k", label="Martin & Moyce 1952")
    ax.set_xlabel(r"$t\,\sqrt{g/a}$")
    ax.set_ylabel(r"$H / (n^2 a)$ at the back wall")
    ax.grid(alpha=0.3)
    ax.legend()


if __name__ == "__main__":
    main(plot, __doc__)
