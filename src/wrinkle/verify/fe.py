"""Rows of the FE stage: Table 2 on our width and on the paper's, the FE model against its
exact finite-model reference, the width minimisation, the super/subcritical verdicts and
near-incompressibility."""

from __future__ import annotations

import math
import time

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.io import open_dataset
from wrinkle.verify.report import (
    DIFFERS,
    NOT_REPRODUCED,
    REPRODUCED,
    UNRESOLVED,
    Row,
    by_agreement,
    by_verdict,
    error_row,
    fmt,
    printed_tolerance,
    value_row,
)

#: the location of a smooth minimum is resolvable to sqrt(eps) relative (the function is
#: flat to second order there): the error bar of our exact L_crw
LOCATION_REL = math.sqrt(np.finfo(float).eps)

#: FE against the exact finite-model value at the scene's default mesh (level 3): four times
#: the FE accuracy study's level-3 error bound of 5e-5 (docs/methods/fe.md), room for
#: the other Table-2 and Fig 3/4 models
FE_REL_TOL = 2e-4


def _order_status(paper, ours, exact_order):
    """Waves of the first points: reproduced if the same; differs if the paper's order is not
    the exact finite-model order and ours is; else not reproduced."""
    if ours == paper:
        return REPRODUCED
    return DIFFERS if ours == exact_order and paper != exact_order else NOT_REPRODUCED


def _same_up_to_ties(paper, exact, tie):
    """Whether the order ``paper`` (waves) is the exact one ``exact`` (``[(g_f, waves)]``
    sorted) but for neighbours closer than ``tie`` in ``g_f`` (half a unit of the paper's
    printed ``g_f``: at its precision the two are one point), which may come in either order."""
    if len(paper) != len(exact):
        return False
    groups, start = [], 0
    for k in range(1, len(exact) + 1):
        if k == len(exact) or exact[k][0] - exact[k - 1][0] >= tie:
            groups.append((start, k))
            start = k
    return all(sorted(paper[a:b]) == sorted(w for _, w in exact[a:b]) for a, b in groups)


def _table2_width_rows(p, ds, i, sfx, where):
    """Waves and the first point's g_f, eps_f, eps_s on one width (``sfx``: dataset suffix)."""
    rg = p["growth_ratio"]
    tag = f"fe.table2.rg{rg:g}{'.paper_width' if sfx else ''}"
    g = ds["g_f" + sfx].values[i]
    gx = ds["g_f_exact" + sfx].values[i]
    waves = [float(w) for w in ds["waves" + sfx].values[i]]
    exact_order = [w for _, w in sorted(zip(gx, waves, strict=True))]
    want = [float(w) for w in p["waves"]]
    rows = []
    # the smallest exact gap between neighbours against the FE error: can the FE order be trusted?
    gap = float(np.min(np.diff(np.sort(gx)))) if len(gx) > 1 else np.inf
    fe_err = float(np.max(np.abs(g - gx)))
    if fe_err < gap:
        status, ours = _order_status(want, waves, exact_order), " ".join(f"{w:g}" for w in waves)
    else:  # the FE error exceeds the exact gap: the exact finite model decides the order
        status = REPRODUCED if exact_order == want else DIFFERS
        ours = " ".join(f"{w:g}" for w in exact_order) + " (exact: the FE does not resolve it)"
    tie = printed_tolerance(p["g_f_cr"])
    if status != REPRODUCED and _same_up_to_ties(want, sorted(zip(gx, waves, strict=True)), tie):
        status = REPRODUCED  # the paper's order is one its own printed digits allow
    rows.append(
        Row(
            f"{tag}.waves",
            f"Table 2, r_g = {rg}: waves of the first five points ({where})",
            " ".join(f"{w:g}" for w in want),
            ours,
            status,
            runtime_s=float(ds["runtime" + sfx].values[i]),
            note=f"exact finite-model order {' '.join(f'{w:g}' for w in exact_order)}; smallest "
            f"exact gap {gap:.2e}, max FE error {fe_err:.2e}; neighbours closer than "
            f"{printed_tolerance(p['g_f_cr']):.0e} (the paper's printed g_f) may swap",
        )
    )
    ours = float(g[0])
    eps_f, eps_s = float(ds["eps_f" + sfx].values[i, 0]), float(ds["eps_s" + sfx].values[i, 0])
    rows.append(
        value_row(
            f"{tag}.g_f_cr",
            f"Table 2, r_g = {rg}: g_f_cr of the first point, FE ({where})",
            p["g_f_cr"],
            ours,
            printed_tolerance(p["g_f_cr"]),
            abs(ours - float(gx[0])),  # the FE's own error, against the exact model
            stated_tol=TABLE2_STATED["g_f_cr"],
            note=f"exact finite model {float(gx[0]):.6f}; error bar: FE - exact; its strains "
            f"eps_f = {eps_f:.6f}, eps_s = {eps_s:.6f} (paper {p['eps_f_cr'].text}, "
            f"{p['eps_s_cr'].text}: the paper's own strains, row .strains)",
        )
    )
    return rows


