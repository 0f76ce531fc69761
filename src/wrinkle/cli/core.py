"""The ``wrinkle`` command line: thin argument parsing -> library call -> JSON / netCDF.

JSON goes to stdout, logs to stderr; lengths are in units of h_f. Bad arguments give one line
naming the option and the allowed range, and exit status 2; no output file is written.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.fe.families import MEMBERS, discretisation
from wrinkle.options import QUANTITIES, converter, option

log = logging.getLogger("wrinkle")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        self.exit(2, f"{self.prog}: error: {message}\n")


def dent_layout(text):
    """``--layout 0,4,7``: dent positions in wavelengths (finite, >= 0)."""
    try:
        pos = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--layout must be comma-separated positions (e.g. 0,4,7), got {text!r}"
        ) from None
    if not all(math.isfinite(p) and p >= 0 for p in pos):
        raise argparse.ArgumentTypeError(f"--layout positions must be finite and >= 0, got {text}")
    return pos


def _range_spec(text):
    """``start:stop:num`` (linear) -> array."""
    try:
        a, b, n = text.split(":")
        a, b, n = float(a), float(b), int(n)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--kh must be start:stop:num (e.g. 0.01:3:200), got {text!r}"
        ) from None
    n_max = QUANTITIES["count"].hi
    if not (math.isfinite(a) and math.isfinite(b) and 0 <= a < b and 2 <= n <= n_max):
        raise argparse.ArgumentTypeError(
            f"--kh needs finite 0 <= start < stop and 2 <= num <= {n_max:g}, got {text}"
        )
    return np.linspace(a, b, n)


def _floats(quantity, flag):
    """Comma-separated values of one declared quantity (at least one)."""
    conv = converter(quantity, flag)

    def parse(text):
        out = [conv(t) for t in text.split(",") if t.strip()]
        if not out:
            raise argparse.ArgumentTypeError(f"needs at least one value, got {text!r}")
        return out

    return parse


def _emit(obj, as_json):
    if as_json:
        print(json.dumps(obj, default=_jsonable))
    else:
        for k, v in obj.items():
            print(f"{k:>16s}: {v}")


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(type(x))


def _clean(d):
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def _config_arg(args):
    return json.loads(args.config) if getattr(args, "config", None) else vars_config(args)


def _save(ds, args, runtime_s=None):
    """Write a verb's dataset to ``--out`` with the resolved arguments as provenance."""
    from wrinkle import io

    rt = ds.attrs.get("runtime_s") if runtime_s is None else runtime_s
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=rt)


def vars_config(args):
    return {
        k: v
        for k, v in vars(args).items()
        if k not in ("func", "json", "verbose", "bilayer") and not callable(v)
    }


# --- the verbs' options -----------------------------------------------------------------------
# Each verb is declared by :func:`verb` above the function that runs it (its name, help and
# options); :func:`build_parser` assembles the parser from these declarations. An option typed
# by a declared quantity (wrinkle.options.QUANTITIES) takes its converter and range from there.

MU_RATIO = option("--mu-ratio", "mu_ratio", required=True, help="mu_f/mu_s (> 0)")
GROWTH_RATIO = option("--growth-ratio", "growth_ratio", required=True, help="g_s/g_f (>= 0)")
NU = option("--nu", "nu", default=0.49)  # help: the declared quantity's
#: the bilayer of a verb that computes one point (mu_f/mu_s, g_s/g_f, nu)
BILAYER = (MU_RATIO, GROWTH_RATIO, NU)
OUT = option("--out", required=True)
OUT_OPTIONAL = option("--out", default=None, help="netCDF output (optional)")
CONFIG = option("--config")
WIDTH = option("--width-over-lcrw", "width_over_lcrw", required=True)
DEPTH = option("--depth-over-lcrw", "depth_over_lcrw", default=30.0)
MESH = option("--mesh", "mesh_level", default=None, help="mesh level 0-4")
DEGREE = option(
    "--degree",
    "element_degree",
    default=None,
    help="FE element degree p (default 3, the 16-node element)",
)
DISCRETISATION = option(
    "--discretisation",
    choices=tuple(MEMBERS),
    default=None,
    help="a named discretisation (mesh and element degree) of the refinement families' "
    "catalogue, e.g. 3p3 (16-node, level 3) or wave6p5 (p = 5, 6 elements per wavelength); "
    "instead of --mesh / --degree",
)
#: how every FE verb names its discretisation: a mesh level and a degree, or a catalogue name
FE_DISCRETISATION = (MESH, DEGREE, DISCRETISATION)
WORKERS = option("--workers", "workers", default=2)
MAX_DEPTH = option("--max-depth", "max_depth")
MU_MIN = option("--mu-min", "mu_ratio")
MU_MAX = option("--mu-max", "mu_ratio")
RG_MIN = option("--rg-min", "growth_ratio")
RG_MAX = option("--rg-max", "growth_ratio")
NUM = option("--num", "count")
PAPER_VALUES = option("--paper-values", required=True)
OUT_MD = option("--out-md", required=True)
OUT_NC = option("--out-nc", required=True)
STEM = option("--stem", required=True)
LEVELS = option("--levels", "mesh_level", nargs="+")


