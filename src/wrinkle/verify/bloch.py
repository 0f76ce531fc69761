"""Rows of the Bloch-Floquet reference (the infinite bilayer's periodic wrinkle): its B1
against the exact critical growth, its small-amplitude branch against the Koiter ``c1``, the
convergence of B2, the map against B2, and the FE model's first loss of stability at
``L = n L_crw`` against the infinite bilayer's at the Bloch numbers that width admits."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from wrinkle.analytic import weakly_nonlinear as wn
from wrinkle.bilayer import Bilayer
from wrinkle.bloch.convergence import study_family
from wrinkle.io import open_dataset
from wrinkle.verify.report import (
    DIFFERS,
    REPRODUCED,
    UNRESOLVED,
    Row,
    agreement_row,
    error_row,
    value_row,
)

#: the cell's B1 against the exact (Stroh) critical growth: the reference resolution's X2
#: discretisation error is 2e-10 relative at mu_f/mu_s = 10 (README, Bloch section)
B1_TOL = 1e-8
#: the branch's c1 against Koiter's: both converge to < 1e-6; the bound leaves the fit's
#: truncation (O(A_s^4) at A_s <~ 0.3) room
C1_TOL = 1e-4
#: B2's refinement target (the issue's 1e-4 relative)
B2_TOL = 1e-4
#: the map's resolution is converged to B2's target (the coarsest family member within 1e-4
#: of the extrapolated B2, :data:`wrinkle.bloch.convergence.MAP_REFERENCE`) and its
#: boundary is the root of a local interpolant on a refined step: its columns q = k/2 and
#: q = k/4 within this of the pinpointed reference values
MAP_TOL = 1e-4
#: the FE first loss against the Bloch boundary: the two must overlap within their summed
#: bars, and that sum must be within B2's target for the agreement to count as shown
FE_TOL = B2_TOL


def _info(path):
    ds = open_dataset(path)
    return json.loads(ds.attrs["bloch"]), ds


def _point_id(info):
    return f"mu{info['mu_ratio']:g}.rg{info['growth_ratio']:g}"


def _label(info):
    return f"mu_f/mu_s = {info['mu_ratio']:g}, r_g = {info['growth_ratio']:g}"


def converged_b2(bloch_paths, mu_ratio, growth_ratio):
    """``(g_f, bar, source)`` of the infinite bilayer's period doubling at ``(mu_ratio,
    growth_ratio)`` among the Bloch points ``bloch_paths`` (its harmonics/degree/depth
    families' bar, absolute), or None where no point is there: the converged B2 of an FE
    model whose width admits ``q = k/2``."""
    for p in bloch_paths:
        info, _ = _info(p)
        if math.isclose(info["mu_ratio"], mu_ratio) and math.isclose(
            info["growth_ratio"], growth_ratio
        ):
            g = float(info["period_doubling_g_f"])
            return g, float(info["error_estimate"]) * g, "the infinite bilayer's B2 (Bloch)"
    return None


def point_rows(path, nu) -> list[Row]:
    """The rows of one Bloch point that need nothing else."""
    info, ds = _info(path)
    pid, lab = _point_id(info), _label(info)
    src = Path(path).name
    g, g_ex = info["g_f_cr"], info["g_f_cr_exact"]
    rows = [
        error_row(
            f"bloch.{pid}.b1",
            f"Bloch cell: flat-path bifurcation B1 against the exact critical growth ({lab})",
            g_ex,
            g,
            (g - g_ex) / g_ex,
            B1_TOL,
            against="reference",
            evidence=[f"{src}: cell B1 {g:.12g}, Stroh {g_ex:.12g}"],
            note="relative error; the same material law, another discretisation and solver",
        )
    ]
    c1_k = wn.c1_coefficient(Bilayer(info["mu_ratio"], info["growth_ratio"], nu)).c1
    c1_b, spread = info.get("c1_branch"), info.get("c1_branch_spread")
    if c1_b is not None:
        rows.append(
            value_row(
                f"bloch.{pid}.c1",
                f"Bloch branch: (g_f - g_f,cr)/A_s^2 as A_s -> 0 against the Koiter c1 ({lab})",
                c1_k,
                c1_b,
                C1_TOL * abs(c1_k),
                spread,
                against="reference",
                evidence=[f"{src}: fit linear/quadratic in A_s^2 spread {spread:.2g}"],
                note="the fully nonlinear equilibria of the cell against the weakly nonlinear "
                "expansion (wrinkle.analytic.weakly_nonlinear)",
            )
        )
    fams = ", ".join(
        f"{f}: {b:.2g}" for f, b in zip(ds.family.values, ds.family_error_bar.values, strict=True)
    )
    rows.append(
        error_row(
            f"bloch.{pid}.b2_refinement",
            f"Bloch period doubling B2: relative error estimate of the reference ({lab})",
            B2_TOL,
            info["period_doubling_g_f"],
            info["error_estimate"],
            B2_TOL,
            against="mesh",
            evidence=[f"{src}: error bars per family (absolute): {fams}"],
            note="sum of the three families' bars (harmonics, degree, depth; Aitken x 3)",
        )
    )
    # a pinpointed crossing inside the map's range that the map misses is a failed row (error
    # None: differs), not a missing one
    g_map = float(np.max(ds.g_f.values)) if "g_f" in ds and ds.g_f.size else None
    qk = ds.q_over_k.values if "q_over_k" in ds else np.array([])
    checks = []
    if g_map is not None and np.any(np.isclose(qk, 0.5)):
        checks.append(("", 0.5, info["period_doubling_g_f"], info.get("map_error_at_half"), "B2"))
    refined_errors = info.get("map_error_refined") or {}
    for x, ref in (info.get("refined_boundary") or {}).items():
        if ref is None or g_map is None or ref > g_map or not np.any(np.isclose(qk, float(x))):
            continue  # no crossing, or beyond the map's end, or not on its grid
        e = refined_errors.get(x)
        checks.append((f".q{float(x):g}", float(x), ref, e, "the pinpointed crossing"))
    for suffix, x, ref, e, what in checks:
        rows.append(
            error_row(
                f"bloch.{pid}.map{suffix}",
                f"Bloch map: its q/k = {x:g} boundary against {what} ({lab})",
                ref,
                ref * (1 + e) if e is not None else float("nan"),
                e,
                MAP_TOL,
                against="mesh",
                evidence=[f"{src}: map resolution {info.get('map_resolution')}"],
                note=(
                    "the map's resolution and its local interpolation (the figure's accuracy);"
                    " the pinpointed value is at the B2 reference's resolution, converged for"
                    " B2: a boundary far above B2 converges more slowly in the harmonics"
                    " (benchmarks/bench_bloch_harmonics.py)"
                ),
            )
        )
        if suffix and rows[-1].status == DIFFERS:
            # the pinpointed crossing away from q = k/2 has no refinement family of its own:
            # which of the two is off is not shown
            rows[-1].status = UNRESOLVED
            rows[-1].note += (
                "; unresolved: the pinpointed crossing has no error bar of its own (B2's "
                "families bound q = k/2 only), so a difference beyond the map's tolerance "
                "does not say which of the two is off"
            )
    return rows


def _admitted(qk, n):
    """Indices of the grid's Bloch numbers ``m / (2n)``, ``m = 1..n`` (a width ``n L_crw`` with
    sliding ends)."""
    out = []
    for m in range(1, int(n) + 1):
        j = np.flatnonzero(np.isclose(qk, m / (2.0 * n)))
        if j.size:
            out.append(int(j[0]))
    return out


def _fe_first_loss(d):
    """The FE observable path's first loss of stability after B1 (``d`` an exploration's
    summary): ``(g_f, mode, waves, mesh level, element degree)``."""
    pts = [b for b in d["bifurcation_points"] if b["label"] != "B1" and b["on_observable_path"]]
    if not pts:
        return None
    b = min(pts, key=lambda b: b["g_f"])
    return b["g_f"], b["mode"], b["waves"], d["mesh_level"], d.get("element_degree", 3)


def _pair_estimate(d):
    """``(value, error bar, None, evidence)`` of the FE first loss from an exploration's
    summary ``d`` with bars (:mod:`wrinkle.path.bars`): the production's first observable
    point after B1, its bar its distance from the bar member's (None where the members name
    other modes: no bar); None for a run without bars or without such a point."""
    b = d.get("bars")
    if not b:
        return None
    pts = [p for p in b["points"] if p["name"] != "B1" and p["g_f"] is not None]
    if not pts:
        return None
    p = min(pts, key=lambda p: p["g_f"])
    bar_member, production = b["members"]
    g, other = p["g_f"], p["g_f_bar_member"]
    bar = None if p["error_bar"] is None else abs(g - other)
    evidence = [
        f"FE {production} (production): {p['name']} {g:.7g} ({p['mode']}, {p['waves']:g} w); "
        f"bar member {bar_member}: "
        + ("not found" if other is None else f"{other:.7g} ({p['mode_bar_member']})")
        + ("; no bar (the members differ)" if bar is None else f"; bar {p['error_bar']:.1e}")
    ]
    return g, bar, None, evidence


def _ladder(fe):
    """The 16-node (p = 3) members, coarse to fine."""
    return sorted((x for x in fe if x[4] == 3), key=lambda x: x[3])


def _degrees(fe):
    """One member per degree on the coarsest 16-node level, by degree (the p-family's)."""
    ladder = _ladder(fe)
    if not ladder:
        return []
    by_degree = {x[4]: x for x in fe if x[3] == ladder[0][3]}
    return [by_degree[p] for p in sorted(by_degree)]


def _fe_estimate(fe):
    """``(value, error bar, finest member, evidence)`` of the FE first loss: the p-family of
    the three highest degrees on the coarsest 16-node level where they found the same
    instability (mode and waves; Aitken, bar 3x its correction as for the Bloch families, the
    larger change where the differences do not contract), else the finest level of the
    16-node ladder with its change from the next coarser level (the evidence says why). With
    a fourth degree the lower triple's extrapolation is evidence too: whether a three-member
    p bar held where the next degree can tell."""
    ladder = _ladder(fe)
    text = "; ".join(f"level {x[3]}: {x[0]:.6g} ({x[1]}, {x[2]:g} w)" for x in ladder)
    why = []
    if ladder:
        level = ladder[0][3]
        every = _degrees(fe)
        fam = every[-3:]
        members = "; ".join(f"p = {x[4]}: {x[0]:.7g} ({x[1]}, {x[2]:g} w)" for x in fam)
        if _one_instability(fam):
            r = _p_family(fam)
            evidence = [
                f"FE p-family on level {level}: {members}; contraction {r.ratio:.3g}, "
                f"extrapolated {r.extrapolated:.7g} +- {r.error_bar:.2g}",
                f"FE 16-node ladder: {text}",
            ]
            lower = every[-4:-1]
            if _one_instability(lower):
                q = _p_family(lower)
                evidence.append(
                    f"FE p = {lower[0][4]}-{lower[-1][4]} alone: {q.extrapolated:.7g} "
                    f"+- {q.error_bar:.2g}, {abs(q.extrapolated - r.extrapolated):.2g} from "
                    f"the higher triple's value"
                )
            return r.extrapolated, r.error_bar, fam[-1], evidence
        if len(fam) >= 3:
            why = [f"p-family not used, its members found different instabilities: {members}"]
        elif len(fam) == 2:
            why = [f"p-family not used, two degrees only: {members}"]
    if not ladder:
        return None
    bar = abs(ladder[-1][0] - ladder[-2][0]) if len(ladder) >= 2 else None
    return ladder[-1][0], bar, ladder[-1], [f"FE {text}"] + why


def _span(f):
    return f"p = {f.values[0]}-{f.values[-1]}"


def _p_bar_row(pid, lab, w, fe):
    """Where four degrees ran on one level: does the lower triple's value +- its bar contain
    the upper triple's value (:func:`wrinkle.refinement.study_family`'s bar of a p family,
    checked where the next degree can tell)? None with fewer degrees or another instability."""
    every = _degrees(fe)
    upper, lower = every[-3:], every[-4:-1]
    if len(every) < 4 or not (_one_instability(upper) and _one_instability(lower)):
        return None
    hi, lo = _p_family(upper), _p_family(lower)
    return agreement_row(
        f"bloch.{pid}.fe.w{w:g}.p_bar",
        f"FE p-family error bar at L = {w:g} L_crw ({lab}): {_span(lo)}'s value and bar against "
        f"{_span(hi)}'s",
        hi.extrapolated,
        lo.extrapolated,
        0.0,  # the upper triple's value must lie within the lower triple's bar
        lo.error_bar,
        math.inf,  # the check is that alone: reproduced or differs
        against="mesh",
        evidence=[
            f"{_span(f)}: " + " / ".join(f"{x:.8g}" for x in f.g_f) + f", contraction "
            f"{f.ratio:.3g}, extrapolated {f.extrapolated:.8g} +- {f.error_bar:.2g}"
            for f in (lo, hi)
        ],
        note="the bar of a p family is checked where one degree more exists: reproduced where "
        "the upper triple's value lies within the lower triple's bar, differs where it does "
        "not (the lower triple's bar too small: the next contraction exceeds the one its "
        "floor allows, wrinkle.refinement.P_CONTRACTION_MAX)",
    )


def _one_instability(members):
    """Three FE members that found the same instability (mode and waves): a p-family."""
    return len(members) == 3 and len({(x[1], x[2]) for x in members}) == 1


def _p_family(members):
    n = len(members)
    return study_family(
        "degree",
        [x[4] for x in members],
        [x[0] for x in members],
        [0] * n,
        [0] * n,
        last_change_floor=True,
    )


def fe_rows(bloch_paths, fe_paths) -> list[Row]:
    """FE first loss of stability at ``L = n L_crw`` (:func:`_fe_estimate`: the p-family's
    extrapolation, else the finest mesh with its change from the next coarser as the error
    bar) against the Bloch boundary's minimum over the admitted ``q``."""
    by_point = {}
    for p in fe_paths:
        parts = dict(x.split("~") for x in Path(p).with_suffix("").parts if "~" in x)
        key = (float(parts["mu_ratio"]), float(parts["growth_ratio"]), float(parts["width"]))
        by_point.setdefault(key, []).append(p)
    rows = []
    for bp in bloch_paths:
        info, ds = _info(bp)
        pid, lab = _point_id(info), _label(info)
        qk = ds.q_over_k.values if "q_over_k" in ds else np.array([])
        bg = ds.boundary_g_f.values.copy() if "boundary_g_f" in ds else np.array([])
        for (m, r, w), paths in sorted(by_point.items()):
            if not (math.isclose(m, info["mu_ratio"]) and math.isclose(r, info["growth_ratio"])):
                continue
            idx = _admitted(qk, w)
            if not idx:
                continue
            vals = bg[idx].copy()
            exact = np.zeros(len(idx), bool)  # pinpointed at the reference resolution
            refined = {float(k): v for k, v in (info.get("refined_boundary") or {}).items()}
            for i, j in enumerate(idx):
                if math.isclose(qk[j], 0.5):  # q = k/2: the converged B2 of the lower class
                    vals[i], exact[i] = info["period_doubling_g_f"], True
                for x, v in refined.items():
                    if math.isclose(x, qk[j]) and v is not None:
                        vals[i], exact[i] = float(v), True
            if not np.any(np.isfinite(vals)):
                continue
            i_min = int(np.nanargmin(vals))
            ref = float(vals[i_min])
            q_ref = float(qk[idx[i_min]])
            # the reference resolution's bar: B2's refinement estimate at q = k/2 (same cell,
            # same branch); a pinpointed q != k/2 has no family of its own, so the larger of
            # that and its distance from the map's (coarser) value; a map value carries the
            # map's error at q = k/2
            refined_err = {
                float(k): v for k, v in (info.get("map_error_refined") or {}).items()
            }.get(q_ref)
            if exact[i_min] and math.isclose(q_ref, 0.5):
                ref_bar = info["error_estimate"] * ref
            elif exact[i_min]:
                ref_bar = max(info["error_estimate"], abs(refined_err or 0.0)) * ref
            else:
                ref_bar = abs(info.get("map_error_at_half") or MAP_TOL) * ref
            runs = [json.loads(Path(p).read_text()) for p in paths]
            pairs = [x for x in (_pair_estimate(d) for d in runs) if x is not None]
            fe = [x for x in (_fe_first_loss(d) for d in runs if "bars" not in d) if x]
            est = pairs[0] if pairs else _fe_estimate(fe)
            if est is None:
                continue
            g_fe, bar, _, fe_evidence = est
            check = _p_bar_row(pid, lab, w, fe)
            if check is not None:
                rows.append(check)
            row = agreement_row(
                f"bloch.{pid}.fe.w{w:g}",
                f"FE first loss of stability after B1 at L = {w:g} L_crw against the infinite "
                f"bilayer's at the admitted q ({lab})",
                ref,
                g_fe,
                ref_bar,
                math.inf if bar is None else bar,
                FE_TOL * ref,
                against="reference",
                evidence=fe_evidence
                + [
                    f"Bloch: min over q/k = m/{2 * w:g} at q/k = {q_ref:.4g} (+- {ref_bar:.2g})",
                ],
                note="FE value and error bar: the production's with its distance from the bar "
                "member (p - 1 on its mesh) where it ran, else the p-family's extrapolation "
                "where it exists, else the finest level and its change from the next coarser "
                "one (no bar "
                "with one level: unresolved); the bar is the sum of both methods' bars: "
                "differs where the two lie farther apart (one bar is too small), "
                f"reproduced where they overlap and the sum is within {FE_TOL:g} "
                "relative, else unresolved; a p-family whose bar rule failed its check "
                "one degree down (the p_bar row) gives unresolved at best",
            )
            if check is not None and check.status == DIFFERS and row.status == REPRODUCED:
                row = replace(
                    row,
                    status=UNRESOLVED,
                    evidence=[*row.evidence, f"its bar rule failed at {check.id}: unresolved"],
                )
            rows.append(row)
    return rows