def _strains_row(p, tag):
    """The paper's strains of a Table 2 line against the strains of its own ``g_f``
    (``eps_f = g/(1+g)``, ``eps_s`` of ``r_g g``): one finding with its ``g_f``, not rows of
    their own. Consistent (reproduced) where the paper's value, to half a unit of its last
    digit, and the strain of its ``g_f``, to the strain of half a unit of ``g_f``'s, overlap
    (:func:`~wrinkle.verify.report.by_agreement`); differs where they do not."""
    rg, g = p["growth_ratio"], float(p["g_f_cr"])
    half = printed_tolerance(p["g_f_cr"])
    worst_row = None
    parts = []
    for key, r in (("eps_f_cr", 1.0), ("eps_s_cr", rg)):
        ours = float(_nominal(r * g))
        bar = r * half / (1.0 + r * g) ** 2  # d eps / d g times the rounding of g
        # consistent where the two roundings overlap: the paper's eps to half its last digit,
        # ours from g to half of g's
        tol = printed_tolerance(p[key])
        row = Row("x", "x", p[key], ours, by_agreement(p[key], ours, tol, bar, tol + bar))
        row.tol, row.error, row.error_bar = tol, ours - float(p[key]), bar
        parts.append(f"{key}: {p[key].text} vs {ours:.6f} +- {bar:.1e} ({row.status})")
        if worst_row is None or _RANK[row.status] < _RANK[worst_row.status]:
            worst_row = row
    return Row(
        f"{tag}.strains",
        f"Table 2, r_g = {rg}: the paper's eps_f, eps_s against the strains of its g_f",
        f"{p['eps_f_cr'].text} {p['eps_s_cr'].text}",
        " ".join(f"{float(_nominal(r * g)):.6f}" for r in (1.0, rg)),
        worst_row.status,
        tol=worst_row.tol,
        error=worst_row.error,
        error_bar=worst_row.error_bar,
        note="; ".join(parts) + "; the paper's internal consistency (no FE involved)",
        evidence_of=f"{tag}.g_f_cr",
    )


_RANK = {DIFFERS: 0, NOT_REPRODUCED: 1, UNRESOLVED: 2, REPRODUCED: 3}


#: the accuracy stated for Table 2's numbers: ``reference/paper_values.yaml`` (table2) says
#: "g_f_cr within 0.002" in a comment, which the loader cannot read
TABLE2_STATED = {"g_f_cr": 0.002}


def _nominal(g):
    from wrinkle.prestate import nominal_strain

    return nominal_strain(g)


def _with_other_width(at_paper, at_ours, width):
    """One finding per Table 2 quantity: the row on the paper's width (the model the paper
    computed), with the same quantity on our width ``L = 4 L_crw`` (``width``, from our exact
    L_crw) as its evidence in the note, not a row of its own."""
    at_paper.id = at_paper.id.replace(".paper_width", "")
    at_paper.note += (
        f"; on our width L/h_f = {width:.4f} (4 x our exact L_crw): {fmt(at_ours.ours)}, "
        f"{at_ours.status}"
        + (
            ""
            if at_ours.status == at_paper.status
            else " (the width difference changes the status)"
        )
    )
    return at_paper


