"""An exploration's own error bar: the production discretisation and its bar member.

The production discretisation of the post-critical stage
(:data:`wrinkle.fe.families.PRODUCTION`, p = 5 at 6 elements per wavelength) is chosen by the
discretisation study as the cheapest whose error after B1 is within 1e-3; its bar member
(:data:`~wrinkle.fe.families.PRODUCTION_BAR`, p = 4 on the same mesh) explores the same
observable path once more. Per observable bifurcation point (matched by label, as a
refinement family matches its members, :func:`wrinkle.path.convergence.study`):

- ``error_bar`` = ``|g_p - g_(p-1)| / |g_p|``, relative, the production value ``g_p``'s bar,
  where both members name the same eigenmode (else None: the point is ``unresolved``).
  The difference of successive degrees on one mesh bounds the error of the finer one where
  p-convergence is faster than geometric by a factor 2 or more; the discretisation study
  checks this out of sample (``bar_check``: against p = 6 at its three points, every bar
  covers the reference's error);
- ``verdict``: the stability of the branch born there, the production's where the two
  members agree, else ``unresolved`` (:func:`wrinkle.path.convergence._verdict`);
- near-ties are re-decided against the bar (:func:`wrinkle.path.convergence._settle_ties`).

The same is done for a subcritical child's fold and restabilisation growths."""

from __future__ import annotations

import logging
import math

from wrinkle.fe.families import CANONICAL, MEMBERS, PRODUCTION, PRODUCTION_BAR

logger = logging.getLogger(__name__)

#: the relative error bar a post-critical growth is wanted within (issue target; the
#: discretisation study's ``target``)
BAR_TARGET = 1e-3


def bar_member(label, bar="auto"):
    """The bar member of a run on discretisation ``label`` (a canonical catalogue label, ``""``
    for one off the catalogue): ``bar`` itself where it names a member, None for ``"none"``;
    ``"auto"``: :data:`PRODUCTION_BAR` for :data:`PRODUCTION`, else None (no bar)."""
    if bar == "none":
        return None
    if bar == "auto":
        return PRODUCTION_BAR if label == PRODUCTION else None
    if bar not in MEMBERS:
        raise ValueError(f"--bar: unknown discretisation {bar!r} (known: {', '.join(MEMBERS)})")
    if label not in MEMBERS:
        raise ValueError(
            "--bar: the run's discretisation is not a catalogue member (give --discretisation)"
        )
    if CANONICAL[bar] == label:
        raise ValueError(f"--bar: {bar} is the run's own discretisation")
    return CANONICAL[bar]


def bar_attrs(summary) -> dict:
    """The netCDF attributes of an exploration's bars: ``bar_member`` and ``bar_worst`` (the
    largest relative bar, NaN where a point has none); empty without bars."""
    b = summary.get("bars")
    if not b:
        return {}
    worst = math.nan if b["worst"] is None else b["worst"]
    return {"bar_member": b["members"][0], "bar_worst": worst}


def explore_with_bars(prob, point, span, bar, max_steps, crease_pathway, L_crw):
    """``(exploration, summary)`` of :func:`wrinkle.path.explore.explore` on ``prob`` over the
    growth ``span`` (``point.max_depth`` points switched at, ``max_steps`` per branch), the
    summary with its ``bars`` (:func:`pair_bars`) from the bar member ``bar`` exploring the
    observable path of ``point`` once more (none where ``bar`` is None)."""
    from wrinkle.path.convergence import run_member
    from wrinkle.path.explore import explore
    from wrinkle.path.formats import exploration_summary, member_summary

    ex = explore(
        prob, *span, max_depth=point.max_depth, max_steps=max_steps, crease_pathway=crease_pathway
    )
    model = prob.model
    out = exploration_summary(ex, model, L_crw)
    if bar is None:
        return ex, out
    logger.info("bar member %s: the observable path once more", bar)
    other = run_member(point, MEMBERS[bar], max_steps=max_steps)
    mine = member_summary(ex, model, ex.runtime_s)
    out["bars"] = pair_bars(point, [other, mine], [bar, model.identity["discretisation"]])
    out["bars"]["bar_member_dofs"] = other["dofs"]
    for p in out["bars"]["points"]:
        b, g = p["error_bar"], at(p)
        logger.info(
            f"{p['name']:4s} {g:.6f} bar {'-' if b is None else f'{b:.1e}'} {verdict_of(p)}"
        )
    return ex, out


