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
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.options import QUANTITIES, converter, option
from wrinkle.path.families import FAMILIES, MEMBERS
from wrinkle.path.span import GROWTH_MAX, GROWTH_MAX_FACTOR, growth_span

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


# --- verbs ----------------------------------------------------------------------------------
@verb("critical", "exact critical state of the infinite bilayer", BILAYER)
def cmd_critical(args):
    from wrinkle.analytic.critical import critical_state

    return _clean(critical_state(args.bilayer).to_dict())


@verb(
    "biot-threshold",
    "growth ratio at which the Biot mode becomes critical (null if none in [0, 50])",
    MU_RATIO,
    NU,
)
def cmd_biot_threshold(args):
    from wrinkle.analytic.critical import biot_threshold

    t = time.perf_counter()
    r = biot_threshold(args.mu_ratio, args.nu)
    return {
        "mu_ratio": args.mu_ratio,
        "nu": args.nu,
        "growth_ratio": r,
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "asymptotic",
    "asymptotic critical state (paper Sec. 2.2)",
    BILAYER,
    option("--order", choices=("first", "higher"), default="higher"),
)
def cmd_asymptotic(args):
    from wrinkle.analytic.asymptotic import critical_asymptotic

    out = critical_asymptotic(args.bilayer, args.order)
    return {"mu_ratio": args.mu_ratio, "growth_ratio": args.growth_ratio, "nu": args.nu, **out}


@verb(
    "curve",
    "g_f(kh_f) on a kh grid -> netCDF (Fig 5 data)",
    BILAYER,
    option("--kh", type=_range_spec, default=np.linspace(0.01, 3, 200), help="start:stop:num"),
    OUT,
    CONFIG.but(help="resolved config (JSON) stored as provenance"),
)
def cmd_curve(args):
    from wrinkle.analytic import studies

    ds = studies.kh_curve(args.bilayer, args.kh)
    _save(ds, args)
    return {"out": args.out, "points": int(ds.sizes["kh"]), "runtime_s": ds.attrs["runtime_s"]}


@verb(
    "sweep-mu",
    "critical states vs mu_f/mu_s -> netCDF (Fig 3 data)",
    GROWTH_RATIO.but(required=False, default=1.0, help=None),
    NU,
    MU_MIN.but(required=True),
    MU_MAX.but(required=True),
    NUM.but(required=True),
    OUT,
    CONFIG,
)
def cmd_sweep_mu(args):
    from wrinkle.analytic import studies

    mus = np.geomspace(args.mu_min, args.mu_max, args.num)
    ds = studies.critical_vs_mu_ratio(mus, args.growth_ratio, args.nu)
    _save(ds, args)
    return {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}


@verb(
    "sweep-growth",
    "critical states vs g_s/g_f -> netCDF (Fig 4)",
    MU_RATIO,
    NU,
    RG_MIN.but(default=0.0),
    RG_MAX.but(required=True),
    NUM.but(required=True),
    OUT,
    CONFIG,
)
def cmd_sweep_growth(args):
    from wrinkle.analytic import studies

    rgs = np.linspace(args.rg_min, args.rg_max, args.num)
    ds = studies.critical_vs_growth_ratio(args.mu_ratio, rgs, args.nu)
    _save(ds, args)
    return {
        "out": args.out,
        "biot_threshold": float(ds.biot_threshold),
        "runtime_s": ds.attrs["runtime_s"],
    }


@verb(
    "accuracy-critical",
    "error against run time of the analytic stage -> netCDF",
    NU,
    MU_MIN.but(default=1.5),
    MU_MAX.but(default=1000.0),
    NUM.but(default=24),
    OUT,
    CONFIG,
)
def cmd_accuracy_critical(args):
    from wrinkle import io
    from wrinkle.analytic import studies

    t = time.perf_counter()
    ds = studies.critical_accuracy(np.geomspace(args.mu_min, args.mu_max, args.num), args.nu)
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    return {"out": args.out, **{k: v for k, v in ds.attrs.items() if k.startswith("order")}}


