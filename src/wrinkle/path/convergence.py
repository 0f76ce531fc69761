"""Refinement families of the FE discretisation at one bilayer point (``wrinkle convergence``).

A family refines one resolution of the plane-strain model and keeps the others (the catalogue
:data:`wrinkle.fe.families.FAMILIES`): the element degree ``p`` on one mesh, the mesh level
(all densities together), the film's element rows, the elements per wavelength, or the
substrate's grading (first row and growth ratio). Each member explores the observable path
(:func:`explore`, no crease pathway). Per bifurcation point of that path (``B1``, ``B2``, ...,
matched by label): ``g_f`` per member with its dofs and run time, the eigenmode each member
named and whether they agree, and, where the three members found the same mode, the family's
extrapolated value, relative error bar, observed order and contraction
(:func:`wrinkle.refinement.study_family`). Per branch the point leads onto: the stability
verdict per member (a stable child, or none) and the verdict that counts, the two finest
members' where they agree, else ``unresolved``. A subcritical child's fold and restabilisation
growths are studied like the points.

Near-ties (:class:`wrinkle.path.patterns.Tie`): where a member's two stable children
of a point lose stability with fates that differ, the member's verdict at the kept child's
next point counts only if their gap exceeds the family's error estimate of that member's
``g_f`` there (:func:`member_error`); otherwise it, and the member's verdicts at every later
point, are ``tied`` (-2 in ``stable_branch``), so the branch verdict is ``unresolved`` where
one of the two finest members is tied. Without an error estimate (a member alone with its
mode) a tie whose fates differ is never resolved.
"""

from __future__ import annotations

import copy
import logging
import math
import os
import time
from dataclasses import dataclass

from wrinkle.bilayer import Bilayer
from wrinkle.fe.families import CANONICAL, MEMBERS, Member, family
from wrinkle.path.patterns import TIED, UNRESOLVED, mark_tied, tied_labels, ties_of
from wrinkle.path.span import GROWTH_MAX, GROWTH_MAX_FACTOR, growth_span
from wrinkle.refinement import study_family

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Point:
    """The bilayer point and the exploration settings a study runs at (lengths in L_crw)."""

    mu_ratio: float
    growth_ratio: float
    width_over_lcrw: float
    nu: float = 0.49
    depth_over_lcrw: float = 30.0
    max_depth: int = 3  # observable bifurcation points switched at
    growth_max_factor: float = GROWTH_MAX_FACTOR  # the span: wrinkle.path.span.growth_span
    growth_max: float = GROWTH_MAX
    # the stable states a tie's other child meets, followed to their loss of stability (Fig 9)
    tie_states: bool = False

    @property
    def bilayer(self) -> Bilayer:
        return Bilayer(self.mu_ratio, self.growth_ratio, self.nu)


def run_member(point: Point, member: Member, max_steps=150) -> dict:
    """One member's observable path: its points and their branches' verdicts, dofs, time
    (``max_steps`` per branch, :func:`~wrinkle.path.explore.explore`'s)."""
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.explore import explore
    from wrinkle.path.formats import member_summary

    loc, _, model, prob = exploration_problem(
        point.bilayer,
        point.width_over_lcrw,
        point.depth_over_lcrw,
        member.level,
        member.degree,
    )
    t0 = time.perf_counter()
    ex = explore(
        prob,
        *growth_span(loc.g_f, point.growth_max_factor, point.growth_max),
        max_depth=point.max_depth,
        max_steps=max_steps,
        crease_pathway=False,
        log=None,
        tie_states=point.tie_states,
    )
    return member_summary(ex, model, time.perf_counter() - t0)


def _run(args):
    return run_member(*args)


def member_run(point: Point, label: str, log=False) -> dict:
    """One member's run (:func:`run_member`) with what identifies it (the member and the
    point), JSON-ready: a job of its own (``wrinkle convergence --member``), combined into
    a family by :func:`study` (``runs``). ``log``: one line with its points."""
    from dataclasses import asdict

    if label not in MEMBERS:
        raise ValueError(f"--member: unknown member {label!r} (known: {', '.join(MEMBERS)})")
    label = CANONICAL[label]
    run = run_member(point, MEMBERS[label])
    member = MEMBERS[label].to_dict()
    del member["value"]  # a family's refinement parameter, not the run's: each family has its own
    if log:
        logger.info(f"{label}: " + ", ".join(f"{p['name']} {p['g_f']:.6f}" for p in run["points"]))
    return {"member": member, "point": asdict(point), **run}


