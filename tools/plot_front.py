"""Dam-break front of a run against Martin & Moyce 1952 and Koshizuka & Oka 1996: RUN_DIR/front.png.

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

from taichi_sph.output import read_csv  # noqa: E402
from taichi_sph.references import KOSHIZUKA_OKA_FRONT, MARTIN_MOYCE_FRONT, front_reference  # noqa: E402


def plot(run: Path) -> Path:
    front = read_csv(run / "front.csv")
    metrics = json.loads((run / "metrics.json").read_text())
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(front["T"], front["Z"], "-", color="C0",
            label=f"taichi-sph, {metrics['viscous_model']}, dx = {metrics['dx']:.3g} m")
    for path, marker, label in ((MARTIN_MOYCE_FRONT, "o", "Martin & Moyce 1952"),
                                (KOSHIZUKA_OKA_FRONT, "s", "Koshizuka & Oka 1996")):
        T, Z = front_reference(path)
        ax.plot(T, Z, marker, mfc="none", color="k" if marker == "o" else "C3", label=label)
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_xlim(0, max(3.5, front["T"].max()))
    ax.set_ylim(1, 4.2)
    if metrics.get("front_error_mean") is not None:
        ax.set_title(f"mean error vs Martin & Moyce (T <= 2.5): {100 * metrics['front_error_mean']:.1f} %")
    ax.grid(alpha=0.3)
    ax.legend()
    return save(fig, run / "front.png")


if __name__ == "__main__":
    main(plot, __doc__)
