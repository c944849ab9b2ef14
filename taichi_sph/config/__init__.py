"""Case configuration: typed dataclasses (``schema``), YAML loading with ``extends`` and ``--set`` overrides
(``loading``), conversion that names the key path of every error (``convert``, ``expressions``), the physical
checks (``checks``) and README's key table (``reference``).

Numbers may be written as arithmetic on the case's ``params`` (``hi: ["4*a", "3*a"]``), so one
``--set params.a=0.0572`` rescales a whole geometry.
"""

from .checks import validate  # noqa: F401
from .convert import convert  # noqa: F401
from .expressions import evaluate  # noqa: F401
from .loading import apply_override, dump, from_raw, load_raw, parse, to_dict  # noqa: F401
from .reference import reference_markdown, reference_rows  # noqa: F401
from .schema import CaseConfig, ConfigError  # noqa: F401