def _check_runs(point: Point, fam, runs):
    """The given member runs are the family's members, in its order, at this point."""
    from dataclasses import asdict

    labels = [r.get("member", {}).get("label") for r in runs]
    want = [CANONICAL.get(m.label, m.label) for m in fam]
    if labels != want:
        raise ValueError(
            f"--members: the family's members are {', '.join(want)} in this order, "
            f"got {', '.join(str(x) for x in labels)}"
        )
    here = asdict(point)
    defaults = asdict(Point(point.mu_ratio, point.growth_ratio, point.width_over_lcrw))
    for r in runs:
        # a run written before a setting existed ran at its default
        there = {k: r.get("point", {}).get(k, defaults[k]) for k in here}
        diff = [k for k in here if not _same(here[k], there.get(k))]
        if diff:
            raise ValueError(
                f"--members: member {r['member']['label']} ran at another point "
                f"({', '.join(f'{k} {there.get(k)} != {here[k]}' for k in diff)})"
            )


def _same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return b is not None and a is not None and math.isclose(float(a), float(b), rel_tol=1e-12)
    return a == b


def degree_family(members) -> bool:
    """Members that differ in the element degree only (one mesh): their bar has a floor, a
    third of the last change (:func:`wrinkle.refinement.study_family`)."""
    return len({m.level for m in members}) == 1 and len({m.degree for m in members}) == len(members)


def _finite(x):
    """JSON has no inf/NaN: None for a non-finite number."""
    return None if x is None or not math.isfinite(x) else float(x)


def family_quantity(name, values, members, runs, key):
    """Extrapolation of one quantity over the members (None where a member lacks it)."""
    xs = [None if v is None else v.get(key) for v in values]
    out = {
        "g_f": xs,
        "dofs": [r["dofs"] for r in runs],
        "runtime_s": [r["runtime_s"] for r in runs],
    }
    if len(xs) == 3 and all(x is not None and math.isfinite(x) for x in xs):
        f = study_family(
            name,
            [m.value for m in members],
            xs,
            out["dofs"],
            out["runtime_s"],
            last_change_floor=degree_family(members),
        )
        out.update(
            g_f_extrapolated=_finite(f.extrapolated),
            error_bar=_finite(f.error_bar / abs(f.extrapolated)),
            observed_order=_finite(f.observed_order),
            contraction=_finite(f.ratio),
            asymptotic=f.asymptotic,
        )
    else:
        out.update(
            g_f_extrapolated=None,
            error_bar=None,
            observed_order=None,
            contraction=None,
            asymptotic=False,
        )
    return out


def _verdict(flags, modes):
    """The verdict that counts: the two finest members' where they reached the point, named
    the same mode there and agree on the branch's stability; else ``unresolved``."""
    if len(flags) < 2 or None in flags[-2:] or None in modes[-2:] or modes[-2] != modes[-1]:
        return UNRESOLVED
    if TIED in flags[-2:]:
        return UNRESOLVED
    a, b = flags[-2:]
    return UNRESOLVED if a != b else ("stable" if b else "unstable")


def member_error(q, i):
    """The family's relative error estimate of member ``i``'s ``g_f`` at a study point ``q``:
    its distance from the extrapolated value plus the bar; where not extrapolated, its largest
    distance from the other members that named the same mode; None where it has no value or
    no such member."""
    if q is None or q["g_f"][i] is None:
        return None
    g = q["g_f"][i]
    if q.get("g_f_extrapolated") is not None:
        ext = q["g_f_extrapolated"]
        return abs(g - ext) / abs(ext) + float(q["error_bar"])
    same = [
        x
        for j, x in enumerate(q["g_f"])
        if j != i
        and x is not None
        and q["mode"][j] == q["mode"][i]
        and q["waves"][j] == q["waves"][i]
    ]
    return max(abs(g - x) for x in same) / abs(g) if same else None


def _settle_ties(runs, points):
    """Re-decide every member's near-ties against the family's error estimate of its ``g_f``
    at the point each one decides (:func:`member_error`; unknown: never resolved); the
    study's choice is written into the tie (``choice``, with ``tolerance``; the member's own
    in ``choice_in_member``). Returns per member the set of point names whose verdict is
    tied (:func:`wrinkle.path.patterns.tied_labels`); a member's observable path beyond the first is
    relabelled (:func:`wrinkle.path.patterns.mark_tied`)."""
    by_name = {q["name"]: q for q in points}
    out = []
    for i, r in enumerate(runs):
        ties = ties_of(r)
        for t in ties:
            if t.choice_in_member is None:
                t.choice_in_member = t.choice
            t.tolerance = member_error(by_name.get(t.decides), i)
            t.choice = t.decide(math.inf if t.tolerance is None else t.tolerance)
        if "ties" in r:
            r["ties"] = [t.to_dict() for t in ties]
        undecided = tied_labels([p["name"] for p in r["points"]], ties)
        kept = r.get("observable_path_kept", r["observable_path"])  # before the member's ties
        obs = [(o["g_f_from"], o["g_f_to"], o["pattern"]) for o in kept]
        r["observable_path"] = [
            {"g_f_from": a, "g_f_to": b, "pattern": c} for a, b, c in mark_tied(obs, ties)
        ]
        out.append(undecided)
    return out


