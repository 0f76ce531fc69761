"""Verbs of the post-critical stage: the exploration (``path``), the multistability search,
the refinement families and their search states, the path accuracy study and the
discretisation study."""

from __future__ import annotations

import time

import numpy as np

from wrinkle.cli.core import (
    BILAYER,
    CONFIG,
    DEGREE,
    DEPTH,
    DISCRETISATION,
    LEVELS,
    MAX_DEPTH,
    MESH,
    OUT,
    OUT_OPTIONAL,
    WIDTH,
    WORKERS,
    _config_arg,
    _save,
    fe_discretisation,
    log,
    production_unless_named,
    verb,
)
from wrinkle.fe.families import FAMILIES, MEMBERS, PRODUCTION, identity_attrs
from wrinkle.options import option
from wrinkle.path.discretisation import REFERENCE, TARGET
from wrinkle.path.span import GROWTH_MAX, GROWTH_MAX_FACTOR, growth_span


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


@verb(
    "discretisation-study",
    "post-critical error against run time over the refinement families' members at the study's "
    "points, and the cheapest discretisation within the target",
    option(
        "--families",
        nargs="+",
        required=True,
        help="refinement-family studies (JSON of wrinkle convergence --members), at one or "
        "more points; one of them per point the reference family",
    ),
    option("--reference", choices=tuple(FAMILIES), default=REFERENCE, help="the reference family"),
    option("--target", "positive", default=TARGET, help="relative error bar to choose within"),
    option(
        "--bar-family",
        choices=tuple(FAMILIES),
        default=None,
        help="a family p - 1, p, p + 1 on one mesh whose per-point bars are checked against "
        "the reference (its studies among --families)",
    ),
    OUT,
    CONFIG,
)
def cmd_discretisation_study(args):
    from wrinkle.path.discretisation import bar_check, choose, point_label, study

    runs = _member_runs(args.families, "--families")
    if any(not isinstance(d, dict) or "members" not in d or "family" not in d for d in runs):
        raise ValueError("--families: not a family study (wrinkle convergence --members --json)")
    fams = {(point_label(d), d["family"]): d for d in runs}
    ds = study(fams, args.reference)
    check = bar_check(fams, args.bar_family, args.reference) if args.bar_family else None
    _save(ds, args)
    return {"out": args.out, **choose(ds, args.target), "bar_check": check}


def _point_args(args):
    """A refinement family's point: ``(mu_f/mu_s, r_g, L/L_crw, nu, depth/L_crw)``."""
    return args.mu_ratio, args.growth_ratio, args.width_over_lcrw, args.nu, args.depth_over_lcrw


def _with_dataset(res, to_dataset, args):
    """A family study's result, its dataset written to ``--out`` where one is given."""
    from wrinkle import io

    if args.out:
        io.write_dataset(
            to_dataset(res), args.out, config=_config_arg(args), runtime_s=res["runtime_s"]
        )
    return res


def _member_runs(paths, flag="--members"):
    """The JSON summaries given to ``flag`` (member runs of ``--member``, or family
    studies): a bad one is one line naming the flag."""
    from wrinkle import io

    try:
        return [io.load_summary(f) for f in paths]
    except ValueError as exc:
        raise ValueError(f"{flag}: {exc}") from None


def _exploration_problem(args, default_level=None):
    """``(local minimum, L_crw, model, problem)`` of ``--width-over-lcrw`` /
    ``--depth-over-lcrw`` and the discretisation (:func:`~wrinkle.cli.core.fe_discretisation`,
    ``default_level`` without one), L_crw from the exact local minimum."""
    from wrinkle.path.bilayer import exploration_problem

    level, degree = fe_discretisation(args, default_level)
    return exploration_problem(
        args.bilayer, args.width_over_lcrw, args.depth_over_lcrw, level, degree
    )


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
    from wrinkle.path.convergence import Point
    from wrinkle.path.family_dataset import states_dataset
    from wrinkle.path.state_family import member_run, study

    point = Point(*_point_args(args))
    if (args.member is None) == (args.members is None):
        raise ValueError("give one of --member (a member's run) and --members (combine runs)")
    if args.member is not None:  # logs each state followed
        return member_run(point, args.member, args.states, args.seed, args.out)
    res = study(point, args.family, _member_runs(args.members))
    return _with_dataset(res, states_dataset, args)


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
    from wrinkle.path.convergence import Point, member_run, study
    from wrinkle.path.family_dataset import to_dataset

    point = Point(*_point_args(args), args.max_depth, tie_states=args.tie_states)
    if args.member is not None:  # logs its points
        return member_run(point, args.member, log=True)
    runs = None if args.members is None else _member_runs(args.members)
    res = study(point, args.family, workers=args.workers, runs=runs, log=True)
    return _with_dataset(res, to_dataset, args)


@verb(
    "path",
    "observable path with branch switching -> netCDF + summary",
    BILAYER,
    WIDTH,
    DEPTH,
    MESH.but(help=None),
    DEGREE,
    DISCRETISATION,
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
    option(
        "--bar",
        choices=("auto", "none", *MEMBERS),
        default="auto",
        help="explore the observable path once more on this discretisation: every observable "
        "point's relative error bar |g - g_bar| / |g| and every branch verdict decided by "
        "both (the summary's bars); auto: the production's p - 1 for the production "
        f"discretisation ({PRODUCTION}, the default), none otherwise",
    ),
    OUT,
    CONFIG,
)
def cmd_path(args):
    """The observable path on the production discretisation unless ``--mesh`` / ``--degree``
    / ``--discretisation`` name another, with its bar member's bars (``--bar``)."""
    from wrinkle import io
    from wrinkle.path.bars import bar_attrs, bar_member, explore_with_bars
    from wrinkle.path.convergence import Point
    from wrinkle.path.formats import exploration_dataset, log_exploration

    production_unless_named(args)
    loc, Lcrw, model, prob = _exploration_problem(args)
    bar = bar_member(model.identity["discretisation"], args.bar)
    log.info("model: L = %.4f h_f, depth %.1f h_f, %d dofs", model.length, model.depth, model.ndof)
    point = Point(*_point_args(args), args.max_depth, args.growth_max_factor, args.growth_max)
    span = growth_span(loc.g_f, args.growth_max_factor, args.growth_max)
    crease = not args.no_crease_pathway
    ex, out = explore_with_bars(prob, point, span, bar, args.max_steps, crease, Lcrw)
    ds = exploration_dataset(ex, prob)
    ds.attrs.update(**identity_attrs(model.level, model.degree), L_crw=Lcrw, g_f_cr_exact=loc.g_f)
    ds.attrs.update(bar_attrs(out))
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=ex.runtime_s)
    log_exploration(ex)
    return out