def at(p) -> float:
    """Where a bar-carrying point lies: the production's ``g_f``, the bar member's where only
    it found the point."""
    return p["g_f"] if p["g_f"] is not None else p["g_f_bar_member"]


def disagree(p) -> bool:
    """Whether a bar-carrying point (:func:`pair_bars`) leaves the branch born there
    undecided: one member lacks it, the members name other modes (or waves), or their
    stability verdicts differ (one of them tied, or one with a verdict, the other without)."""
    if not p["mode_agrees"]:
        return True
    return p["verdict"] == "unresolved" and any(f is not None for f in p["stable"])


def verdict_of(p) -> str:
    """The branch verdict of a bar-carrying point: ``unresolved`` where the members
    :func:`disagree`, ``not probed`` where neither has one (the exploration's last point),
    else both members' ``stable`` / ``unstable``."""
    if disagree(p):
        return "unresolved"
    return "not probed" if all(f is None for f in p["stable"]) else p["verdict"]


def relative(a, b):
    """``|b - a| / |b|``, None where either is missing."""
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return abs(b - a) / abs(b)


def pair_bars(point, runs, labels) -> dict:
    """The production run's bars from its bar member: ``runs`` the two member runs
    (:func:`wrinkle.path.formats.member_summary`), the bar member first, ``labels`` their
    catalogue labels. Returns ``{members, points, folds, ties, observable_path, bar_member,
    worst, target, bar_member_runtime_s}``: per observable point its production ``g_f``, the
    bar member's, both modes, ``error_bar`` (relative; None where the modes differ) and the
    branch ``verdict``; ``observable_path``: the production's with its ties re-decided
    against the bars (``bar_member``: the bar member's path, ties, points and stop, alike);
    ``worst``: the largest bar (None where a point has none)."""
    from wrinkle.path.convergence import study

    members = tuple(MEMBERS[x] for x in labels)
    runs = [dict(r, member={"label": CANONICAL[x]}) for r, x in zip(runs, labels, strict=True)]
    res = study(point, members=members, runs=[_with_point(r, point) for r in runs])
    verdicts = {b["origin"]: b for b in res["branches"]}
    points = []
    for q in res["points"]:
        other, mine = q["g_f"]
        points.append(
            {
                "name": q["name"],
                "g_f": mine,
                "g_f_bar_member": other,
                "mode": q["mode"][1],
                "mode_bar_member": q["mode"][0],
                "waves": q["waves"][1],
                "mode_agrees": bool(q["mode_agrees"]),
                "error_bar": relative(other, mine) if q["mode_agrees"] else None,
                "stable": verdicts[q["name"]]["stable"],
                "verdict": verdicts[q["name"]]["verdict"],
            }
        )
    folds = [
        {
            "origin": f["origin"],
            "quantity": f["quantity"],
            "g_f": f["g_f"][1],
            "g_f_bar_member": f["g_f"][0],
            "error_bar": relative(*f["g_f"]),
        }
        for f in res["folds"]
    ]
    bars = [p["error_bar"] for p in points] + [f["error_bar"] for f in folds]
    other, production = res["members"]
    return {
        "members": list(labels),
        "points": points,
        "folds": folds,
        "ties": production["ties"],
        "observable_path": production["observable_path"],
        # the bar member's own path, its ties re-decided against the bars as the production's
        "bar_member": {
            "observable_path": other["observable_path"],
            "ties": other["ties"],
            "stop": other["stop"],
            "points": runs[0]["points"],
        },
        "worst": None if None in bars else max(bars, default=0.0),
        "target": BAR_TARGET,
        "bar_member_runtime_s": runs[0]["runtime_s"],
    }


def _with_point(run, point):
    from dataclasses import asdict

    return dict(run, point=asdict(point))


def unresolved_from(bars) -> float | None:
    """The growth from which the production's observable path is not decided by its bar:
    where the first point lies that the members :func:`disagree` on (:func:`at`); None where
    they agree on every point."""
    return next((at(p) for p in bars["points"] if disagree(p)), None)