def _fate_flag(fate):
    """A fate's stability verdict: a stable branch there (True), none (False), or no verdict
    (None: not reached, not probed, or stable to the end of the span)."""
    if fate is None or fate.get("outcome") not in ("stable branch", "jump"):
        return None
    return fate["outcome"] == "stable branch"


def _end_key(x):
    return math.inf if x.get("g_f_to") is None else x["g_f_to"]


def _state_ends(fate):
    """Where the states a fate's stable children are lose stability
    (:func:`wrinkle.path.explore._state_ends`), earliest first: ``[{g_f, mode, waves}]``
    (``g_f`` None for a state stable to the end of the span, last; then no mode)."""
    states = (fate or {}).get("states") or []
    ends = [{"g_f": x["g_f_to"], "mode": x["mode"], "waves": x["waves"]} for x in states]
    return sorted(ends, key=lambda x: math.inf if x["g_f"] is None else x["g_f"])


def _modes(per):
    return [None if p is None or p.get("mode") is None else (p["mode"], p["waves"]) for p in per]


def _studied(name, per, fam, runs, finest=None):
    """:func:`family_quantity` of ``g_f`` over ``per`` (one dict or None per member), with the
    modes, extrapolated only where the members named the same mode (all of them, or the
    ``finest`` ones: ``mode_agrees`` says which held): different instabilities have nothing
    to extrapolate."""
    modes = _modes(per)
    judged = modes if finest is None else modes[-finest:]
    agrees = None not in judged and len(set(judged)) == 1
    q = family_quantity(name, per, fam, runs, "g_f")
    if not agrees:
        q.update(g_f_extrapolated=None, error_bar=None, observed_order=None, contraction=None)
        q["asymptotic"] = False
    return {
        "mode": [None if m is None else m[0] for m in modes],
        "waves": [None if m is None else m[1] for m in modes],
        "mode_agrees": agrees,
        **q,
    }


def _range_end(name, ends, fam, runs):
    """Where the last of the states born at an onset loses stability, per member (the end of
    their stable ranges' union; None where a member followed none or one stays stable to the
    end of the span), extrapolated where the two finest members' last state loses it at a
    point of the same mode (``mode_agrees``; the coarsest may end another of the states:
    0.06 % at Fig 9's L = 5 L_crw, level 3 p = 3), with the members' modes."""
    last = [
        None if not e or any(x["g_f"] is None for x in e) else max(e, key=lambda x: x["g_f"])
        for e in ends
    ]
    return _studied(name, last, fam, runs, finest=2)


def other_children(runs, fam):
    """Per point with two stable children (a tie, matched by its origin's label): where the
    other child loses stability (the ``onset`` of the states it meets there) over the
    members, extrapolated like a point; the stability of the branch born there per member
    and the two finest members' verdict (:func:`_verdict`). Where the members followed those
    states (``Point.tie_states``): where each loses stability in turn (``ends``, grouped by
    the eigenmode there, so that one state is matched over the members: a point's +-phi
    children are distinct states on the finite model), and where the last of them does
    (``range_end``, :func:`_range_end`): the stable range ``[onset, range_end]`` with an
    error bar on both ends; per member what each state meets there (``end_outcomes``: a
    stable branch, or a jump)."""
    ties = [ties_of(r) for r in runs]
    origins = []
    for t in (t for member in ties for t in member):
        if t.other and t.origin not in origins:
            origins.append(t.origin)
    out = []
    for o in origins:
        per = [next((t.other for t in mine if t.origin == o and t.other), None) for mine in ties]
        onset = [None if f is None or f.get("g_f") is None else f for f in per]
        flags = [_fate_flag(f) for f in per]
        ends = [_state_ends(f) for f in per]
        groups = []
        for e in ends:
            for x in e:
                if x["mode"] is not None and (x["mode"], x["waves"]) not in groups:
                    groups.append((x["mode"], x["waves"]))
        by_mode = [
            [next((x for x in e if (x["mode"], x["waves"]) == g), None) for e in ends]
            for g in groups
        ]
        followed = any((f or {}).get("states") for f in per)
        states = [(f or {}).get("states") or [] for f in per]
        out.append(
            {
                "origin": o,
                "name": f"{o} other child",
                **_studied(f"{o} other child", onset, fam, runs),
                "stable": flags,
                "verdict": _verdict(flags, _modes(onset)),
                "ends": [
                    {
                        "end_mode": f"{g[0]} ({g[1]:g} waves)",
                        **_studied(f"{o} other child's state ending {g[0]}", per_g, fam, runs),
                    }
                    for g, per_g in zip(groups, by_mode, strict=True)
                ],
                "range_end": _range_end(f"{o} other child's states' end", ends, fam, runs)
                if followed
                else None,
                # per member: what each state meets where it loses stability, earliest first
                "end_outcomes": [
                    [x.get("outcome", "-") for x in sorted(st, key=_end_key)] for st in states
                ],
            }
        )
    return out


