"""Wall-condition registry: ``walls.slip`` in a case names one module here, the velocity the viscous terms see at
wall particles (Adami, Hu & Adams 2012; ``walls.py`` extrapolates the fluid's velocity v_f~ to each wall particle).
A module has:

- ``MEANING``: its line of the guide's table;
- ``NORMALS``: whether it needs the wall's normal n (``walls.WallNormals``, from the geometry);
- ``CONTINUED``: whether it needs v_c, the fluid's velocity continued into the wall to the wall particle
  (``walls.py``; needs ``NORMALS``);
- ``sees(term) -> bool``: whether a viscous term (``viscosity/base.py``) interacts with these walls;
- ``dummy(v_wall, v_fluid, n, v_continued)``: a ``ti.func``, the dummy velocity v~_w of a wall particle moving at
  v_wall.

The schema's choices and the guide's table are derived from this one line.
"""

from ..viscosity import ADDONS as VISCOUS_ADDONS
from ..viscosity import REGISTRY as VISCOUS_MODELS
from . import free_slip, no_slip, no_slip_extrapolated

REGISTRY = {"no_slip": no_slip, "free_slip": free_slip, "no_slip_extrapolated": no_slip_extrapolated}


def table() -> str:
    """The guide's table of wall conditions, with the viscous terms that see each."""
    terms = {name: m.Model for name, m in {**VISCOUS_MODELS, **VISCOUS_ADDONS}.items() if m.Model is not None}
    lines = ["| `walls.slip` | the dummy velocity the viscous terms see | terms it acts on |", "|---|---|---|"]
    for name, module in REGISTRY.items():
        seen = ", ".join(f"`{term}`" for term, cls in terms.items() if module.sees(cls))
        lines.append(f"| `{name}` | {module.MEANING} | {seen} |")
    return "\n".join(lines)
