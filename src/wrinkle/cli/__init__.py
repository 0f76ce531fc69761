"""The ``wrinkle`` command line: one verb per task, each a call of a library function and
its output (JSON on stdout, netCDF / Markdown / figures to the named files). The parser,
the option checks and ``main`` are in :mod:`.core`; the verbs, by stage, in :mod:`.analytic`,
:mod:`.fe`, :mod:`.path`, :mod:`.search` (Fig 9's search) and :mod:`.report` (importing them
declares them)."""

from wrinkle.cli import analytic, fe, path, report, search  # noqa: F401 (declares the verbs)
from wrinkle.cli.core import VERBS, build_parser, main, parse, preflight, vars_config

__all__ = ["VERBS", "build_parser", "main", "parse", "preflight", "vars_config"]