def table2_rows(pv, ds):
    """Table 2: a row comparing our width L = 4 L_crw (the paper's construction, from our
    exact L_crw) with the paper's, then per quantity one row on the paper's width (the model
    the paper computed; where the dataset has it), with our width's value as its evidence."""
    rows = []
    for i, p in enumerate(pv["table2"]):
        rg = p["growth_ratio"]
        L = float(ds.L_over_hf.values[i])
        bar = LOCATION_REL * L
        tol = printed_tolerance(p["L_over_hf"])
        rows.append(
            value_row(
                f"fe.table2.rg{rg:g}.width",
                f"Table 2, r_g = {rg}: model width L/h_f = 4 L_crw",
                p["L_over_hf"],
                L,
                tol,
                bar,
                note=f"L_crw/h_f = {float(ds.L_crw_exact.values[i]):.5f} from the exact local "
                f"minimum ({L / p['L_over_hf'] - 1:+.2%} from the paper's); error bar: the "
                "location of a smooth minimum to sqrt(eps)",
            )
        )
        ours_w = _table2_width_rows(p, ds, i, "", "our width")
        if "g_f_paper_width" in ds:
            paper_w = _table2_width_rows(p, ds, i, "_paper_width", "the paper's width")
            rows += [_with_other_width(a, b, L) for a, b in zip(paper_w, ours_w, strict=True)]
        else:
            rows += ours_w
        rows.append(_strains_row(p, f"fe.table2.rg{rg:g}"))
    rel = np.concatenate(
        [
            (ds["g_f" + s].values / ds["g_f_exact" + s].values - 1).ravel()
            for s in ("", "_paper_width")
        ]
    )
    err = float(np.abs(rel).max())
    rows.append(
        error_row(
            "fe.table2.vs_exact",
            "FE flat-path points vs the exact finite-model Stroh value (Table-2 models, default "
            "mesh): max rel. error",
            0.0,
            err,
            err,
            FE_REL_TOL,
            against="reference",
            note=f"{rel.size} points on both widths",
        )
    )
    return rows


def from_above_row(acc):
    """Whether the FE eigenvalues lie above the exact finite-model values, as a conforming
    displacement model's buckling loads must: on the accuracy study's 16-node ladder, whose
    errors (1e-6 and more) lie far above the roots' resolution. Table 2's production errors
    (3e-12 to 6e-9 on ``wave6p5``) are at that resolution, where a sign says nothing."""
    rel = np.asarray(acc.rel_err.values)
    levels = ", ".join(str(int(k)) for k in acc.level.values)
    return Row(
        "fe.accuracy.from_above",
        f"FE eigenvalues converge from above (16-node levels {levels}: all {rel.size} points "
        "of the FE accuracy study)",
        "> 0",
        f"min {rel.min():.2e}",
        by_verdict(True, {0: bool(rel.min() > 0)}),
        against="reference",
        note="a conforming displacement model overestimates a buckling load",
    )


def fe_rows(pv, table2=None, acc=None, width_files=()):
    """Rows of the FE stage."""
    rows = table2_rows(pv, table2) if table2 is not None else []
    if acc is not None:
        rows.append(from_above_row(acc))
        rate = float(acc.attrs["rate_vs_dofs"])
        rows.append(
            error_row(
                "fe.accuracy.rate",
                "FE eigenvalue error: observed rate in DOFs (bicubic: h^6 = DOFs^-3)",
                3.0,
                rate,
                rate - 3.0,
                0.5,
                against="reference",
                runtime_s=float(acc.runtime.values.sum()),
                note="tolerance 0.5: pre-asymptotic levels on a graded mesh",
            )
        )
    for path in dict.fromkeys(width_files):  # Figs 3 and 4 share some points
        ds = open_dataset(path)
        m, rg = ds.attrs["mu_ratio"], ds.attrs["growth_ratio"]
        e_g = float(ds.g_f_cr) / float(ds.g_f_cr_exact) - 1
        e_l = float(ds.L_crw_over_hf) / float(ds.L_crw_exact) - 1
        rows.append(
            error_row(
                f"fe.width.mu{m:g}.rg{rg:g}",
                f"FE width minimisation, mu_f/mu_s = {m:g}, r_g = {rg:g}: g_f,cr "
                "(FE - exact)/exact",
                0.0,
                e_g,
                e_g,
                FE_REL_TOL,
                against="reference",
                runtime_s=ds.attrs["runtime_s"],
                note=f"L_crw FE/exact - 1 = {e_l:.1e}",
            )
        )
    return rows


