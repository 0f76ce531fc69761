"""Rows of the path stage: stable patterns on the observable path (uniform growth,
L = 4 L_crw), the bifurcation sequences, the crease pathway, the path accuracy study and
the level check (phase-diagram points explored again on other meshes)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from wrinkle.continuation.engine import PARAMETER_LIMIT
from wrinkle.io import load_summary  # noqa: F401 (read by the other verify modules from here)
from wrinkle.path.patterns import TIED, TIED_PATTERN, first_decided, tied_labels, ties_of
from wrinkle.phase import phase_of
from wrinkle.verify import pair
from wrinkle.verify.report import (
    DIFFERS,
    NOT_REPRODUCED,
    PAIR_MEMBERS,
    REPRODUCED,
    UNRESOLVED,
    Row,
    agreement_row,
    by_family_verdict,
    by_value,
    by_verdict,
    decided,
    error_row,
    family_decided,
    value_row,
    yes_no,
)

#: the uniform-growth sequences of paper Sec. 5.1 (paper_values.yaml phase_uniform_growth,
#: mu_*, in words there): eigenmode at B1, B2, ... and whether the branch born there is stable
PAPER_SEQUENCES = {
    1.5: [("sinusoidal", False), ("anti-symmetric", False)],
    2.0: [("sinusoidal", True), ("period-quadrupling", False), ("anti-symmetric", False)],
    10.0: [
        ("sinusoidal", True),
        ("period-doubling", True),
        ("period-quadrupling", False),
        ("anti-symmetric", False),
    ],
    50.0: [
        ("sinusoidal", True),
        ("period-doubling", True),
        ("period-quadrupling", True),
        ("anti-symmetric", False),
    ],
}

NAMING = (
    "naming: the eigenmode where period doubling loses stability has its harmonics at "
    "3.5/4.5 waves (gcd 1, odd about the mid-width): by period we call it anti-symmetric; "
    "as a one-hump amplitude modulation of the 4 waves it is the paper's period quadrupling "
    "(README, 'Naming of the modes')"
)

#: the three observable verdicts per run, and the paper's threshold key of each
VERDICTS = {
    "sinusoidal": "stable_sinusoidal_for_mu_ratio_above",
    "doubling": "stable_period_doubling_for_mu_ratio_above",
    "after": "stable_period_quadrupling_for_mu_ratio_above",
}
VERDICT_WORDS = {
    "sinusoidal": ("stable sinusoidal", "no stable sinusoidal"),
    "doubling": ("stable period doubling", "no stable period doubling"),
    "after": ("stable branch after doubling", "none (jump)"),
}


def run_point(path):
    """``(mu_ratio, growth_ratio, width)`` from ``.../mu_ratio~M/growth_ratio~G/width~W.json``."""
    try:
        parts = dict(p.split("~") for p in Path(path).with_suffix("").parts[-3:])
        return float(parts["mu_ratio"]), float(parts["growth_ratio"]), float(parts["width"])
    except (ValueError, KeyError):
        raise ValueError(f"{path}: not a .../mu_ratio~M/growth_ratio~G/width~W.json name") from None


def mesh_level(q):
    """The mesh level ``K`` of a check file: ``.../mesh~K.json`` or ``.../mesh~K/blocks~B.json``."""
    m = re.search(r"mesh~(\d+)", str(q))
    if m is None:
        raise ValueError(f"{q}: no mesh~K in the file name")
    return int(m.group(1))


def num_str(x):
    return f"{float(x):g}"


def _after(phases):
    return any(
        a == "period doubling" and b not in ("crease", "jump", "flat")
        for a, b in zip(phases, phases[1:], strict=False)
    )


def phase_verdict(phases, phase):
    """Phase ``phase`` observed on the observable path (phase names, :mod:`wrinkle.phase`;
    ``"after doubling"``: a stable pattern follows period doubling): True where it is observed
    before any ``unresolved`` interval, :data:`~wrinkle.path.patterns.TIED` where that interval (the
    path hangs on which of two near-tied children is followed) comes first, else False."""
    found = _after if phase == "after doubling" else (lambda ph: phase in ph)
    if "unresolved" not in phases:
        return found(phases)
    return True if found(phases[: phases.index("unresolved")]) else TIED


def observable_verdicts(summary):
    """The three verdicts of one run from its observable path: a stable sinusoid, stable
    period doubling, and a stable pattern after doubling."""
    phases = [phase_of(o["pattern"]) for o in summary["observable_path"]]
    return {
        "sinusoidal": phase_verdict(phases, "sinusoidal"),
        "doubling": phase_verdict(phases, "period doubling"),
        "after": phase_verdict(phases, "after doubling"),
    }


def tied_points(summary):
    """Labels of the observable points whose verdict hangs on a near-tie of two children (the
    run's unresolved ties, :func:`wrinkle.path.patterns.tied_labels`)."""
    labels = [
        p["label"] for p in summary["bifurcation_points"] if p.get("on_observable_path", True)
    ]
    return tied_labels(labels, ties_of(summary))


def agreed_beyond(summary):
    """``(labels, agreed)``: the observable points beyond the next point of a near-tie the
    run called ``agrees`` (both children meet the same fate at that next point,
    :meth:`wrinkle.path.patterns.Tie.decide`), and whether there is such a tie. Which child
    was kept there is not decided (measured: at mu_f/mu_s = 50 the children of B2 lose
    stability 7.8e-11 apart, and a rounding-level change of the kernels swapped them), and
    the tie was compared at its next point only: the points beyond it, and where the
    exploration ends, are undecided for the bifurcation sequence."""
    labels = [
        p["label"] for p in summary["bifurcation_points"] if p.get("on_observable_path", True)
    ]
    first = first_decided(labels, ties_of(summary), "agrees")
    return (set(), False) if first is None else (set(labels[first + 1 :]), True)


def by_structure(pts, tied=()):
    """``[(mode, stable branch)]`` with the paper's name for the side-band mode where period
    doubling loses stability (odd, at N -+ 1/2 waves of the N-wave wrinkle: the one-hump
    modulation the paper calls period quadrupling; see NAMING); other names unchanged. The
    points labelled in ``tied`` (:func:`tied_points`) have the verdict :data:`TIED`."""
    out, first = [], None
    for k, p in enumerate(pts):
        mode = p["mode"]
        if first is None and mode == "sinusoidal":
            first = p["waves"]
        after = k > 0 and pts[k - 1]["mode"] == "period-doubling"
        side_band = first is not None and abs(abs(p["waves"] - first) - 0.5) < 1e-9
        if mode == "anti-symmetric" and after and side_band:
            mode = "period-quadrupling"
        out.append((mode, TIED if p["label"] in tied else bool(p["stable_branch"])))
    return out


def level_check_points(cfg):
    """The level check's points ``[(mu_ratio, growth_ratio, meshes)]`` from the config."""
    c = (cfg.get("accuracy_path", {}) or {}).get("level_check") or {}
    return [
        (float(p["mu_ratio"]), float(p["growth_ratio"]), p["meshes"]) for p in c.get("points", [])
    ]


def _check_width(cfg):
    c = (cfg.get("accuracy_path", {}) or {}).get("level_check") or {}
    return float(c.get("width_over_lcrw", 4))


def level_evidence(check_jsons, paths, cfg):
    """The level check: phase-diagram points explored again at other mesh levels. One dict
    per point explored at the scene's mesh (``paths``) and at least one other level
    (``check_jsons``, ``.../mu_ratio~M/growth_ratio~G/width~W/mesh~K.json``): the point, the
    scene's level and, per level, the summary, its observable patterns, its three verdicts
    (:func:`observable_verdicts`) and the bifurcation structure (:func:`by_structure`)."""
    key = pair.scene_key(cfg)
    if key[0] != 3 or not float(key[1]).is_integer():
        return []  # the scene's explorations are not on the 16-node ladder the check climbs
    level = int(key[1])
    w = _check_width(cfg)
    out = []
    for mu, rg, _ in level_check_points(cfg):
        key = f"mu_ratio~{num_str(mu)}/growth_ratio~{num_str(rg)}/"
        base = next((p for p in paths if key in p), None)
        at = f"{key}width~{num_str(w)}/mesh~"  # (Fig 9's checks share the directory)
        checks = [q for q in check_jsons if at in q]
        if base is None or not checks:
            continue
        by = {}
        for lev, p in [(level, base)] + [(mesh_level(q), q) for q in checks]:
            d = load_summary(p)
            by[lev] = {
                "summary": d,
                "patterns": [o["pattern"] for o in d["observable_path"]],
                "structure": by_structure(d["bifurcation_points"], tied_points(d)),
                **observable_verdicts(d),
            }
        out.append({"point": {"mu_ratio": mu, "growth_ratio": rg}, "level": level, "by_level": by})
    return out


def _at(e, mu, rg):
    return np.isclose(e["point"]["mu_ratio"], mu) and np.isclose(e["point"]["growth_ratio"], rg)


def evidence_at(evidence, mu, rg):
    """The level check's entry at ``(mu, rg)``, or None."""
    return next((e for e in evidence or [] if "by_level" in e and _at(e, mu, rg)), None)


def convergence_at(evidence, mu, rg):
    """The p family's entry at ``(mu, rg)`` (:func:`convergence_evidence`), or None."""
    return next((e for e in evidence or [] if "members" in e and _at(e, mu, rg)), None)


def convergence_id(mu, rg, w, family="p"):
    return f"path.convergence.mu{mu:g}.rg{rg:g}.w{w:g}.{family}"


def convergence_evidence(files, width=4.0):
    """The ``wrinkle convergence --family p`` summaries at ``L = width L_crw`` as evidence
    entries: the point, and per member its discretisation key ``(degree, mesh level)`` (the
    keys sort as the members' accuracy: level 3 at p = 4 is finer than level 4 at p = 3) with
    the three observable verdicts of its observable path (:func:`observable_verdicts`)."""
    out = []
    for f in files:
        d = load_summary(f)
        if d.get("family") != "p" or not np.isclose(d["width_over_lcrw"], width):
            continue
        members = {}
        for m in d["members"]:
            if m.get("mesh_level") is None:
                raise ValueError(f"{f}: member {m['label']} is not on a mesh level")
            key = (int(m["degree"]), int(m["mesh_level"]))
            members[key] = observable_verdicts({"observable_path": m["observable_path"]})
        out.append(
            {
                "point": {"mu_ratio": d["mu_ratio"], "growth_ratio": d["growth_ratio"]},
                "width": float(d["width_over_lcrw"]),
                "members": members,
                "summary": d,
            }
        )
    return out


def check_id(mu, rg, lev):
    return f"path.level_check.mu{mu:g}.rg{rg:g}.mesh{lev}"


#: the observable points a verdict rests on: B1 for the sinusoid, up to B2 for period
#: doubling, up to B3 for what follows it
POINTS_OF = {"sinusoidal": 1, "doubling": 2, "after": 3}

#: why a verdict without a converged family stays unresolved, and what would decide it
NO_FAMILY = (
    "not decided: no refinement family that shows convergence here (one discretisation, or "
    "16-node levels that agree but are percents off the converged growths beyond B1); the p "
    "family at this point (config convergence.points) would decide it"
)


#: why a verdict stays unresolved where a p family ran but does not decide it
NOT_CONVERGED = (
    "not decided: the p family here does not show convergence up to this verdict's points "
    "(its two finest members more than 1 % apart or with other modes, or bars that do not "
    "resolve the order of neighbouring points: wrinkle.verify.path.family_converged)"
)


#: the verdicts on the path beyond B1 (the sinusoid's is decided at B1, converged on every
#: discretisation: the accuracy study's B1 rows against the exact solution)
POST_CRITICAL = ("doubling", "after")


def verdict_status(claim, levels, family):
    """The status of a verdict row: :func:`~wrinkle.verify.report.by_family_verdict` over the
    converged family ``family`` for a post-critical verdict, :func:`by_verdict` over the
    levels where ``family`` is None (a verdict decided at B1)."""
    if family is None:
        return by_verdict(claim, levels)
    return by_family_verdict(claim, levels, family, min_members=PAIR_MEMBERS)


def verdict_of(levels, family):
    """Our verdict as :func:`verdict_status` decides it (None: unresolved): over the
    converged family for a post-critical verdict (none without one), over the levels for the
    sinusoid (``family`` None)."""
    return decided(levels) if family is None else family_decided(levels, family, PAIR_MEMBERS)


def family_converged(c, n_points):
    """Whether the p family entry ``c`` (:func:`convergence_evidence`) shows convergence up
    to its ``n_points``-th observable point, with a bar that excludes the other outcome
    (:func:`points_converged` over its two finest members); every member finds each point
    with the same mode (so that the point is extrapolated: a family of three)."""
    points = c["summary"].get("points", [])
    if len(c["members"]) < 3 or not points:
        return False
    if any(len(set(q["mode"])) != 1 for q in points[:n_points]):
        return False
    stops = [m.get("stop", PARAMETER_LIMIT) for m in c["summary"].get("members", [])]
    return points_converged([(q["g_f"][-2:], q["mode"][-2:]) for q in points], stops, n_points)


def pair_converged(e, n_points):
    """:func:`points_converged` for a pair entry (:func:`wrinkle.verify.pair.evidence`): the
    exploration and its bar member."""
    pts = [
        ((q["g_f_bar_member"], q["g_f"]), (q["mode_bar_member"], q["mode"]))
        for q in e["bars"]["points"]
    ]
    return bool(pts) and points_converged(pts, e["stops"], n_points)


#: how an observable path ends where it is complete: a stop reason starting with one of these
#: (the growth limit, no stable branch at its last point where the system jumps, or the
#: surface's self-contact)
COMPLETE_STOPS = (PARAMETER_LIMIT, "no stable branch at ", "self-contact of the free surface")


def path_complete(stop) -> bool:
    """Whether an observable path that ended for ``stop`` has every point it will have: it
    reached the growth limit, or its last point has no stable branch (the jump), not a step
    budget, a depth or a limit point; or the surface's self-contact)."""
    return isinstance(stop, str) and stop.startswith(COMPLETE_STOPS)


def points_converged(points, stops, n_points):
    """Whether two discretisations' observable points ``[((g_coarse, g_fine), (mode, mode))]``
    show convergence up to the ``n_points``-th, with a bar that excludes the other outcome:
    there, both find the same instability at growths within :data:`CONVERGENCE_TOL` of each
    other (their difference is the bar of the finer), and the bars of neighbouring points
    (up to the next one, whose place ends the stretch the verdict is about) are smaller than
    the gap between them: the order of the events, which decides a branch's stability between
    them, is resolved. Where neither reaches the ``n_points``-th point and every run's observable
    path is complete (``stops``, :func:`path_complete`: they agree that the path has no such
    point, e.g. no period doubling at ``r_g = 0``, or it jumps before it), the points they have
    decide."""
    if len(points) < n_points and not all(path_complete(s) for s in stops):
        return False  # a run stopped short (step budget, depth): no point is not "none"
    bars = []
    for (a, b), (ma, mb) in points[:n_points]:
        if a is None or b is None or ma != mb:
            return False
        if not abs(b - a) <= CONVERGENCE_TOL * abs(b):  # (a NaN growth: not converged)
            return False
        bars.append((b, abs(b - a)))
    if len(points) > n_points and None not in points[n_points][0]:
        a, b = points[n_points][0]
        bars.append((b, abs(b - a)))
    return all(
        abs(g2 - g1) > e1 + e2 for (g1, e1), (g2, e2) in zip(bars[:-1], bars[1:], strict=True)
    )


def verdict_levels(evidence, mu, rg, kind, scene_key, scene_value):
    """``({(degree, mesh rank): verdict}, evidence ids, family)`` of verdict ``kind`` at
    ``(mu, rg)``: the scene's run (key ``scene_key``), the level check's 16-node levels where
    it ran there, the exploration's bar member where it has one (:mod:`wrinkle.verify.pair`;
    the scene's verdict is then its bar-decided one), and the p family's members where it ran
    there (:func:`convergence_evidence`; its member on the scene's mesh is the scene's run,
    which explores deeper). The keys sort coarse to fine. ``family``: the keys that decide
    a post-critical verdict, over them only (:func:`verdict_status`): the p family's where it
    shows convergence up to the verdict's points (:func:`family_converged`: three members, the
    finer discretisations), else the pair's where it does (:func:`pair_converged`), else
    empty; None for the sinusoid (not post-critical, :data:`POST_CRITICAL`)."""
    scene_key = pair.as_key(scene_key)
    e = evidence_at(evidence, mu, rg)
    levels, ids = {scene_key: scene_value}, []
    if e is not None:
        by = e["by_level"]
        levels.update({(3, k): by[k][kind] for k in by})
        ids = ["#" + check_id(mu, rg, k) for k in sorted(by) if (3, k) != scene_key]
    family = () if kind in POST_CRITICAL else None
    two = pair.at(evidence, mu, rg)
    if two is not None:
        levels.update({k: v[kind] for k, v in two["pair"].items()})
        if family is not None and pair_converged(two, POINTS_OF[kind]):
            family = tuple(two["keys"])
    c = convergence_at(evidence, mu, rg)
    if c is not None:
        for k, v in c["members"].items():  # the scene's own run where it is the same mesh
            levels.setdefault(k, v[kind])
        ids.append("#" + convergence_id(mu, rg, c["width"]))
        if family is not None and family_converged(c, POINTS_OF[kind]):
            family = tuple(sorted(c["members"]))  # a family of three, finer: it decides
    return levels, ids, family


def describe_discretisation(key):
    key = pair.as_key(key)
    name = pair.key_name(key)
    if name is not None:
        return name
    degree, level = key
    return f"level {level}" + ("" if degree == 3 else f" p = {degree}")


def describe_levels(levels, kind):
    yes, no = VERDICT_WORDS[kind]
    return ", ".join(
        f"{describe_discretisation(k)}: {TIED_WORDS if v == TIED else (yes if v else no)}"
        for k, v in sorted(levels.items())
    )


#: a verdict that hangs on which of two near-tied children is followed
TIED_WORDS = "unresolved (tied children)"


def c1_resolution(boundary, verdicts, mu_c1):
    """How close (relative, in mu_f/mu_s at r_g = 1) to the c1 sign change an FE verdict on
    the observable path cannot be trusted: the FE verdicts' bracket ``delta`` in r_g (where
    they agree with c1), turned into mu_f/mu_s by the slope ``d ln r_c / d ln mu`` of the
    c1 = 0 curve at ``mu_c1``. None without the c1 boundary or the FE verdicts."""
    if boundary is None or verdicts is None or mu_c1 is None:
        return None
    m, rc = boundary.mu_ratio.values, boundary.growth_ratio_c1.values
    ok = np.isfinite(rc) & (rc > 0)
    if ok.sum() < 2:
        return None
    lm, lr = np.log(m[ok]), np.log(rc[ok])
    slope = float(np.interp(np.log(mu_c1), lm, np.gradient(lr, lm)))
    return float(verdicts.attrs["delta"]) / abs(slope) if slope else None


def _level_name(key):
    return describe_discretisation(key) if isinstance(key, tuple) else f"level {key}"


def sequence_status(by_level, paper, scene_key, stop=None, end_undecided=False, family=()):
    """``(status, why)`` of the B1, B2, ... structure ``[(mode, stable branch)]`` per
    discretisation against the paper's. The first point where the branch's stability differs
    (on the scene's run, or on a converged family's two finest members) decides, over the
    members ``family`` of a refinement family that shows convergence
    (:func:`wrinkle.verify.report.by_family_verdict`: unresolved without one); mode names
    that differ are a label, listed in ``why``; the paper's points beyond our exploration's
    end leave the claim ``not reproduced``, ``unresolved`` where that end lies beyond a tie
    (``end_undecided``, :func:`agreed_beyond`: the other child may end elsewhere)."""
    word = {True: "stable", False: "unstable", TIED: TIED_WORDS}
    ours = by_level[scene_key]
    n = min(len(ours), len(paper))
    fam = [k for k in family if k in by_level]
    deciders = [scene_key] + sorted(fam)[-2:]
    overturned = []
    for k in range(n):
        here = [by_level[d][k][1] for d in deciders if len(by_level[d]) > k]
        if any(v != paper[k][1] for v in here):
            levels = {lev: s[k][1] for lev, s in by_level.items() if len(s) > k}
            status = by_family_verdict(paper[k][1], levels, fam)
            found = ", ".join(f"{_level_name(lev)}: {word[v]}" for lev, v in sorted(levels.items()))
            if status == REPRODUCED:  # the family's two finest are the paper's: go on
                overturned.append(f"B{k + 1} (the scene's run: {word[ours[k][1]]}; {found})")
                continue
            why = (
                f"structure differs: the branch at B{k + 1} is {word[ours[k][1]]} on the "
                f"scene's run (paper: {word[paper[k][1]]}); {found}"
            )
            return status, (why if len(fam) >= PAIR_MEMBERS else f"{why}; {NO_FAMILY}")
    why = (
        ["the converged family overturns the scene's run at " + "; ".join(overturned)]
        if overturned
        else []
    )
    names = ", ".join(
        f"B{i + 1} {a} (paper: {b})"
        for i, ((a, _), (b, _)) in enumerate(zip(ours[:n], paper[:n], strict=True))
        if a != b
    )
    if names:
        why.append(f"same stability structure; mode labels differ: {names}")
    if len(ours) < len(paper):
        beyond = f"B{n + 1}" + (f"-B{len(paper)}" if len(paper) > n + 1 else "")
        why.append(f"the paper's {beyond} beyond our exploration's end (stop: {stop})")
        if end_undecided:
            why.append(
                "that end lies beyond a near-tie of two children compared at its next point "
                "only (which child is kept is not decided there): unresolved"
            )
            return UNRESOLVED, "; ".join(why)
        return NOT_REPRODUCED, "; ".join(why)
    if len(fam) < PAIR_MEMBERS:
        return UNRESOLVED, "; ".join(why + [NO_FAMILY])
    return REPRODUCED, "; ".join(why)


def _sequence_text(pts, tied=()):
    return " -> ".join(
        f"{p['label']} {p['mode']} ({p['waves']:g} w, "
        + ("tied" if p["label"] in tied else "stable" if p["stable_branch"] else "unstable")
        + " branch"
        + f"{'' if p.get('on_observable_path', True) else ', unstable path'})"
        for p in pts
    )


def path_rows(pv, paths, scene_key, evidence=(), mu_c1=None, c1_res=None):
    """Uniform growth, L = 4 L_crw: per stiffness ratio, the three observable verdicts against
    the paper's thresholds (decided over the levels the level check has there), the
    bifurcation sequence and the crease pathway. ``mu_c1``: the c1 sign change at the scene's
    nu; ``c1_res``: :func:`c1_resolution`; a sinusoidal verdict within it is unresolved."""
    scene_key = pair.as_key(scene_key)
    pu = pv["phase_uniform_growth"]
    rows = []
    for path in paths:
        m, rg, w = run_point(path)
        if rg != 1.0 or w != 4.0:
            continue
        d = pair.decided(load_summary(path))
        pts = d["bifurcation_points"]
        mine = observable_verdicts(d)
        base = f"path.mu{m:g}"
        for kind, key in VERDICTS.items():
            claim = m > float(pu[key])
            levels, ev, family = verdict_levels(evidence, m, 1.0, kind, scene_key, mine[kind])
            status = verdict_status(claim, levels, family)
            note = f"paper: above {pu[key]}; {describe_levels(levels, kind)}; stop: {d['stop']}"
            if family == ():
                here = convergence_at(evidence, m, 1.0) is not None
                note = f"{NOT_CONVERGED if here else NO_FAMILY}; {note}"
            if kind == "sinusoidal" and c1_res is not None and abs(m / mu_c1 - 1) <= c1_res:
                status = UNRESOLVED
                ev = ev + ["#c1.sign_change_scene_nu", "#fe.verdict.all"]
                note = (
                    f"{abs(m / mu_c1 - 1):.1%} from the c1 sign change {mu_c1:.5f}, within the "
                    f"FE verdicts' resolution there ({c1_res:.1%}); " + note
                )
            label = (
                "stable pattern after period doubling (paper: period quadrupling)"
                if kind == "after"
                else VERDICT_WORDS[kind][0]
            )
            rows.append(
                Row(
                    f"{base}.{kind}",
                    f"observable path, mu_f/mu_s = {m:g}, L = 4 L_crw: {label}",
                    "yes" if claim else "no",
                    yes_no(verdict_of(levels, family)),
                    status,
                    runtime_s=d["runtime_s"],
                    evidence=ev,
                    note=note,
                    evidence_of=f"phase.uniform.{kind}",  # a point of Fig 7(a)'s threshold
                )
            )
        if m in PAPER_SEQUENCES:
            paper = PAPER_SEQUENCES[m]
            e = evidence_at(evidence, m, 1.0)
            beyond, agreed = agreed_beyond(d)
            tied = tied_points(d) | beyond
            by = {scene_key: by_structure(pts, tied)}
            if e is not None:
                by.update({(3, k): v["structure"] for k, v in e["by_level"].items()})
            c = convergence_at(evidence, m, 1.0)
            family = ()
            # the family's points are its observable ones: it decides where the scene's
            # compared points are all observable too (else point k is not the same point)
            n = min(len(pts), len(paper))
            aligned = all(q.get("on_observable_path", True) for q in pts[:n])
            two = pair.at(evidence, m, 1.0)
            if two is not None and aligned and pair_converged(two, n):
                bar = two["bars"]["bar_member"]
                bar_pts = [{"label": q["name"], **q} for q in bar["points"]]
                bar_tied = tied_labels([q["label"] for q in bar_pts], ties_of(bar))
                by.setdefault(two["keys"][0], by_structure(bar_pts, bar_tied))
                family = tuple(two["keys"])
            if c is not None and aligned and family_converged(c, n):
                structures = family_structures(c)
                for k, v in structures.items():
                    by.setdefault(k, v)
                family = tuple(sorted(structures))  # a family of three, finer: it decides
            status, why = sequence_status(by, paper, scene_key, d.get("stop"), agreed, family)
            ev = [] if e is None else [f"#{check_id(m, 1.0, k)}" for k in sorted(e["by_level"])]
            ev = [i for i in ev if (3, int(i.rsplit("mesh", 1)[1])) != scene_key]
            if c is not None:
                ev.append(f"#{convergence_id(m, 1.0, c['width'])}")
            key = "mu_" + f"{m:g}".replace(".", "p")
            rows.append(
                Row(
                    f"{base}.sequence",
                    f"sequence of bifurcation points, mu_f/mu_s = {m:g}, L = 4 L_crw",
                    " -> ".join(f"{a} ({'stable' if b else 'unstable'})" for a, b in paper),
                    _sequence_text(pts, tied),
                    status,
                    runtime_s=d["runtime_s"],
                    evidence=ev,
                    note="; ".join(x for x in (why, f"paper: {pu.get(key, '')}", NAMING) if x),
                )
            )
        rows.append(_crease_row(pu, d, m, base))
    return rows


def _crease_row(pu, d, m, base):
    """The paper: a crease is always reached via an unstable path from a point with an
    anti-symmetric eigenvector."""
    pts = d["bifurcation_points"]
    last = pts[-1] if pts else None
    tied = tied_points(d)
    ok = bool(
        d.get("crease")
        and last is not None
        and last["mode"] == "anti-symmetric"
        and not last["stable_branch"]
    )
    why = "" if d.get("crease") else "no crease reached within the growth range / step budget; "
    return Row(
        f"{base}.crease",
        f"crease pathway, mu_f/mu_s = {m:g}: crease via an unstable path from an "
        "anti-symmetric point",
        "yes",
        "unresolved" if tied else ("yes" if ok else "no"),
        UNRESOLVED if tied else (REPRODUCED if ok else NOT_REPRODUCED),
        runtime_s=d["runtime_s"],
        note=(f"the path from {min(tied)} on hangs on a near-tie of two children; " if tied else "")
        + f"{why}{pu['crease']}; stop: {d['stop']}; last point: "
        + (f"{last['label']} {last['mode']}" if last else "none"),
    )


#: the scene's discretisation against the p family's converged value: as the path accuracy
#: study's B2 row (relative)
CONVERGENCE_TOL = 1e-2


def member_values(labels, values, modes):
    """``"3p3: 0.155259 (period-quintupling); ..."``: a family's members' ``g_f`` and modes."""
    return "; ".join(
        f"{lab}: {'-' if g is None else f'{g:.6f}'} ({mo})"
        for lab, g, mo in zip(labels, values, modes, strict=True)
    )


def family_value_row(rid, quantity, ref, q, runtime_s, note, why_not, ref_resolution=0.0):
    """A family's extrapolated ``g_f`` (``q``: :func:`wrinkle.path.convergence.family_quantity`;
    a pair's production value, ``g_f_value``) against ``ref``, +- its bar, tolerance
    :data:`CONVERGENCE_TOL` or ``ref``'s own resolution
    ``ref_resolution`` (absolute; e.g. a continuation step), the larger (against the mesh);
    ``unresolved`` where it is not extrapolated (``why_not``, with how far apart the two
    finest members are where both have a value)."""
    ext, bar = q.get("g_f_value", q["g_f_extrapolated"]), q["error_bar"]
    if ext is None or ref is None:
        status, ours, err, ebar, why = UNRESOLVED, "not extrapolated", None, None, why_not
        a, b = q["g_f"][-2:]
        if a is not None and b is not None:
            why += f"; the two finest {abs(b - a) / abs(b):.1e} apart"
    else:
        ebar = bar * abs(ext)
        status = by_value(ref, ext, max(CONVERGENCE_TOL * abs(ext), ref_resolution or 0.0), ebar)
        ours, err = f"{ext:.6f} +- {bar:.1e}", (ref - ext) / ext
        if q["contraction"] is not None and q["observed_order"] is not None:
            why = (
                f"contraction {q['contraction']:.3g}, observed order in p {q['observed_order']:.3g}"
            )
        elif q["g_f_extrapolated"] is None:  # a pair (wrinkle.path.state_family.study)
            why = "the production's value, its bar the distance from the bar member (p - 1)"
        else:
            why = "outside the asymptotic range: bar = the larger member difference"
    return Row(
        rid,
        quantity,
        "-" if ref is None else f"{ref:.6f}",
        ours,
        status,
        against="mesh",
        tol=CONVERGENCE_TOL,
        error=err,
        error_bar=None if ebar is None else bar,
        runtime_s=runtime_s,
        note=f"relative; {note}; {why}",
    )


def convergence_rows(evidence, paths, scene_key):
    """Per p-family point (:func:`convergence_evidence`) and observable bifurcation point: the
    scene's ``g_f`` (its own exploration, discretisation ``scene_key``, else the family's
    p = 3 member) against the family's extrapolated value +- error bar (tolerance
    :data:`CONVERGENCE_TOL`; unresolved where the members found different instabilities),
    and the stability of the branch born there: the scene's verdict against the two finest
    members' (:func:`wrinkle.verify.report.by_verdict`). Against ``mesh``."""
    scene_key = pair.as_key(scene_key)
    word = {True: "stable", False: "unstable", None: "not reached", TIED: TIED_WORDS}
    rows = []
    for c in (e for e in evidence if "members" in e):
        d, pt = c["summary"], c["point"]
        mu, rg, w = pt["mu_ratio"], pt["growth_ratio"], c["width"]
        base = convergence_id(mu, rg, w)
        scene = next((p for p in paths if run_point(p) == (float(mu), float(rg), float(w))), None)
        own, own_tied = {}, set()
        if scene is not None:
            s = pair.decided(load_summary(scene))
            own = {q["label"]: q for q in s["bifurcation_points"]}
            own_tied = tied_points(s)
        labels = [m["label"] for m in d["members"]]
        where = f"mu_f/mu_s = {mu:g}, r_g = {rg:g}, L = {w:g} L_crw"
        rt = sum(m["runtime_s"] for m in d["members"])
        rows.append(_family_verdicts_row(base, where, c, scene, scene_key, rt))
        for q in d["points"]:
            name = q["name"]
            mine = own.get(name)
            if mine is not None and mine["mode"] == q["mode"][-1]:
                ref, ref_src = mine["g_f"], f"the scene's {describe_discretisation(scene_key)}"
            else:
                ref, ref_src = q["g_f"][0], "the family's p = 3 member"
            rows.append(
                family_value_row(
                    f"{base}.{name}",
                    f"FE p family (p = 3, 4, 5 on level 3), {where}: {name} g_f against {ref_src}",
                    ref,
                    q,
                    rt,
                    member_values(labels, q["g_f"], q["mode"]),
                    "the members did not all find this instability with the same mode",
                )
            )
            keys = ((m["degree"], m["mesh_level"]) for m in d["members"])
            flags = dict(zip(keys, _stable(q, d), strict=True))
            mine_v = None if mine is None else bool(mine["stable_branch"])
            shown = word[TIED if name in own_tied else mine_v]
            if name in own_tied:  # the scene's verdict hangs on a near-tie: no claim to check
                mine_v = None
            verdict = next(b["verdict"] for b in d["branches"] if b["origin"] == name)
            status = (
                UNRESOLVED
                if verdict == "unresolved" or mine_v is None
                else by_verdict(mine_v, flags)
            )
            rows.append(
                Row(
                    f"{base}.{name}.branch",
                    f"FE p family (p = 3, 4, 5 on level 3), {where}: stability of the branch "
                    f"born at {name}, against the scene's {describe_discretisation(scene_key)}",
                    shown,
                    verdict,
                    status,
                    against="mesh",
                    runtime_s=rt,
                    note=", ".join(
                        f"{lab}: {word[f]}" for lab, f in zip(labels, _stable(q, d), strict=True)
                    )
                    + "; the two finest members decide (the same mode and the same verdict)",
                )
            )
    return rows


def families_by_point(files):
    """``{(mu_ratio, growth_ratio, L/L_crw): {family: summary}}`` of ``wrinkle convergence
    --family NAME`` summaries, in sorted point order (a member's own run is skipped)."""
    out = {}
    for f in files:
        d = load_summary(f)
        if "members" in d:
            key = (float(d["mu_ratio"]), float(d["growth_ratio"]), float(d["width_over_lcrw"]))
            out.setdefault(key, {})[d["family"]] = d
    return dict(sorted(out.items()))


def p_bar_rows(files):
    """Where the ``p6`` family (p = 4, 5, 6 on level 3) ran beside the ``p`` family (3, 4,
    5) at a point: per observable point both name with one mode, does the p family's value
    +- its bar contain p6's value (:func:`wrinkle.refinement.study_family`'s bar with its
    floor, i.e. the assumption that the next contraction is at most
    :data:`~wrinkle.refinement.P_CONTRACTION_MAX`)? ``reproduced`` where it does, ``differs``
    where it does not (the p family's bar is too small there); against ``mesh``. The out-of-
    sample check of the floor: it was chosen on the four ``L = 2 L_crw`` Bloch points."""
    rows = []
    for (mu, rg, w), fams in families_by_point(files).items():
        if not {"p", "p6"} <= set(fams):
            continue
        lo = {q["name"]: q for q in fams["p"]["points"]}
        labels = [m["label"] for m in fams["p6"]["members"]]
        rt = sum(m["runtime_s"] for m in fams["p6"]["members"])
        for hi in fams["p6"]["points"]:
            q = lo.get(hi["name"])
            modes = set() if q is None else {*zip(q["mode"], q["waves"], strict=True)}
            modes |= {*zip(hi["mode"], hi["waves"], strict=True)}
            one = q is not None and len(modes) == 1
            if not one or q["g_f_extrapolated"] is None or hi["g_f_extrapolated"] is None:
                continue
            ext_lo, ext_hi = q["g_f_extrapolated"], hi["g_f_extrapolated"]
            rows.append(
                agreement_row(
                    f"{convergence_id(mu, rg, w)}.{hi['name']}.p_bar",
                    f"FE p-family error bar, mu_f/mu_s = {mu:g}, r_g = {rg:g}, L = {w:g} L_crw: "
                    f"{hi['name']} ({q['mode'][0]}), p = 3-5's value and bar against p = 4-6's",
                    ext_hi,
                    ext_lo,
                    0.0,  # p = 4-6's value must lie within p = 3-5's bar
                    q["error_bar"] * abs(ext_lo),
                    math.inf,  # the check is that alone: reproduced or differs
                    against="mesh",
                    runtime_s=rt,
                    evidence=[
                        f"p = 3-5: {' / '.join(f'{g:.8g}' for g in q['g_f'])} -> {ext_lo:.8g} "
                        f"+- {q['error_bar']:.2g}",
                        f"p = 4-6 ({', '.join(labels)}): "
                        f"{' / '.join(f'{g:.8g}' for g in hi['g_f'])} -> {ext_hi:.8g} "
                        f"+- {hi['error_bar']:.2g}",
                    ],
                    note="g_f and bars absolute; reproduced where the upper triple's value lies "
                    "within the lower triple's bar, differs where not (the next contraction "
                    "exceeds the floor's 1/4)",
                )
            )
    return rows


#: the error budget's ``agree`` -> the row's status
BUDGET_STATUS = {"agree": REPRODUCED, "unresolved": UNRESOLVED, "differs": DIFFERS}


def budget_rows(files):
    """The separated families' error budget (:func:`wrinkle.path.budget.error_budget`)
    as rows, per bilayer point where the film, wave and depth families ran
    (``wrinkle convergence --family NAME`` summaries in ``files``, with the p family's):
    per observable point the summed corrections +- their bar against the p family's
    extrapolated value +- its bar (``reproduced`` where they agree within both bars and those
    are within :data:`~wrinkle.path.budget.BUDGET_TOL`, ``unresolved`` where only wider
    bars overlap or no sum or no p value exists, ``differs`` where they lie apart), and the
    stability of the branch born there in the four families (``reproduced`` where all four
    give the p family's decided verdict). Against ``mesh``: the two routes extrapolate one
    discretisation ladder (they share its middle mesh), they are not independent models."""
    from wrinkle.path.budget import BUDGET_TOL, SEPARATED, error_budget

    rows = []
    fams = ("p", *SEPARATED)
    for (mu, rg, w), by_family in families_by_point(files).items():
        if not set(SEPARATED) & set(by_family):
            continue
        studies = list(by_family.values())
        base = convergence_id(mu, rg, w, "budget")
        where = f"mu_f/mu_s = {mu:g}, r_g = {rg:g}, L = {w:g} L_crw"
        runs = {}
        for d in studies:
            for m in d["members"]:
                runs[m["label"]] = m["runtime_s"]
        rt = sum(runs.values())
        for r in error_budget(studies):
            name, p = r["name"], r.get("p")
            ref = "-" if p is None else f"{p[0]:.7f} +- {p[1] / abs(p[0]):.1e}"
            if r["budget"] is None or "agree" not in r:
                g_bar = r["budget"]
                ours = r.get("why") or (
                    "no p family value" if p is None else "the p family names another mode"
                )
                if g_bar is not None:
                    ours = f"{g_bar[0]:.7f} +- {g_bar[1] / abs(g_bar[0]):.1e} ({ours})"
                status, err, ebar, note = UNRESOLVED, None, None, "no comparison"
            else:
                (g, bar), (gp, bp) = r["budget"], p
                status = BUDGET_STATUS[r["agree"]]
                ours, err, ebar = f"{g:.7f} +- {bar / abs(g):.1e}", (g - gp) / gp, bar / abs(g)
                note = f"{r['mode'][0]}; level 3, p = 4: {r['middle']:.7f}; " + ", ".join(
                    f"{f} {r['corrections'][f] / r['middle']:+.1e} +- "
                    f"{r['bars'][f] / r['middle']:.1e} ({r['how'][f]})"
                    for f in SEPARATED
                )
                note += f"; the p family's bar {bp / abs(gp):.1e}"
            rows.append(
                Row(
                    f"{base}.{name}",
                    f"FE separated families (film rows 1/2/4, elements per wavelength 4/8/16, "
                    f"first substrate row 1/0.5/0.25 h_f; p = 4 around level 3), {where}: "
                    f"{name} g_f, the sum of their corrections against the p family's value",
                    ref,
                    ours,
                    status,
                    against="mesh",
                    tol=BUDGET_TOL,
                    error=err,
                    error_bar=ebar,
                    runtime_s=rt,
                    note=f"relative; {note}",
                )
            )
            v = r["verdicts"]
            got = [v.get(f) for f in fams]
            decided_p = v.get("p") in ("stable", "unstable")
            status = REPRODUCED if decided_p and len(set(got)) == 1 else UNRESOLVED
            rows.append(
                Row(
                    f"{base}.{name}.branch",
                    f"FE separated families, {where}: stability of the branch born at {name} "
                    "(each family's two finest members), against the p family's",
                    str(v.get("p", "-")),
                    ", ".join(f"{f}: {v.get(f, '-')}" for f in SEPARATED),
                    status,
                    against="mesh",
                    runtime_s=rt,
                    note="reproduced where all four families give the p family's decided verdict",
                )
            )
    return rows


def _family_verdicts_row(base, where, c, scene, scene_key, runtime_s):
    """The three observable verdicts (stable sinusoid, stable doubling, a stable pattern after
    doubling) of the scene's run against the p family's two finest members: reproduced where
    they agree with the scene on all three, differs where they agree with each other against
    it, unresolved where they disagree (against ``mesh``)."""
    keys = sorted(c["members"])
    fine = [c["members"][k] for k in keys[-2:]]
    kinds = ("sinusoidal", "doubling", "after")

    said = {
        "sinusoidal": ("stable sinusoid", "no stable sinusoid"),
        "doubling": ("stable doubling", "no stable doubling"),
        "after": ("stable after doubling", "nothing stable after doubling"),
    }

    def words(v):
        return ", ".join(
            f"{said[k][0]}: {TIED_WORDS}" if v[k] == TIED else said[k][0 if v[k] else 1]
            for k in kinds
        )

    mine = observable_verdicts(pair.decided(load_summary(scene))) if scene is not None else None
    tied = any(v[k] == TIED for v in fine + ([mine] if mine else []) for k in kinds)
    if len(fine) < 2 or tied or any(fine[0][k] != fine[1][k] for k in kinds):
        status = UNRESOLVED
    elif mine is None:
        status = UNRESOLVED
    else:
        status = REPRODUCED if all(mine[k] == fine[1][k] for k in kinds) else DIFFERS
    return Row(
        base,
        f"FE p family (p = 3, 4, 5 on level 3), {where}: the observable verdicts of the "
        f"scene's {describe_discretisation(scene_key)} against the two finest members",
        "-" if mine is None else words(mine),
        words(fine[-1]),
        status,
        against="mesh",
        runtime_s=runtime_s,
        note="; ".join(f"{describe_discretisation(k)}: {words(c['members'][k])}" for k in keys),
    )


def family_structures(c):
    """``{(degree, level): [(mode, stable branch)]}`` of the p family entry ``c``'s members
    over its observable points."""
    d = c["summary"]
    keys = [(int(m["degree"]), int(m["mesh_level"])) for m in d["members"]]
    out = {k: [] for k in keys}
    for q in d.get("points", []):
        for k, mode, stable in zip(keys, q["mode"], _stable(q, d), strict=True):
            if mode is not None:
                out[k].append((mode, stable if stable == TIED else bool(stable)))
    return out


def _stable(q, d):
    b = next(b for b in d["branches"] if b["origin"] == q["name"])
    return b["stable"]


#: the 16-node level the path accuracy rows report where the scene's explorations are off the
#: 16-node ladder (the production's): the level the explorations used before
SIXTEEN_NODE_LEVEL = 3


def path_accuracy_rows(ds, cfg, converged=None):
    """The path stage against the exact finite-model eigenvalue (B1) and, for B2, against its
    converged value ``converged`` = ``(g_f, bar, source)`` where one exists at the point (the
    infinite bilayer's period doubling, :func:`wrinkle.verify.bloch.converged_b2`), else
    against its finest mesh / smallest step, at the mesh level the scene's explorations use."""
    key = pair.scene_key(cfg)
    on_ladder = key[0] == 3 and float(key[1]).is_integer()
    level = int(key[1]) if on_ladder else SIXTEEN_NODE_LEVEL
    rows = []
    lev, fac = ds.level.values, ds.ds_factor.values
    sel = np.flatnonzero((lev == level) & np.isclose(fac, 1.0))
    if sel.size == 0:
        return rows
    i = int(sel[0])
    rt = float(ds.runtime.values[i])
    where = (
        f"mu_f/mu_s = {ds.attrs['mu_ratio']:g}, L = {ds.attrs['width_over_lcrw']:g} L_crw, "
        f"mesh level {level}"
        + ("" if on_ladder else f" (16-node; the explorations: {describe_discretisation(key)})")
    )
    e1 = float(ds.rel_err_b1_exact.values[i])
    rows.append(
        error_row(
            "path.accuracy.b1",
            f"path: B1 pinpointed by continuation vs exact finite-model eigenvalue ({where})",
            0.0,
            e1,
            e1,
            1e-3,
            against="reference",
            runtime_s=rt,
            note="relative; exact = finite-depth Stroh solution of the FE geometry",
        )
    )
    if ds.sizes["point"] > 1:
        e = float(ds.rel_err.values[i, 1])
        finest = f"relative; against the finest member ({ds.attrs['reference']}): {e:.2e}"
        if converged is None:
            row = error_row(
                "path.accuracy.b2",
                f"path: B2 (period doubling) g_f vs finest mesh, smallest step ({where})",
                0.0,
                e,
                e,
                1e-2,
                against="mesh",
                runtime_s=rt,
                note=finest + " (a ladder's finest member understates the error: no "
                "converged value at this point)",
            )
        else:
            value, bar, source = converged
            g = float(ds.g_f.values[i, 1])
            e_conv = g / value - 1.0
            row = value_row(
                "path.accuracy.b2",
                f"path: B2 (period doubling) g_f against its converged value ({where})",
                value,
                g,
                1e-2 * value,
                bar,
                against="mesh",
                runtime_s=rt,
                note=f"relative error {e_conv:+.2e} against {source} (+- {bar:.1e}); "
                f"{finest}, which understates it",
            )
        rows.append(row)
    steps = np.flatnonzero(lev == lev.max())
    if steps.size > 1:
        spread = float(np.nanmax(np.abs(ds.rel_err.values[steps, :])))
        rows.append(
            error_row(
                "path.accuracy.steps",
                "path: pinpointed g_f independent of the step size (finest mesh, all factors)",
                0.0,
                spread,
                spread,
                1e-6,
                against="mesh",
                note="pinpointing to 1e-10 relative makes the located points step-independent; "
                "the same method at other steps (not an independent second method)",
            )
        )
    return rows


def _jumps_alike(patterns):
    return ["unstable: jump" if p == "crease" else p for p in patterns]


def _observable_points(d):
    return [p for p in d["bifurcation_points"] if p.get("on_observable_path", True)]


def points_apart(a, b, n=None):
    """Where two runs' observable points (the first ``n``, default those both reach) differ
    by more than :data:`CONVERGENCE_TOL` in ``g_f`` or in mode: ``["B3 6.1%", "B4 mode
    anti-symmetric / period-quadrupling"]`` (empty: they agree)."""
    pa, pb = _observable_points(a), _observable_points(b)
    n = min(len(pa), len(pb)) if n is None else min(n, len(pa), len(pb))
    out = []
    for x, y in zip(pa[:n], pb[:n], strict=True):
        if x["mode"] != y["mode"]:
            out.append(f"{x['label']} mode {x['mode']} / {y['mode']}")
        elif abs(x["g_f"] - y["g_f"]) > CONVERGENCE_TOL * abs(y["g_f"]):
            out.append(f"{x['label']} {abs(x['g_f'] / y['g_f'] - 1):.1%}")
    return out


def level_check_rows(evidence, cfg):
    """The observable phase sequence of each level-check point at other mesh levels vs the
    scene's (against ``mesh``), compared by value: the same phases and, at every observable
    point both reach, the same mode at growths within :data:`CONVERGENCE_TOL`. A finer level
    that agrees reproduces it, one that does not leaves it unresolved; a coarser level that
    differs where a finer one agrees differs (the coarse mesh is the outlier), unresolved
    without a finer one."""
    w = _check_width(cfg)
    rows = []
    for ev in (e for e in evidence if "by_level" in e):
        c, level, by = ev["point"], ev["level"], ev["by_level"]

        def same(k, by=by, level=level):
            a, b = by[level]["patterns"], by[k]["patterns"]
            n = min(len(a), len(b))
            # the check runs stop where the observable path jumps (no crease pathway): a jump
            # the scene's run followed to self-contact is the same observable
            if _jumps_alike(a[:n]) != _jumps_alike(b[:n]):
                return False
            return not points_apart(by[level]["summary"], by[k]["summary"])

        def tied(k, by=by, level=level):
            a, b = by[level]["patterns"], by[k]["patterns"]
            n = min(len(a), len(b))
            return TIED_PATTERN in a[:n] + b[:n]

        finer_agree = any(same(k) and not tied(k) for k in by if k > level)
        for lev in sorted(k for k in by if k != level):
            ours, other = by[level]["patterns"], by[lev]["patterns"]
            n = min(len(ours), len(other))
            if tied(lev):  # a near-tie of two children: the sequence beyond it is undecided
                status = UNRESOLVED
            elif same(lev):
                status = REPRODUCED
            elif lev > level:
                status = UNRESOLVED
            else:
                status = DIFFERS if finer_agree else UNRESOLVED
            rows.append(
                Row(
                    check_id(c["mu_ratio"], c["growth_ratio"], lev),
                    f"path: observable phase sequence at mesh level {lev} vs level {level} "
                    f"(mu_f/mu_s = {c['mu_ratio']:g}, r_g = {c['growth_ratio']:g}, "
                    f"L = {w:g} L_crw)",
                    " -> ".join(other[:n]),
                    " -> ".join(ours[:n]),
                    status,
                    against="mesh",
                    runtime_s=by[lev]["summary"].get("runtime_s", 0.0),
                    note=("coarser mesh; " if lev < level else "")
                    + (
                        "apart: " + ", ".join(apart) + "; "
                        if (apart := points_apart(by[level]["summary"], by[lev]["summary"]))
                        else ""
                    )
                    + "observable points g_f, "
                    + _describe(by, level)
                    + "; "
                    + _describe(by, lev),
                )
            )
    return rows


def _describe(by, lev):
    d = by[lev]["summary"]
    gs = [p["g_f"] for p in d["bifurcation_points"] if p.get("on_observable_path", True)]
    folds = "; ".join(
        f"{p['label']} subcritical, fold at {p['fold_g_f']:.6f}, stable from "
        f"{p['restabilises_g_f']:.6f}"
        for p in d["bifurcation_points"]
        if p.get("restabilises_g_f") is not None
    )
    return f"level {lev}: " + ", ".join(f"{g:.4f}" for g in gs) + (f" ({folds})" if folds else "")
