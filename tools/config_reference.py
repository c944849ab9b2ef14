"""README's generated tables: the case keys (from the config types, taichi_sph/config/schema.py), the viscous terms,
the pressure-gradient forms and the density-diffusion terms (from their registries, taichi_sph/viscosity/,
taichi_sph/forces/ and taichi_sph/diffusion/).

    python tools/config_reference.py           # print the tables
    python tools/config_reference.py --write   # replace them in README.md
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_sph import diffusion, forces  # noqa: E402
from taichi_sph.config import reference_markdown  # noqa: E402
from taichi_sph.viscosity import model_table  # noqa: E402

TABLES = {"case-keys": reference_markdown, "viscous-terms": model_table, "pressure-forms": forces.pressure_table,
          "diffusion-terms": diffusion.table}


def markers(name: str):
    return f"<!-- {name}:start (tools/config_reference.py --write) -->", f"<!-- {name}:end -->"


def readme_with_table(text: str) -> str:
    for name, table in TABLES.items():
        start, end = markers(name)
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        text = f"{head}{start}\n{table()}\n{end}{tail}"
    return text


if __name__ == "__main__":
    if "--write" in sys.argv:
        readme = ROOT / "README.md"
        readme.write_text(readme_with_table(readme.read_text()))
        print(f"updated {readme}")
    else:
        for table in TABLES.values():
            print(table(), end="\n\n")