@verb(
    "landscape",
    "critical states on a (mu_f/mu_s, r_g) grid -> netCDF",
    NU,
    MU_MIN.but(default=1.01),
    MU_MAX.but(default=100.0),
    RG_MIN.but(default=0.0),
    RG_MAX.but(default=10.0),
    NUM.but(default=200),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_landscape(args):
    from wrinkle.analytic import studies

    ds = studies.landscape(
        np.geomspace(args.mu_min, args.mu_max, args.num),
        np.linspace(args.rg_min, args.rg_max, args.num),
        args.nu,
        workers=args.workers,
    )
    _save(ds, args)
    return {"out": args.out, "points": args.num**2, "runtime_s": ds.attrs["runtime_s"]}


@verb("c1", "weakly nonlinear coefficient c1 at the local minimum kh_f > 0", BILAYER)
def cmd_c1(args):
    """c1 of the sinusoidal branch at the local minimum; labelled with the globally critical
    mode (above the Biot threshold c1 does not describe the first bifurcation) and flagged
    where nu is closer to 1/2 than c1 resolves."""
    from wrinkle.analytic.critical import critical_state
    from wrinkle.analytic.weakly_nonlinear import NU_GAP_RESOLVED, c1_coefficient

    r = c1_coefficient(args.bilayer)
    cs = critical_state(args.bilayer)
    near = 1 - 2 * args.nu < NU_GAP_RESOLVED
    if near:
        log.warning(
            "nu = %s: 1 - 2 nu < %g, closer to 1/2 than c1 is resolved (rounding of the "
            "volumetric terms); c1 may be off by more than 1e-4 relative",
            args.nu,
            NU_GAP_RESOLVED,
        )
    keys = (
        "mu_ratio",
        "growth_ratio",
        "nu",
        "c1",
        "g_f_cr",
        "kh_cr",
        "supercritical",
        "normalisation",
        "g_f_cr_discrete",
        "C4",
        "dE2_dg",
        "resolution",
        "runtime_s",
    )
    out = {k: getattr(r, k) for k in keys}
    out["critical_mode"] = cs.mode
    out["nu_beyond_resolved_limit"] = near
    if cs.mode == "biot":
        # the first bifurcation is the Biot mode: c1 is the sinusoidal branch's, not the
        # bilayer's verdict
        out["g_f_local"] = out.pop("g_f_cr")
        out["supercritical_local"] = out.pop("supercritical")
        out["g_f_cr"] = cs.g_f_cr
        out["supercritical"] = None
        out["note"] = (
            f"above the Biot threshold: the Biot mode is critical at g_f = {cs.g_f_cr:.6g}, "
            f"below the local minimum {r.g_f_cr:.6g}; c1 describes the sinusoidal branch there"
        )
    return out


@verb("c1-boundary", "growth ratio where c1 = 0 (null if none)", MU_RATIO, NU)
def cmd_c1_boundary(args):
    from wrinkle.analytic.weakly_nonlinear import c1_boundary

    t = time.perf_counter()
    r = c1_boundary(args.mu_ratio, args.nu)
    return {
        "mu_ratio": args.mu_ratio,
        "nu": args.nu,
        "growth_ratio": r,
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "transition-point",
    "mu_f/mu_s where the c1 = 0 curve meets the Biot threshold",
    NU,
    option("--lo", "mu_ratio", default=2.0, help="bracket in mu_f/mu_s"),
    option("--hi", "mu_ratio", default=30.0, help="bracket in mu_f/mu_s"),
)
def cmd_transition_point(args):
    from wrinkle.analytic.weakly_nonlinear import transition_point

    t = time.perf_counter()
    m, r = transition_point(args.nu, bracket=(args.lo, args.hi))
    return {"nu": args.nu, "mu_ratio": m, "growth_ratio": r, "runtime_s": time.perf_counter() - t}


@verb(
    "c1-curve",
    "Fig 6 data: c1 = 0 and Biot curves -> netCDF",
    NU,
    MU_MIN.but(default=1.5),
    MU_MAX.but(default=50.0),
    NUM.but(default=40),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_c1_curve(args):
    from wrinkle.analytic import studies

    ds = studies.c1_boundary_curve(
        np.geomspace(args.mu_min, args.mu_max, args.num), args.nu, workers=args.workers
    )
    _save(ds, args)
    out = {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}
    if "transition_mu_ratio" in ds:
        out["transition_mu_ratio"] = float(ds.transition_mu_ratio)
    return out


@verb(
    "fe-verdicts",
    "FE super/subcritical verdicts around the c1 = 0 boundary -> netCDF (Fig 6)",
    option(
        "--mu-ratios",
        type=_floats("mu_ratio", "--mu-ratios"),
        required=True,
        help="comma-separated mu_f/mu_s",
    ),
    NU,
    option("--delta", "delta", default=0.02),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_fe_verdicts(args):
    from wrinkle.path import studies

    ds = studies.fe_verdicts(args.mu_ratios, args.nu, args.delta, args.workers)
    _save(ds, args)
    return {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}


def c1_table(ds):
    """Markdown table of c1 against resolution (the finest level is the reference)."""
    pts = [
        f"{float(m):g}/{float(r):g}"
        for m, r in zip(ds.point_mu_ratio.values, ds.point_growth_ratio.values, strict=True)
    ]
    head = "| p | elements | kH | " + " | ".join(f"c1 ({p})" for p in pts) + " | max time [s] |"
    lines = [
        "# c1 against resolution (mu_f/mu_s / r_g per column; last row = reference)",
        "",
        head,
        "|" + "---|" * (4 + len(pts)),
    ]
    for i in range(ds.sizes["level"]):
        vals = " | ".join(f"{ds.c1.values[i, j]:.10f}" for j in range(len(pts)))
        mark = " (default)" if i == ds.attrs.get("default_level") else ""
        lines.append(
            f"| {int(ds.p[i])}{mark} | {int(ds.n_elements[i])} | "
            f"{float(ds.depth[i]):g} | {vals} | {ds.runtime.values[i].max():.3f} |"
        )
    return "\n".join(lines) + "\n"


@verb("accuracy-c1", "c1 error against resolution -> netCDF", NU, OUT, CONFIG)
def cmd_accuracy_c1(args):
    from wrinkle import io
    from wrinkle.analytic import studies

    t = time.perf_counter()
    ds = studies.c1_accuracy(nu=args.nu)
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    io.write_text(c1_table(ds), str(args.out).rsplit(".", 1)[0] + ".md")
    return {"out": args.out, "runtime_s": time.perf_counter() - t}


@verb(
    "fe-eigen",
    "FE flat-path bifurcation points of a finite model",
    BILAYER,
    option("--length", "length", required=True, help="L/h_f"),
    option("--depth", "depth", required=True, help="h_s/h_f"),
    option("--modes", "modes", default=5),
    MESH,
)
def cmd_fe_eigen(args):
    from wrinkle.fe.eigen import fe_eigen

    return fe_eigen(
        args.bilayer,
        args.length,
        args.depth,
        args.modes,
        args.mesh,
    )


@verb(
    "fe-width",
    "FE width minimisation: L_crw and the critical state",
    BILAYER,
    MESH,
    OUT_OPTIONAL,
    CONFIG,
)
def cmd_fe_width(args):
    from wrinkle.fe import studies

    ds = studies.fe_width_point(args.bilayer, args.mesh)
    if args.out:
        _save(ds, args)
    out = {"mu_ratio": args.mu_ratio, "growth_ratio": args.growth_ratio, "nu": args.nu}
    out.update({k: float(ds[k]) for k in ("L_crw_over_hf", "g_f_cr", "eps_f_cr", "eps_s_cr")})
    out["runtime_s"] = ds.attrs["runtime_s"]
    return out


@verb(
    "table2",
    "Table 2 (FE) beside the paper -> markdown + netCDF",
    PAPER_VALUES,
    NU,
    DEPTH,
    MESH.but(help=None),
    OUT_MD,
    OUT_NC,
    CONFIG,
)
def cmd_table2(args):
    from wrinkle import io
    from wrinkle.fe import studies
    from wrinkle.verify.report import load_paper_values

    pv = load_paper_values(args.paper_values)
    paper = pv["table2"]
    t = time.perf_counter()
    ds = studies.table2(
        2.5,
        [r["growth_ratio"] for r in paper],
        [r["L_over_hf"] for r in paper],
        args.nu,
        args.mesh,
        depth_over_lcrw=args.depth_over_lcrw,
    )
    io.write_dataset(ds, args.out_nc, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    io.write_text(table2_markdown(ds, paper), args.out_md)
    return {"out": args.out_md, "runtime_s": time.perf_counter() - t}


def table2_markdown(ds, paper_rows):
    lines = [
        "# Table 2: first five flat-path bifurcation points (mu_f/mu_s = 2.5)",
        "",
        "FE (16-node, default mesh) beside the paper, on our width L = 4 L_crw (L_crw from our "
        "exact local minimum) and on the paper's width; `exact` is the finite-depth Stroh value "
        "of the same finite model (depth 30 L_crw).",
        "",
        "| g_s/g_f | width | L/h_f | | g_f,cr | eps_f,cr | eps_s,cr | waves (1st..5th) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for i, p in enumerate(paper_rows):
        lines.append(
            f"| {p['growth_ratio']} | paper | {p['L_over_hf']} | paper | {p['g_f_cr']:.4f} | "
            f"{p['eps_f_cr']:.4f} | {p['eps_s_cr']:.4f} | "
            f"{' '.join(f'{x:g}' for x in p['waves'])} |"
        )
        for sfx, word, L in (
            ("", "ours", ds.L_over_hf.values[i]),
            ("_paper_width", "paper's", ds.L_over_hf_paper.values[i]),
        ):
            g, w = ds["g_f" + sfx].values[i], ds["waves" + sfx].values[i]
            lines.append(
                f"| | {word} | {L:.4f} | FE | {g[0]:.4f} | {ds['eps_f' + sfx].values[i, 0]:.4f}"
                f" | {ds['eps_s' + sfx].values[i, 0]:.4f} | {' '.join(f'{x:g}' for x in w)} |"
            )
            lines.append(
                f"| | | | exact | {ds['g_f_exact' + sfx].values[i, 0]:.4f} | | | all five g_f "
                "(FE): " + ", ".join(f"{x:.5f}" for x in g) + " |"
            )
    return "\n".join(lines) + "\n"


@verb(
    "accuracy-fe",
    "FE eigenvalue error vs DOFs -> netCDF",
    NU,
    LEVELS.but(default=[0, 1, 2, 3, 4]),
    OUT,
    CONFIG,
)
def cmd_accuracy_fe(args):
    from wrinkle import io
    from wrinkle.fe import studies

    t = time.perf_counter()
    ds = studies.fe_accuracy(studies.FE_ACCURACY_BILAYER.but(nu=args.nu), levels=tuple(args.levels))
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    return {
        "out": args.out,
        "rate_vs_dofs": ds.attrs["rate_vs_dofs"],
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "accuracy-path",
    "path-following error vs mesh and step size",
    BILAYER,
    WIDTH.but(required=False, default=2.0),
    LEVELS.but(default=[1, 2, 3]),
    option("--ds-factors", "positive", nargs="+", default=[0.5, 1.0, 2.0]),
    MAX_DEPTH.but(default=2),
    OUT,
    CONFIG,
)
def cmd_accuracy_path(args):
    from wrinkle.path.accuracy import path_accuracy

    t = time.perf_counter()
    ds = path_accuracy(
        args.bilayer,
        args.width_over_lcrw,
        tuple(args.levels),
        tuple(args.ds_factors),
        args.max_depth,
    )
    _save(ds, args, runtime_s=time.perf_counter() - t)
    return {
        "out": args.out,
        "reference": ds.attrs["reference"],
        "max_rel_err": float(np.nanmax(np.abs(ds.rel_err.values))),
        "runtime_s": time.perf_counter() - t,
    }


def _exploration_problem(args):
    """``(local minimum, L_crw, model, problem)`` of ``--width-over-lcrw`` / ``--depth-over-lcrw``
    / ``--mesh`` (default level if None), L_crw from the exact local minimum."""
    from wrinkle.fe.element import DEFAULT_DEGREE
    from wrinkle.fe.mesh import DEFAULT_LEVEL
    from wrinkle.path.bilayer import exploration_problem

    return exploration_problem(
        args.bilayer,
        args.width_over_lcrw,
        args.depth_over_lcrw,
        DEFAULT_LEVEL if args.mesh is None else args.mesh,
        getattr(args, "degree", None) or DEFAULT_DEGREE,
    )


@verb(
    "multistability",
    "stable states off the observable path (imperfection homotopy and/or deflation) and modal "
    "nudging",
    BILAYER,
    WIDTH,
    DEPTH,
    MESH.but(default=2, help=None),
    option(
        "--blocks",
        "block",
        nargs="+",
        default=[3, 4, 5, 6, 7],
        help="dent spacings (wavelengths) of the search's imperfection patterns",
    ),
    option(
        "--layout",
        type=dent_layout,
        action="append",
        default=[],
        help="a further dent layout of the search, positions in wavelengths, e.g. 0,4,7 "
        "(repeatable)",
    ),
    option("--delta", "delta", default=0.01, help="dent traction / mu_s"),
    option(
        "--method",
        choices=("homotopy", "deflation", "both"),
        default="homotopy",
        help="the search: imperfection homotopy of the dent layouts, deflated Newton, or both",
    ),
    option(
        "--deflation-at",
        "stretch_fraction",
        nargs="+",
        default=[0.5, 1.25],
        help="growths of the deflated searches, fractions of the observable path's last stable "
        "stretch from its start (0.5: g*; above 1: beyond its end)",
    ),
    option("--deflation-modes", "soft_modes", default=4),
    option(
        "--nudge",
        "delta",
        nargs="*",
        default=[0.002, 0.005],
        help="dent tractions / mu_s of the nudging check",
    ),
    OUT,
    CONFIG,
)
def cmd_multistability(args):
    from wrinkle.path.search import dent_patterns, multistability, multistability_dataset

    try:  # a bad --layout fails before the exploration
        dent_patterns(args.width_over_lcrw, args.blocks, layouts=args.layout)
    except ValueError as exc:
        raise ValueError(f"--layout: {exc}") from None
    loc, Lcrw, model, prob = _exploration_problem(args)
    t = time.perf_counter()
    g0, g1 = growth_span(loc.g_f)
    res = multistability(
        prob,
        g0,
        g1,
        blocks=args.blocks,
        delta=args.delta,
        nudge_deltas=args.nudge,
        layouts=args.layout,
        method=args.method,
        deflation_at=args.deflation_at,
        deflation_modes=args.deflation_modes,
    )
    ds = multistability_dataset(res, prob)
    ds.attrs.update(mesh_level=model.level, L_crw=Lcrw)
    _save(ds, args, runtime_s=time.perf_counter() - t)
    ex = res.exploration
    return {
        "g_star": res.g_star,
        "bifurcation_points": [p.to_dict() for p in ex.points],
        "ties": ex.ties,
        "search": [
            {
                "shape": f.shape,
                "method": f.method,
                "also_found_by": f.also_found_by,
                "g_f": f.g,
                "factorisations": f.factorisations,
                "negative": f.negative,
                "new": f.new,
                "same_as": f.same_as,
                "pattern": f.name,
                "dents": [round(d, 3) for d in f.dents],
                "homotopy_fold_delta": f.delta_fold,
                "stable_pattern": f.stable_pattern,
                "g_f_from": f.g_from,
                "g_f_to": f.g_to,
                "ends": list(f.ends),
                "runtime_s": f.runtime_s,
            }
            for f in res.finds
        ],
        "stable_off_observable_path": [
            {
                "shape": f.shape,
                "method": f.method,
                "also_found_by": f.also_found_by,
                "g_f_from": f.g_from,
                "g_f_to": f.g_to,
                "pattern": f.stable_pattern,
                "stable_at_g_star": f.negative == 0,
            }
            for f in res.finds
            if f.new and f.stable_pattern
        ],
        "nudging": res.nudging,
        "homotopy_runtime_s": res.homotopy_runtime_s,
        "deflation_runtime_s": res.deflation_runtime_s,
        "deflation_searches": res.deflation_cost.get("searches", 0),
        "deflation_factorisations": res.deflation_cost.get("factorisations", 0),
        "deflation_ends": res.deflation_cost.get("ends", {}),
        "observable_stable_patterns": [
            {"label": p.label, "pattern": p.mode, "g_f_from": p.g_f}
            for p in ex.points
            if p.on_observable_path and p.stable_branch
        ],
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "search-states",
    "the stable states a multistability search kept, followed on a refinement family: both "
    "ends of each one's stable stretch extrapolated with an error bar",
    BILAYER,
    WIDTH,
    DEPTH,
    option(
        "--states",
        required=True,
        help="the search's netCDF (wrinkle multistability --out) with its kept states",
    ),
    option(
        "--family",
        choices=tuple(FAMILIES),
        default="p",
        help="the refinement family (see wrinkle convergence --family)",
    ),
    option(
        "--member",
        choices=tuple(MEMBERS),
        default=None,
        help="follow the states on this one member and print its run (--json); with --out "
        "write its states (the next member's --seed)",
    ),
    option(
        "--seed",
        default=None,
        help="with --member: the previous member's states (its --out); a state starts there "
        "where that member found it, else from the search's",
    ),
    option(
        "--members",
        nargs="+",
        default=None,
        help="the family's member runs (JSON of --member, in the family's order): combine them",
    ),
    OUT_OPTIONAL,
    CONFIG,
)
def cmd_search_states(args):
    from wrinkle import io
    from wrinkle.path.convergence import Point
    from wrinkle.path.state_family import member_run, study, to_dataset

    point = Point(
        args.mu_ratio, args.growth_ratio, args.width_over_lcrw, args.nu, args.depth_over_lcrw
    )
    if (args.member is None) == (args.members is None):
        raise ValueError("give one of --member (a member's run) and --members (combine runs)")
    if args.member is not None:
        for name, f in (("--states", args.states), ("--seed", args.seed)):
            if f is not None and not Path(f).is_file():
                raise ValueError(f"{name}: no such file: {f}")
        # logs each state followed
        return member_run(point, args.member, args.states, args.seed, args.out)
    try:
        runs = [io.load_summary(f) for f in args.members]
    except ValueError as exc:
        raise ValueError(f"--members: {exc}") from None
    res = study(point, args.family, runs)
    if args.out:
        io.write_dataset(
            to_dataset(res), args.out, config=_config_arg(args), runtime_s=res["runtime_s"]
        )
    return res


@verb(
    "convergence",
    "a refinement family of the FE discretisation: every observable bifurcation point "
    "extrapolated with its error bar, every branch's verdict (unresolved where the two "
    "finest members differ)",
    BILAYER,
    WIDTH,
    DEPTH,
    option(
        "--family",
        choices=tuple(FAMILIES),
        default="p",
        help="; ".join(f"{k}: {v[0]}" for k, v in FAMILIES.items()),
    ),
    MAX_DEPTH.but(default=3, help="observable bifurcation points to switch at"),
    option(
        "--tie-states",
        action="store_true",
        help="follow the stable state a tie's other child meets to its own loss of stability "
        "(its stable range; Fig 9)",
    ),
    WORKERS.but(default=1),
    option(
        "--member",
        choices=tuple(MEMBERS),
        default=None,
        help="run this one member only and print its run (--json; a job of its own)",
    ),
    option(
        "--members",
        nargs="+",
        default=None,
        help="the family's member runs (JSON of --member, in the family's order): combine "
        "them instead of running",
    ),
    OUT_OPTIONAL,
    CONFIG,
)
def cmd_convergence(args):
    from wrinkle import io
    from wrinkle.path.convergence import Point, member_run, study, to_dataset

    point = Point(
        args.mu_ratio,
        args.growth_ratio,
        args.width_over_lcrw,
        args.nu,
        args.depth_over_lcrw,
        args.max_depth,
        tie_states=args.tie_states,
    )
    if args.member is not None:
        res = member_run(point, args.member)
        log.info(
            f"{args.member}: " + ", ".join(f"{p['name']} {p['g_f']:.6f}" for p in res["points"])
        )
        return res
    runs = None
    if args.members is not None:
        try:
            runs = [io.load_summary(f) for f in args.members]
        except ValueError as exc:
            raise ValueError(f"--members: {exc}") from None
    res = study(point, args.family, workers=args.workers, runs=runs)
    if args.out:
        io.write_dataset(
            to_dataset(res), args.out, config=_config_arg(args), runtime_s=res["runtime_s"]
        )
    for p in res["points"]:
        ext = p["g_f_extrapolated"]
        log.info(
            f"{p['name']:4s} {'/'.join(str(m) for m in p['mode']):48s} "
            + " ".join("-" if x is None else f"{x:.6f}" for x in p["g_f"])
            + ("" if ext is None else f"  -> {ext:.6f} +- {p['error_bar']:.1e}")
        )
    return res


@verb(
    "path",
    "observable path with branch switching -> netCDF + summary",
    BILAYER,
    WIDTH,
    DEPTH,
    MESH.but(help=None),
    option(
        "--degree",
        "element_degree",
        default=None,
        help="FE element degree p (default 3, the 16-node element)",
    ),
    MAX_DEPTH.but(default=6, help="bifurcation points to switch at"),
    option(
        "--no-crease-pathway",
        action="store_true",
        help="stop where the observable path ends (do not follow the unstable pathway)",
    ),
    option("--max-steps", "max_steps", default=150, help="step budget per branch"),
    option(
        "--growth-max-factor",
        "positive",
        default=GROWTH_MAX_FACTOR,
        help="stop at g_f = max(factor * g_f,cr, --growth-max)",
    ),
    option("--growth-max", "positive", default=GROWTH_MAX, help="see --growth-max-factor"),
    OUT,
    CONFIG,
)
def cmd_path(args):
    from wrinkle import io
    from wrinkle.path.explore import explore, to_dataset

    loc, Lcrw, model, prob = _exploration_problem(args)
    log.info("model: L = %.4f h_f, depth %.1f h_f, %d dofs", model.length, model.depth, model.ndof)
    if args.max_depth < 1 or args.max_steps < 1:
        raise SystemExit("wrinkle path: error: --max-depth and --max-steps must be >= 1")
    ex = explore(
        prob,
        *growth_span(loc.g_f, args.growth_max_factor, args.growth_max),
        max_depth=args.max_depth,
        max_steps=args.max_steps,
        crease_pathway=not args.no_crease_pathway,
    )
    ds = to_dataset(ex, prob)
    ds.attrs.update(
        mesh_level=model.level, element_degree=model.degree, L_crw=Lcrw, g_f_cr_exact=loc.g_f
    )
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=ex.runtime_s)
    log.info(
        f"{'label':6s} {'g_f':>10s} {'eps_f':>8s} {'eps_s':>8s} {'kind':12s} {'mode':20s} "
        f"{'waves':>5s} stable branch"
    )
    for r in ex.points:
        log.info(
            f"{r.label:6s} {r.g_f:10.6f} {r.eps_f:8.5f} {r.eps_s:8.5f} {r.kind:12s} "
            f"{r.mode:20s} {r.waves:5g} {r.stable_branch}"
        )
    for t in ex.ties:
        log.info(
            f"{t['origin']}: the two stable children lose stability at {t['kept_loses_at']} / "
            f"{t['other_loses_at']} (gap {t['gap']}); at {t['decides']}: kept "
            f"{(t['kept'] or {}).get('outcome')}, other {(t['other'] or {}).get('outcome')}: "
            f"{t['choice']}"
        )
    return {
        "bifurcation_points": [r.to_dict() for r in ex.points],
        "ties": ex.ties,
        "observable_path": [
            {"g_f_from": a, "g_f_to": b, "pattern": c} for a, b, c in ex.observable
        ],
        "stop": ex.stop,
        "crease": ex.crease,
        "branches": [
            {
                "id": b.id,
                "parent": b.parent,
                "origin": b.origin,
                "role": b.role,
                "g_f_from": float(b.branch.points[0].p),
                "g_f_to": float(b.branch.points[-1].p),
                "steps": len(b.branch.points) - 1,
                "stop": b.stop,
                "runtime_s": b.runtime_s,
            }
            for b in ex.branches
        ],
        "dofs": model.ndof,
        "mesh_level": model.level,
        "element_degree": model.degree,
        "L_crw_over_hf": Lcrw,
        "runtime_s": ex.runtime_s,
    }


FIGURES = (
    "fig3",
    "fig4",
    "fig5",
    "fig6",
    "fig7",
    "fig8",
    "fig9",
    "phase3d",
    "bloch",
    "accuracy-critical",
    "accuracy-c1",
    "accuracy-fe",
    "accuracy-path",
)


@verb(
    "plot",
    "draw a figure (PDF + PNG) from netCDF inputs",
    option("figure", choices=FIGURES),
    option("--modes", help="fig7: exploration whose eigenmodes form panel (c)"),
    option("inputs", nargs="+"),
    option("--fe", nargs="*", default=[], help="FE point files (Figs 3, 4)"),
    option(
        "--states",
        nargs="*",
        default=[],
        help="fig9: the search states' p-family studies (wrinkle search-states --out)",
    ),
    option(
        "--ties",
        nargs="*",
        default=[],
        help="fig9: the widths' p families with the ties' states (wrinkle convergence --out)",
    ),
    STEM.but(help="output path without extension"),
)
def cmd_plot(args):
    from wrinkle.plots import (
        accuracy,
        accuracy_c1,
        accuracy_fe,
        accuracy_path,
        fig3,
        fig4,
        fig5,
        fig6,
    )

    single = {
        "fig6": lambda f, stem: fig6.plot(f, stem, args.fe[0] if args.fe else None),
        "accuracy-critical": accuracy.plot,
        "accuracy-c1": accuracy_c1.plot,
        "accuracy-fe": accuracy_fe.plot,
        "accuracy-path": accuracy_path.plot,
    }
    if args.figure in single or args.figure == "fig3":
        if len(args.inputs) != 1:
            raise SystemExit(f"wrinkle plot: error: {args.figure} takes exactly one input file")
        if args.figure == "fig3":
            out = fig3.plot(args.inputs[0], args.stem, args.fe)
        else:
            out = single[args.figure](args.inputs[0], args.stem)
    elif args.figure == "fig4":
        out = fig4.plot(args.inputs, args.stem, args.fe)
    elif args.figure == "bloch":
        from wrinkle.plots import bloch

        out = bloch.plot(args.inputs, args.stem)
    elif args.figure == "fig9":
        from wrinkle.plots import fig9

        out = fig9.plot(args.inputs, args.stem, args.states, args.ties)
    elif args.figure in ("fig7", "fig8", "phase3d"):
        from wrinkle.plots import phase

        if args.figure == "fig7":
            out = phase.plot_fig7(args.inputs[0], args.stem, args.inputs[1:], args.modes)
        elif args.figure == "fig8":
            out = phase.plot_fig8(args.inputs[0], args.stem)
        else:
            out = phase.plot_phase3d(args.inputs, args.stem)
    else:
        out = fig5.plot(args.inputs, args.stem)
    return {"figures": [str(p) for p in out]}


@verb(
    "phase",
    "phase intervals from explorations -> netCDF",
    option("inputs", nargs="+", help="JSON summaries of `wrinkle path`"),
    option("--analytic", nargs="*", default=[], help="MU:RG points above the Biot threshold"),
    option(
        "--kink-mu-ratios",
        "mu_ratio",
        nargs="*",
        default=[],
        help="store their Biot thresholds",
    ),
    NU,
    OUT,
    CONFIG,
)
def cmd_phase(args):
    from wrinkle.phase import phase_dataset

    analytic = []
    for item in args.analytic:
        try:
            m, r = (float(x) for x in item.split(":"))
        except ValueError:
            raise SystemExit(
                f"wrinkle phase: error: --analytic {item!r}: expected MU_RATIO:GROWTH_RATIO"
            ) from None
        analytic.append((m, r))
    try:
        ds = phase_dataset(args.inputs, analytic, nu=args.nu, kink_mu_ratios=args.kink_mu_ratios)
    except ValueError as exc:
        raise SystemExit(f"wrinkle phase: error: {exc}") from None
    _save(ds, args, runtime_s=float(np.nansum(ds.runtime.values)))
    return {
        "cases": int(ds.sizes["case"]),
        "phases": sorted({str(p) for p in ds.phase.values.ravel() if p}),
        "out": args.out,
    }


@verb(
    "bloch",
    "Bloch-Floquet stability of the infinite bilayer's periodic wrinkle: period doubling B2 "
    "with its refinement study, the stability boundary g_f(q) (-> netCDF with --out)",
    BILAYER,
    option("--q-points", "q_points", default=32),
    OUT_OPTIONAL.but(help=None),
    CONFIG,
)
def cmd_bloch(args):
    """Period doubling of the infinite bilayer's periodic wrinkle (B2) with its refinement
    study, and the Bloch stability map over ``q/k`` in ``(0, 1/2]``."""
    from wrinkle.bloch.convergence import analyse
    from wrinkle.bloch.dataset import to_dataset

    a = analyse(args.bilayer, q_points=args.q_points)
    if args.out:
        io_ds = to_dataset(a)
        _save(io_ds, args, runtime_s=a.runtime_s)
    keys = (
        "mu_ratio",
        "growth_ratio",
        "nu",
        "g_f_cr",
        "g_f_cr_exact",
        "kh_cr",
        "period_doubling_g_f",
        "period_doubling_centre",
        "period_doubling_g_f_classes",
        "period_doubling_stable_to",
        "period_doubling_amplitude",
        "first_instability_g_f",
        "first_instability_q_over_k",
        "first_instability_mode",
        "quadrupling_g_f",
        "side_band_g_f",
        "side_band_q_over_k",
        "map_error_at_half",
        "map_error_refined",
        "map_resolution",
        "refined_boundary",
        "c1_branch",
        "c1_branch_spread",
        "error_estimate",
        "converged",
        "resolution",
        "runtime_s",
    )
    d = a.to_dict()
    out = {k: d[k] for k in keys}
    out["families"] = d["families"]
    if args.out:
        out["out"] = args.out
    return out


@verb(
    "summary",
    "study summary: error vs run time per stage, cost per figure",
    option("--critical"),
    option("--c1"),
    option("--fe"),
    option("--path"),
    option("--fe-level", "mesh_level", default=3),
    MESH.but(default=2, help="mesh level of the explorations"),
    option(
        "--bloch",
        nargs="*",
        default=[],
        help="Bloch points (wrinkle bloch): the converged B2 of the path's accuracy point",
    ),
    option("--benchmarks", required=True, help="the scene's benchmarks directory"),
    option("--scene", default="?"),
    OUT_MD,
    STEM,
)
def cmd_summary(args):
    from wrinkle import summary
    from wrinkle.io import open_dataset

    def opt(path):
        return open_dataset(path) if path else None

    stages = summary.stage_rows(
        opt(args.critical),
        opt(args.c1),
        opt(args.fe),
        opt(args.path),
        fe_level=args.fe_level,
        mesh=args.mesh,
        bloch=args.bloch,
    )
    bench = summary.benchmark_table(args.benchmarks)
    total = summary.write(stages, bench, args.out_md, args.scene)
    figs = summary.plot(stages, args.stem)
    return {
        "stages": len(stages),
        "jobs": len(bench),
        "total_cpu_s": total,
        "figures": [str(f) for f in figs],
    }


@verb(
    "verify",
    "verification report (markdown + netCDF)",
    PAPER_VALUES,
    option("--inputs", nargs="+", required=True, help="netCDF results, key=path"),
    OUT_MD,
    OUT_NC,
    CONFIG,
)
def cmd_verify(args):
    from wrinkle import verify

    cfg = json.loads(args.config) if args.config else {}
    rows = verify.build(args.paper_values, args.inputs, cfg)
    c = verify.write(rows, args.out_md, args.out_nc, cfg)
    defects = [f"{r.id}: {r.quantity}" for r in rows if r.defect]
    return {"rows": len(rows), "counts": c, "defects": defects, "out": args.out_md}


@verb(
    "verification-html",
    "the verification report as HTML (the reviewer's entry in snakemake --report): the whole "
    "report, and one page of rows per paper figure and study",
    option("--report", required=True, help="results/<scene>/verification.nc"),
    option("--out", help="output HTML file: the whole report"),
    option(
        "--figures-dir",
        help="output directory: one page per paper figure and study with its rows",
    ),
)
def cmd_verification_html(args):
    from pathlib import Path

    from wrinkle import io
    from wrinkle.verify.html import figure_pages, page

    if not (args.out or args.figures_dir):
        raise SystemExit("wrinkle verification-html: error: give --out, --figures-dir or both")
    ds = io.open_dataset(args.report)
    scene = json.loads(ds.attrs.get("config", "{}")).get("scene", "?")
    written = []
    if args.out:
        io.write_text(page(ds, scene), args.out)
        written.append(args.out)
    if args.figures_dir:
        for name, text in figure_pages(ds, scene).items():
            target = Path(args.figures_dir) / name
            io.write_text(text, target)
            written.append(str(target))
    return {"out": written, "rows": int(ds.sizes["row"])}


@verb(
    "docs",
    "regenerate every generated block of the README and docs/ from the stored outputs "
    "(wrinkle.docgen), or --check that none is stale",
    option("--check", action="store_true", help="exit 1 if a block differs, writing nothing"),
    option(
        "--record",
        metavar="SCENE",
        help="first copy the finished run results/SCENE to the recorded run docs/results/SCENE",
    ),
)
def cmd_docs(args):
    from wrinkle import docgen

    if args.record and args.check:
        raise ValueError("--record writes; it cannot go with --check")
    if args.record:
        docgen.record(args.record)
    stale, missing = docgen.run(write=not args.check, parser=build_parser())
    if missing:
        raise ValueError("cannot generate: " + "; ".join(missing))
    if args.check and stale:
        raise ValueError("generated blocks are stale in " + ", ".join(stale) + ": run wrinkle docs")
    return {"stale" if args.check else "rewritten": stale}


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
INPUT_FILE_ARGS = ("paper_values", "modes", "critical", "c1", "path", "report", "readme")
INPUT_LIST_ARGS = ("inputs", "fe", "members")  # paths, or key=path[,path...] (verify; may be empty)


def _unwritable(path) -> str | None:
    """Why ``path`` cannot be written (``None`` if it can): empty, a directory, or no
    writable directory to create it in."""
    from pathlib import Path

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
    from pathlib import Path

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
    for lo, hi in ORDERED:
        a, b = getattr(args, lo, None), getattr(args, hi, None)
        if a is not None and b is not None and not a < b:
            return f"--{lo.replace('_', '-')} ({a:g}) must be < --{hi.replace('_', '-')} ({b:g})"
    return None


def parse(argv=None):
    """The checked arguments of ``argv``: a bad option, an unusable file or an inconsistent
    pair gives one line and exit status 2 (SystemExit) before anything is computed."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if why := preflight(args) or inconsistent(args):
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


if __name__ == "__main__":
    sys.exit(main())
