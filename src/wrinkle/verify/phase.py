"""Rows of the phase diagrams: Fig 7(a) thresholds over mu_f/mu_s at uniform growth and
Fig 8 over r_g, each decided point by point over the levels the level check has there."""

from __future__ import annotations

import numpy as np

from wrinkle.verify.path import (
    VERDICT_WORDS,
    describe_levels,
    phase_verdict,
    verdict_levels,
    verdict_of,
    verdict_status,
)
from wrinkle.verify.report import (
    REPRODUCED,
    UNRESOLVED,
    Row,
    printed_tolerance,
    value_row,
    worst,
)

#: phase-dataset phase name of each observable verdict
PHASE_OF_VERDICT = {
    "sinusoidal": "sinusoidal",
    "doubling": "period doubling",
    "after": "after doubling",
}
THRESHOLD_KEYS = {
    "sinusoidal": "stable_sinusoidal_for_mu_ratio_above",
    "doubling": "stable_period_doubling_for_mu_ratio_above",
    "after": "stable_period_quadrupling_for_mu_ratio_above",
}


def has_phase(ds, i, phase):
    """Phase ``phase`` observed in case ``i``; ``"after doubling"``: a stable pattern follows
    period doubling."""
    phases = [str(p) for p in ds.phase.values[i] if str(p)]
    return phase_verdict(phases, phase)


def fe_cases(ds, phase, mu=None, growth_ratio=None):
    """``[(mu_ratio, growth_ratio, has phase)]`` of the FE cases (sorted), optionally at one
    stiffness or growth ratio."""
    out = []
    for i in range(ds.sizes["case"]):
        if str(ds.source.values[i]) != "FE":
            continue
        m, r = float(ds.mu_ratio[i]), float(ds.growth_ratio[i])
        if mu is not None and not np.isclose(m, mu):
            continue
        if growth_ratio is not None and not np.isclose(r, growth_ratio):
            continue
        out.append((m, r, has_phase(ds, i, phase)))
    return sorted(out)


def onset_bracket(cases):
    """``((largest mu without, smallest mu with), every larger ratio has it)``, or None."""
    has = [h for _, _, h in cases]
    if not any(has):
        return None
    first = has.index(True)
    lo = cases[first - 1][0] if first > 0 else None
    return (lo, cases[first][0]), all(has[first:])


def _points(cases, claim_of, kind, evidence, scene_key, sin_unresolved=None):
    """Per FE case: ``(mu, rg, status, levels, family)`` of the claim ``claim_of(mu, rg)``
    (:func:`~wrinkle.verify.path.verdict_levels`)."""
    out = []
    for m, r, has in cases:
        levels, _, family = verdict_levels(evidence, m, r, kind, scene_key, has)
        status = verdict_status(claim_of(m, r), levels, family)
        if sin_unresolved is not None and sin_unresolved(m):
            status = UNRESOLVED
        out.append((m, r, status, levels, family))
    return out


def _decided_cases(cases, points):
    """``cases`` with each point's verdict replaced by the one that decides it
    (:func:`~wrinkle.verify.path.verdict_of`: over the converged family for a post-critical
    verdict), the points nothing decides left out (listed as unresolved only: the scene's
    own verdict there is not a finding)."""
    out = []
    for (m, r, _), (*_, levels, family) in zip(cases, points, strict=True):
        v = verdict_of(levels, family)
        if v is not None:
            out.append((m, r, v))
    return out


def _none_at(decided, points, name, word):
    """The text where no decided point has the pattern: ``word`` ("never", "none") where
    every point is decided, ``"none at ..."`` naming the decided ones where some are not,
    ``"not decided"`` where none is."""
    if not decided:
        return "not decided"
    if len(decided) == len(points):
        return word
    return "none at " + ", ".join(name(m, r) for m, r, _ in decided)


def _unresolved_at(points, name):
    """``"; unresolved at ..."`` for the points left unresolved (their finest discretisations
    disagree, or no converged family decides them)."""
    bad = [name(m, r) for m, r, status, *_ in points if status == UNRESOLVED]
    return f"; unresolved at {', '.join(bad)}" if bad else ""


