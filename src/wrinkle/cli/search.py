"""Verbs of Fig 9's multistability search at one width: the search in one process
(``multistability``), or in parts that a workflow spreads over jobs (``multistability-part``:
the exploration, one dent layout, one group of the deflated searches' seeds) merged into the
same outputs (``multistability-merge``; :mod:`wrinkle.path.multistability`)."""

from __future__ import annotations

import time
from dataclasses import asdict

from wrinkle.cli.core import (
    BILAYER,
    CONFIG,
    DEGREE,
    DEPTH,
    DISCRETISATION,
    MESH,
    OUT,
    WIDTH,
    _save,
    dent_layout,
    production_unless_named,
    verb,
)
from wrinkle.cli.path import _exploration_problem
from wrinkle.fe.families import PRODUCTION, identity_attrs
from wrinkle.options import option
from wrinkle.path.span import growth_span

#: the problem of a width's search (its parts and their merge must name the same one)
PROBLEM = (
    *BILAYER,
    WIDTH,
    DEPTH,
    MESH.but(help=f"mesh level 0-4 (without one: the production discretisation, {PRODUCTION})"),
    DEGREE,
    DISCRETISATION,
)

#: the search's settings
SEARCH = (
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
        "--deflation-parts",
        "seed_groups",
        default=1,
        help="jobs the deflated searches' seeds are dealt over (parts deflation-0 ...)",
    ),
    option(
        "--nudge",
        "delta",
        nargs="*",
        default=[0.002, 0.005],
        help="dent tractions / mu_s of the nudging check",
    ),
)


def _settings(args):
    """The search's settings (:class:`wrinkle.path.multistability.SearchSettings`)."""
    from wrinkle.path.multistability import SearchSettings

    return SearchSettings(
        tuple(args.blocks),
        args.delta,
        tuple(args.nudge),
        tuple(tuple(x) for x in args.layout),
        tuple(args.deflation_at),
        args.deflation_modes,
        args.deflation_parts,
    )


def _parts(args):
    """The parts of this width's search; a bad ``--layout`` fails here, in one line."""
    from wrinkle.path.multistability import search_parts

    try:
        return search_parts(
            args.width_over_lcrw, args.blocks, args.layout, args.method, args.deflation_parts
        )
    except ValueError as exc:
        raise ValueError(f"--layout: {exc}") from None


def _key(args, model):
    """What a part's file must share with its merge: the problem and the search's settings."""
    return {
        "mu_ratio": args.mu_ratio,
        "growth_ratio": args.growth_ratio,
        "nu": args.nu,
        "width_over_lcrw": args.width_over_lcrw,
        "depth_over_lcrw": args.depth_over_lcrw,
        **model.identity,
        **asdict(_settings(args)),
        "method": args.method,
    }


def _write(res, prob, model, Lcrw, args):
    """The search's dataset to ``--out`` and its JSON summary."""
    from wrinkle.path.formats import multistability_dataset, multistability_summary

    ds = multistability_dataset(res, prob)
    ds.attrs.update(**identity_attrs(model.level, model.degree), L_crw=Lcrw)
    _save(ds, args, runtime_s=res.runtime_s)
    return multistability_summary(res, res.runtime_s)


@verb(
    "multistability",
    "stable states off the observable path (imperfection homotopy and/or deflation) and modal "
    "nudging",
    *PROBLEM,
    *SEARCH,
    OUT,
    CONFIG,
)
def cmd_multistability(args):
    from wrinkle.path.multistability import multistability

    _parts(args)
    production_unless_named(args)
    loc, Lcrw, model, prob = _exploration_problem(args)
    res = multistability(prob, *growth_span(loc.g_f), _settings(args), args.method)
    return _write(res, prob, model, Lcrw, args)


@verb(
    "multistability-part",
    "one part of a width's search (explore: the observable path and g*; homotopy-K: the K-th "
    "dent layout; deflation-K: the K-th group of the deflated searches' seeds) -> a file for "
    "multistability-merge",
    *PROBLEM,
    *SEARCH,
    option("--part", required=True, help="explore, homotopy-K or deflation-K (K from 0)"),
    option("--exploration", default=None, help="the explore part's file (every other part)"),
    OUT,
)
def cmd_multistability_part(args):
    from wrinkle import io
    from wrinkle.path import multistability as ms

    parts = _parts(args)
    if args.part not in ("explore", *parts):
        raise ValueError(f"--part: {args.part!r} is not one of explore, {', '.join(parts)}")
    if (args.part == "explore") != (args.exploration is None):
        raise ValueError("--exploration: the explore part's file, for every other part")
    production_unless_named(args)
    loc, Lcrw, model, prob = _exploration_problem(args)
    key, t = _key(args, model), time.perf_counter()
    if args.part == "explore":
        out, kind = ms.setting(prob, *growth_span(loc.g_f)), "multistability setting"
    else:
        s = io.load_pickle(args.exploration, "multistability setting", key, "--exploration")
        out, kind = ms.run_part(prob, s, args.part, _settings(args)), "multistability part"
    # a part belongs to the exploration it ran on (its g*), not only to the problem
    key.update(part=args.part, g_star=(out if args.part == "explore" else s).g_star)
    io.write_pickle(out, args.out, kind, key)
    return {"part": args.part, "out": args.out, "runtime_s": time.perf_counter() - t}


@verb(
    "multistability-merge",
    "a width's search from its parts (multistability-part), in their order: the outputs of "
    "multistability",
    *PROBLEM,
    *SEARCH,
    option("--exploration", required=True, help="the explore part's file"),
    option("--parts", nargs="+", required=True, help="every other part's file, in any order"),
    OUT,
    CONFIG,
)
def cmd_multistability_merge(args):
    from wrinkle import io
    from wrinkle.path.multistability import merge

    production_unless_named(args)
    loc, Lcrw, model, prob = _exploration_problem(args)
    key = _key(args, model)
    s = io.load_pickle(args.exploration, "multistability setting", key, "--exploration")
    got = {}
    for q in args.parts:
        part = io.load_pickle(q, "multistability part", {**key, "g_star": s.g_star}, "--parts")
        if part.name in got:
            raise ValueError(f"--parts: two files of part {part.name}")
        got[part.name] = part
    if missing := [p for p in _parts(args) if p not in got]:
        raise ValueError(f"--parts: no file of part {', '.join(missing)}")
    res = merge(prob, s, [got[p] for p in _parts(args)], s.exploration.runtime_s)
    return _write(res, prob, model, Lcrw, args)