def study(point: Point, family_name="p", workers=1, members=None, runs=None, log=False) -> dict:
    """Every observable point's ``g_f`` over the family's members, extrapolated with its error
    bar, and every branch's verdict (see the module docstring); ``members`` overrides the
    family's (a test's coarse family); ``runs``: the members' runs done already
    (:func:`member_run`, one job each), in the family's order; the study's ``runtime_s`` is
    then the sum of theirs. ``log``: one line per point. JSON-ready."""
    out = _study(point, family_name, workers, members, runs)
    if log:
        for p in out["points"]:
            ext = p["g_f_extrapolated"]
            logger.info(
                f"{p['name']:4s} {'/'.join(str(m) for m in p['mode']):48s} "
                + " ".join("-" if x is None else f"{x:.6f}" for x in p["g_f"])
                + ("" if ext is None else f"  -> {ext:.6f} +- {p['error_bar']:.1e}")
            )
    return out


def _study(point: Point, family_name, workers, members, runs) -> dict:
    what, fam = family(family_name) if members is None else ("given members", tuple(members))
    jobs = [(point, m) for m in fam]
    t0 = time.perf_counter()
    if runs is not None:
        _check_runs(point, fam, runs)
        runs = copy.deepcopy(list(runs))  # the ties are re-decided in place
        t0 -= sum(r["runtime_s"] for r in runs)
    elif workers > 1:
        from wrinkle.datasets import single_threaded_pool

        os.environ["NUMBA_NUM_THREADS"] = "1"  # read by the spawned workers' numba
        with single_threaded_pool(min(workers, len(jobs))) as ex:  # the finest (longest) first
            runs = list(ex.map(_run, jobs[::-1]))[::-1]
    else:
        runs = [run_member(*j) for j in jobs]
    names = []
    for r in runs:
        for p in r["points"]:
            if p["name"] not in names:
                names.append(p["name"])
    points, branches, folds = [], [], []
    pers = {}
    for name in names:
        per = [next((p for p in r["points"] if p["name"] == name), None) for r in runs]
        pers[name] = per
        points.append({"name": name, **_studied(name, per, fam, runs)})
    undecided = _settle_ties(runs, points)
    for name, q in zip(names, points, strict=True):
        per = pers[name]
        modes = [None if p is None else (p["mode"], p["waves"]) for p in per]
        agrees = q["mode_agrees"]
        stable = [
            None if p is None else (TIED if name in u else p["stable_branch"])
            for p, u in zip(per, undecided, strict=True)
        ]
        branches.append({"origin": name, "stable": stable, "verdict": _verdict(stable, modes)})
        for key in ("fold_g_f", "restabilises_g_f"):  # of the same child in every member
            if agrees and any(p[key] is not None for p in per):
                folds.append(
                    {"origin": name, "quantity": key, **family_quantity(name, per, fam, runs, key)}
                )
    return {
        "mu_ratio": point.mu_ratio,
        "growth_ratio": point.growth_ratio,
        "nu": point.nu,
        "width_over_lcrw": point.width_over_lcrw,
        "depth_over_lcrw": point.depth_over_lcrw,
        "family": family_name if members is None else "custom",
        "refines": what,
        "members": [
            {
                **m.to_dict(),
                "dofs": r["dofs"],
                "runtime_s": r["runtime_s"],
                "stop": r["stop"],
                "ties": r.get("ties", []),
                "observable_path": r["observable_path"],
            }
            for m, r in zip(fam, runs, strict=True)
        ],
        "points": points,
        "branches": branches,
        "folds": folds,
        "other_children": other_children(runs, fam),
        "runtime_s": time.perf_counter() - t0,
    }