def _point_evidence(points, kind, known, key):
    ev = []
    for m, r, status, levels, _ in points:
        if status == REPRODUCED:
            continue
        rid = key(m, r)
        ev.append(
            f"#{rid}"
            if rid in known
            else f"{key(m, r)}: {status} ({describe_levels(levels, kind)})"
        )
    return ev


def phase_uniform_rows(pv, ds, scene_key, evidence=(), known=None, c1=None):
    """Fig 7(a): the stiffness ratios above which each stable pattern is observed at r_g = 1.
    The claim "stable X above T" is decided at every computed ratio (above T: X stable; below:
    not), over the levels the level check has there (:func:`by_verdict`); the row takes the
    worst (:func:`wrinkle.verify.report.worst`). ``c1``: ``(mu_c1, error bar, resolution)``
    of the c1 sign change, the sharper second route to the sinusoidal onset: where the FE
    points outside its resolution agree with it, the FE onset becomes evidence of the sign
    change's row (:func:`_sinusoidal_by_c1`)."""
    pu = pv["phase_uniform_growth"]
    known = known or {}
    rows = []
    for kind, phase in PHASE_OF_VERDICT.items():
        paper = pu[THRESHOLD_KEYS[kind]]
        cases = fe_cases(ds, phase, growth_ratio=1.0)
        near = None
        if kind == "sinusoidal" and c1 is not None and c1[2] is not None:
            near = lambda m, c1=c1: abs(m / c1[0] - 1) <= c1[2]  # noqa: E731
        points = _points(cases, lambda m, r, p=paper: m > p, kind, evidence, scene_key, near)
        status = worst(p[2] for p in points)
        # the onset on the verdicts that decide each point (the finest discretisations');
        # the points nothing decides are listed as unresolved
        decided = _decided_cases(cases, points)
        br = onset_bracket(decided)
        if br is None:
            ours = _none_at(decided, points, lambda m, r: f"{m:g}", "never")
        else:
            (lo, hi), monotone = br
            ours = (f"in ({lo}, {hi}]" if lo is not None else f"at or below {hi}") + (
                "" if monotone else ", not at every larger ratio"
            )
        ours += _unresolved_at(points, lambda m, r: f"{m:g}")
        ev = _point_evidence(points, kind, known, lambda m, r, k=kind: f"path.mu{m:g}.{k}")
        note = "decided at every computed ratio: " + ", ".join(
            f"{m:g} {s}" for m, _, s, *_ in points
        )
        label = (
            "a stable pattern after period doubling (paper: period quadrupling)"
            if kind == "after"
            else VERDICT_WORDS[kind][0]
        )
        row = Row(
            f"phase.uniform.{kind}",
            f"phase diagram (uniform): {label} appears above mu_f/mu_s",
            paper,
            ours,
            status,
            evidence=ev,
            note=note,
        )
        if kind == "sinusoidal" and c1 is not None:
            row = _sinusoidal_by_c1(row, c1, cases, known)
        if row is not None:
            rows.append(row)
    return rows


def _sinusoidal_by_c1(row, c1, cases, known):
    """The FE onset of the stable sinusoid against the c1 sign change, the same threshold by
    a second, sharper route (``known``'s row ``c1.sign_change_scene_nu`` holds the finding
    against the paper's value). Where every FE point outside the sign change's resolution
    agrees with it, the FE onset is evidence of that row, not a finding of its own: its
    bracket goes into that row's note and evidence and None is returned. Where one does not,
    the two routes disagree: the row is returned ``unresolved``."""
    mu_c1, _, res = c1
    far = [(m, has) for m, _, has in cases if res is None or abs(m / mu_c1 - 1) > res]
    agree = all(has == (m > mu_c1) for m, has in far)
    within = "" if res is None else f" outside its resolution ({res:.1%})"
    target = known.get("c1.sign_change_scene_nu")
    if agree and target is not None:
        target.note += (
            f"; Fig 7(a): the FE explorations put the onset of the stable sinusoid {row.ours} "
            f"and agree with the sign change{within} ({row.note})"
        )
        target.evidence += [e for e in row.evidence if e not in target.evidence]
        for r in known.values():  # the per-ratio rows are then evidence of the sign change
            if r.evidence_of == row.id:
                r.evidence_of = target.id
        return None
    row.status = UNRESOLVED if not agree else row.status
    row.evidence = ["#c1.sign_change_scene_nu"] * (target is not None) + row.evidence
    row.note = (
        f"the c1 sign change {mu_c1:.5f}: the FE points "
        f"{'agree' if agree else 'disagree'} with it{within}; " + row.note
    )
    return row


