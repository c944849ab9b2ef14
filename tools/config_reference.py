"""README's case-key reference, generated from the config types (taichi_sph/config.py).

    python tools/config_reference.py           # print the table
    python tools/config_reference.py --write   # replace the table in README.md
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_sph.config import reference_markdown  # noqa: E402

START, END = "<!-- case-keys:start (tools/config_reference.py --write) -->", "<!-- case-keys:end -->"


def readme_with_table(text: str) -> str:
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{START}\n{reference_markdown()}\n{END}{tail}"


if __name__ == "__main__":
    if "--write" in sys.argv:
        readme = ROOT / "README.md"
        readme.write_text(readme_with_table(readme.read_text()))
        print(f"updated {readme}")
    else:
        print(reference_markdown())
