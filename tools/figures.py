"""What the run plots share: saving a figure into a run folder, and the command line over run folders."""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(plot, doc: str) -> None:
    """``plot(run_dir)`` for every run folder on the command line."""
    if len(sys.argv) < 2:
        sys.exit(doc)
    for arg in sys.argv[1:]:
        print(plot(Path(arg)))