def phase_differential_rows(pv, ds, scene_key, evidence=(), known=None):
    """Fig 8: Biot kinks, the r_g range of a stable pattern after doubling at mu_f/mu_s = 10
    and its absence at 2.5, and no stable period doubling at r_g = 0. A kink equal to the
    critical-state row's Biot threshold (``known``) is that row's finding: a note there, no
    row of its own."""
    pd = pv["phase_differential_growth"]
    known = known or {}
    rows = []
    kinks = dict(
        zip(ds.kink_mu_ratio.values.tolist(), ds.kink_growth_ratio.values.tolist(), strict=True)
    )
    for mu, key in ((10.0, "mu_10_biot_kink_growth_ratio"), (2.5, "mu_2p5_biot_kink_growth_ratio")):
        if mu not in kinks:
            continue
        paper, ours = pd[key], float(kinks[mu])
        same = known.get(f"critical.biot_threshold.mu{mu:g}")
        if same is not None and abs(float(same.ours) - ours) <= (same.error_bar or 0.0):
            # one finding, one row: the kink is the Biot threshold of the critical-state row
            same.note += f"; Fig 8's Biot kink (the phase dataset's): {ours:.6g}, the same"
            continue
        bar = same.error_bar + abs(same.ours - ours) if same is not None else None
        tol = printed_tolerance(paper)
        rows.append(
            value_row(
                f"phase.differential.kink.mu{mu:g}",
                f"phase diagram (differential): Biot kink, mu_f/mu_s = {mu:g}",
                paper,
                ours,
                tol,
                bar,
                evidence=[f"#critical.biot_threshold.mu{mu:g}"] if same is not None else [],
                note="the Biot threshold (exact analysis); error bar: the critical-state row's "
                "and the distance from it",
            )
        )

    def key(m, r):
        return f"phase.differential.mu{m:g}.rg{r:g}"

    lo, hi = pd["mu_10_stable_quadrupling_growth_ratio_range"]
    for mu, claim_of, label, paper in (
        (
            10.0,
            lambda m, r: lo <= r <= hi,
            "at mu_f/mu_s = 10, r_g in",
            f"[{lo}, {hi}]",
        ),
        (2.5, lambda m, r: False, "at mu_f/mu_s = 2.5", "none"),
    ):
        cases = fe_cases(ds, "after doubling", mu=mu)
        if not cases:
            continue
        points = _points(cases, claim_of, "after", evidence, scene_key)
        decided = _decided_cases(cases, points)
        got = [r for _, r, has in decided if has]
        rows.append(
            Row(
                f"phase.differential.after.mu{mu:g}",
                "phase diagram (differential): stable pattern after doubling (paper: "
                f"quadrupling) {label}",
                paper,
                (str(got) if got else _none_at(decided, points, lambda m, r: f"r_g {r:g}", "none"))
                + _unresolved_at(points, lambda m, r: f"r_g {r:g}"),
                worst(p[2] for p in points),
                evidence=_point_evidence(points, "after", (), key),
                note="decided at every computed r_g: "
                + ", ".join(f"{r:g} {s}" for _, r, s, *_ in points),
            )
        )
    for mu in (10.0, 2.5):
        cases = fe_cases(ds, "period doubling", mu=mu, growth_ratio=0.0)
        if not cases:
            continue
        ((m, r, has),) = cases
        levels, ev, family = verdict_levels(evidence, m, r, "doubling", scene_key, has)
        rows.append(
            Row(
                f"phase.differential.no_doubling_rg0.mu{mu:g}",
                f"phase diagram (differential): no stable period doubling at r_g = 0, "
                f"mu_f/mu_s = {mu:g}",
                "none",
                {None: "unresolved", True: "present", False: "none"}[verdict_of(levels, family)],
                verdict_status(False, levels, family),
                evidence=ev,
                note=f"{describe_levels(levels, 'doubling')}; paper: disappears as r_g -> "
                f"{pd['period_doubling_disappears_as_growth_ratio_to']}",
            )
        )
    return rows