def verdict_rows(ver, boundary=None):
    """FE super/subcritical verdicts (second method) bracketing the analytic c1 = 0 boundary
    at ``(1 -+ delta)`` of its growth ratio."""
    rows = []
    tm = (
        float(boundary.transition_mu_ratio)
        if boundary is not None and "transition_mu_ratio" in boundary
        else np.nan
    )
    delta = float(ver.attrs.get("delta", np.nan))
    width = float(ver.attrs.get("width_over_lcrw", np.nan))
    n_below = n_above = 0
    for i, m in enumerate(ver.mu_ratio.values):
        lo, hi = int(ver.supercritical_lo.values[i]), int(ver.supercritical_hi.values[i])
        ok = lo == 1 and hi == 0
        n_below += ok and m < tm
        n_above += ok and m > tm
        rows.append(
            Row(
                f"fe.verdict.mu{m:g}",
                f"FE verdict (L = {width:g} L_crw), mu_f/mu_s = {m:g}: super at r_g = "
                f"{ver.growth_ratio_lo.values[i]:.4f}, sub at {ver.growth_ratio_hi.values[i]:.4f}",
                "super / sub",
                f"{'super' if lo else 'sub'} / {'super' if hi else 'sub'}",
                by_verdict(True, {0: ok}),
                against="reference",
                tol=f"+-{delta:.0%} of the c1 = 0 growth ratio",
                note=f"c1_FE = {ver.c1_fe_lo.values[i]:.3g} / {ver.c1_fe_hi.values[i]:.3g}; "
                f"analytic boundary r_g = {ver.growth_ratio_c1.values[i]:.4f}",
            )
        )
    m_all = ver.mu_ratio.values
    have_below, have_above = int(np.sum(m_all < tm)), int(np.sum(m_all > tm))
    ok = bool(
        np.isfinite(tm)
        and have_below >= 1
        and have_above >= 1
        and n_below == have_below
        and n_above == have_above
    )
    rows.append(
        Row(
            "fe.verdict.all",
            f"FE verdicts bracket the c1 = 0 boundary within {delta:.0%}: ratios below / above "
            "the meeting point with the Biot threshold",
            "all / all, >= 1 each side",
            f"{n_below} of {have_below} / {n_above} of {have_above}",
            by_verdict(True, {0: ok}),
            against="reference",
            runtime_s=ver.attrs.get("runtime_s", 0.0),
            note="above the meeting point the Biot mode is globally critical, yet the FE "
            "sinusoidal branch changes stability where our c1 does"
            if np.isfinite(tm)
            else "no meeting point computed: nothing to bracket",
        )
    )
    return rows


def locking_row(nu_lock=0.499):
    """Near-incompressibility: a four-wave model at nu = 0.499 vs its exact reference."""
    from wrinkle.analytic import critical as crit
    from wrinkle.analytic.finite_depth import modal_growths
    from wrinkle.fe.eigen import locate
    from wrinkle.fe.model import BilayerModel

    t0 = time.perf_counter()
    loc = crit.local_minimum(Bilayer(10.0, 1.0, nu_lock))
    L = 2 * math.pi / loc.kh
    model = BilayerModel(Bilayer(10.0, 1.0, nu_lock), 4 * L, 30 * L, L)
    g_ref = modal_growths(8, 4 * L, 30 * L, Bilayer(10.0, 1.0, nu_lock))[0]
    g, _ = locate(model, 8, g_ref)
    err = g / g_ref - 1
    return error_row(
        "fe.locking",
        f"no locking at nu = {nu_lock}: FE vs exact, mu_f/mu_s = 10, L = 4 L_crw, 4 waves",
        0.0,
        err,
        err,
        1e-3,
        against="reference",
        runtime_s=time.perf_counter() - t0,
        note="a locking element would be off by O(1); 1e-3 is 5x the compressible models' error",
    )