@dataclass(frozen=True)
class Verb:
    """A verb of the command line: its name, help, options and the function that runs it."""

    name: str
    help: str
    options: tuple
    run: object


#: the declared verbs, in the order of ``wrinkle --help``
VERBS: dict[str, Verb] = {}


def verb(name, help_, *options):
    """Declare the decorated function as verb ``name`` with ``options`` (each an
    :class:`~wrinkle.options.Option`, or a tuple of them)."""
    flat = []
    for o in options:
        flat.extend(o if isinstance(o, tuple) else (o,))

    def register(run):
        if name in VERBS:
            raise ValueError(f"verb {name!r} declared twice")
        VERBS[name] = Verb(name, help_, tuple(flat), run)
        return run

    return register


class _VersionAction(argparse.Action):
    """``--version``: the package version and the git commit (looked up only when asked)."""

    def __init__(self, option_strings, dest, **kw):
        super().__init__(option_strings, dest, nargs=0, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        from wrinkle import __version__
        from wrinkle.io import git_commit

        print(f"wrinkle {__version__} (git {git_commit()})")
        parser.exit(0)


class _Elapsed(logging.Formatter):
    """``2026-12-17 02:53:19 +12.3s INFO wrinkle.path.explore: ...``: time stamp and the time
    since the command started, for the progress of long jobs."""

    def format(self, record):
        record.elapsed = f"+{record.relativeCreated / 1000:.1f}s"
        return super().format(record)


def _setup_logging(args):
    level = logging.DEBUG if args.verbose else logging.WARNING if args.quiet else logging.INFO
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(
        _Elapsed("%(asctime)s %(elapsed)s %(levelname)s %(name)s: %(message)s", "%H:%M:%S")
    )
    root = logging.getLogger()
    root.handlers[:] = [handler]
    root.setLevel(level)


#: help of the options that are not declared quantities (a declared one takes its help from
#: wrinkle.options.QUANTITIES)
HELP = {
    "out": "output netCDF file",
    "out_md": "output Markdown file",
    "out_nc": "output netCDF file",
    "stem": "output path without extension (PDF and PNG are written)",
    "config": "the resolved config (JSON) stored as provenance",
    "json": "JSON on stdout",
    "paper_values": "the paper's numbers (reference/paper_values.yaml)",
}


def _fill_help(parser):
    """Every option gets a help text and shows its default."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for sp in sub.choices.values():
        sp.formatter_class = argparse.ArgumentDefaultsHelpFormatter
        for a in sp._actions:
            if a.help is None:
                name = getattr(a.type, "__name__", "")
                a.help = HELP.get(a.dest) or (
                    QUANTITIES[name].help if name in QUANTITIES else a.dest.replace("_", " ")
                )


def build_parser():
    """The parser of every declared verb (:data:`VERBS`), each with ``--json``."""
    p = _Parser(prog="wrinkle", description=__doc__.splitlines()[0])
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging on stderr")
    p.add_argument("-q", "--quiet", action="store_true", help="warnings and errors only")
    p.add_argument("--version", action=_VersionAction, help="version and git commit, then exit")
    sub = p.add_subparsers(dest="verb", required=True, parser_class=_Parser)
    for v in VERBS.values():
        s = sub.add_parser(v.name, help=v.help, description=v.help)
        s.set_defaults(func=v.run)
        s.add_argument("--json", action="store_true", help="JSON on stdout")
        for o in v.options:
            o.add_to(s)
    _fill_help(p)
    return p


#: arguments naming files a verb writes / reads (checked before any computation)
OUTPUT_ARGS = ("out", "out_md", "out_nc", "stem")
INPUT_FILE_ARGS = (
    "paper_values",
    "modes",
    "critical",
    "c1",
    "path",
    "report",
    "readme",
    "states",
    "seed",
    "exploration",
)
INPUT_LIST_ARGS = (
    "inputs",
    "fe",
    "members",
    "parts",
)  # paths, or key=path[,path...] (verify; may be empty)


def _unwritable(path) -> str | None:
    """Why ``path`` cannot be written (``None`` if it can): empty, a directory, or no
    writable directory to create it in."""

    if not str(path).strip():
        return "empty path"
    p = Path(path)
    if p.is_dir():
        return "is a directory"
    parent = p.parent
    while not parent.exists():
        if parent == parent.parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        return f"{parent} is not a directory"
    try:  # a probe file, not os.access: root passes access() where the file system refuses
        fd, probe = tempfile.mkstemp(prefix=".wrinkle-probe.", dir=parent)
    except OSError as exc:
        return f"{parent} is not writable: {exc.strerror}"
    os.close(fd)
    os.unlink(probe)
    return None


def preflight(args) -> str | None:
    """One line naming the first option whose file cannot be read or written, else None:
    checked before computing, so that a bad path costs nothing and leaves nothing behind."""

    for name in OUTPUT_ARGS:
        value = getattr(args, name, None)
        if value is not None and (why := _unwritable(value)):
            return f"--{name.replace('_', '-')} {value!r}: cannot write ({why})"
    for name in INPUT_FILE_ARGS:
        value = getattr(args, name, None)
        if isinstance(value, str) and not Path(value).is_file():
            return f"--{name.replace('_', '-')} {value!r}: no such file"
    for name in INPUT_LIST_ARGS:
        value = getattr(args, name, None)
        for item in [value] if isinstance(value, str) else value or []:
            if args.verb == "verify" and "=" in item:
                paths = [q for q in item.split("=", 1)[1].split(",") if q]
            else:
                paths = [item]
            for path in paths:
                if not Path(path).is_file():
                    opt = "inputs" if name == "inputs" else f"--{name}"
                    return f"{opt}: {path!r}: no such file"
    bench = getattr(args, "benchmarks", None)
    if isinstance(bench, str) and not Path(bench).is_dir():
        return f"--benchmarks {bench!r}: no such directory"
    return None


#: option pairs that must be ordered (``lo < hi``)
ORDERED = (("mu_min", "mu_max"), ("rg_min", "rg_max"), ("lo", "hi"))


def inconsistent(args) -> str | None:
    """One line for options that are each valid but not together (a reversed range, one
    member with a family's output)."""
    if getattr(args, "member", None) is not None:
        if args.verb == "search-states" and args.members:
            return "--member runs one member (its JSON on stdout): not with --members"
        if args.verb != "search-states" and (args.out or args.members):
            return "--member runs one member (its JSON on stdout): not with --out or --members"
    elif getattr(args, "seed", None) is not None:
        return "--seed: only with --member (a member's run)"
    if getattr(args, "discretisation", None) is not None:
        given = dict(next(o for o in VERBS[args.verb].options if o.flag == "--mesh").kw)
        if args.mesh != given.get("default") or getattr(args, "degree", None) is not None:
            return "--discretisation names the mesh and the degree: not with --mesh or --degree"
    for lo, hi in ORDERED:
        a, b = getattr(args, lo, None), getattr(args, hi, None)
        if a is not None and b is not None and not a < b:
            return f"--{lo.replace('_', '-')} ({a:g}) must be < --{hi.replace('_', '-')} ({b:g})"
    return None


def production_unless_named(args):
    """Name the production discretisation (:data:`wrinkle.fe.families.PRODUCTION`) on
    ``args`` where none of ``--mesh`` / ``--degree`` / ``--discretisation`` is given: the
    post-critical verbs' default, converged after B1 without knowing the mesh levels.
    Returns ``args``."""
    from wrinkle.fe.families import PRODUCTION

    if args.discretisation is None and args.mesh is None and args.degree is None:
        args.discretisation = PRODUCTION
    return args


def fe_discretisation(args, default_level=None):
    """``(mesh level, element degree)`` of an FE verb: ``--discretisation``'s catalogue member
    (its :class:`~wrinkle.fe.mesh.MeshLevel` and degree), else ``--mesh`` (``default_level``
    where None, the library's default where that is None too) and ``--degree`` (3 where
    None)."""
    from wrinkle.fe.element import DEFAULT_DEGREE
    from wrinkle.fe.mesh import DEFAULT_LEVEL

    if getattr(args, "discretisation", None) is not None:
        m = discretisation(args.discretisation)
        return m.level, m.degree
    level = args.mesh if args.mesh is not None else default_level
    return (DEFAULT_LEVEL if level is None else level), (args.degree or DEFAULT_DEGREE)


def parse(argv=None):
    """The checked arguments of ``argv``: a bad option, an unusable file or an inconsistent
    pair gives one line and exit status 2 (SystemExit) before anything is computed."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if why := inconsistent(args) or preflight(args):
        parser.exit(2, f"wrinkle {args.verb}: error: {why}\n")
    if all(hasattr(args, k) for k in ("mu_ratio", "growth_ratio", "nu")):
        # the one bilayer object the verb passes down (its values already range-checked)
        args.bilayer = Bilayer(args.mu_ratio, args.growth_ratio, args.nu)
    return args


def main(argv=None):
    args = parse(argv)
    _setup_logging(args)
    from wrinkle.analytic.critical import CriticalStateError
    from wrinkle.bloch.wrinkle import BlochError
    from wrinkle.continuation.problem import SolveError
    from wrinkle.errors import InputError
    from wrinkle.fe.eigen import EigenError
    from wrinkle.fe.linalg import FactorisationError

    try:
        out = args.func(args)
    except InputError as exc:
        print(f"wrinkle {args.verb}: error: {exc}", file=sys.stderr)
        return 2
    except (
        BlochError,
        CriticalStateError,
        EigenError,
        FactorisationError,
        SolveError,
        ValueError,
    ) as exc:
        print(f"wrinkle {args.verb}: error: {exc}", file=sys.stderr)
        return 1
    _emit(out, getattr(args, "json", False))
    return 0
