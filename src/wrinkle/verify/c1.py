"""Rows of the weakly nonlinear stage: the c1 sign change, C4 by a second method, the
super/subcritical boundary and where it meets the Biot threshold."""

from __future__ import annotations

import functools
import time

import numpy as np

from wrinkle.analytic import critical as crit
from wrinkle.analytic import finite_amplitude as fa
from wrinkle.analytic import weakly_nonlinear as wn
from wrinkle.bilayer import Bilayer
from wrinkle.verify.report import (
    DIFFERS,
    UNRESOLVED,
    Row,
    by_verdict,
    error_row,
    printed_tolerance,
    value_row,
)

#: root tolerance of the c1 sign change in mu_f/mu_s
ROOT_XTOL = 1e-10

#: the finer of the two resolutions that give the c1 error bar (degree, film and substrate
#: elements, depth): the c1 accuracy study's finest level
FINE = wn.Resolution(p=10, n_film=3, n_sub=16, depth=50.0)

#: C4 from the finite-amplitude energies must match Koiter's to this (relative): room above
#: the amplitude fit's own truncation (O(A^2) of the largest amplitude, 0.12^2 x 1e-2)
C4_TOL = 1e-4


@functools.lru_cache(maxsize=16)
def c1_sign_change(nu, res=None, bracket=(1.5, 2.2)):
    """Stiffness ratio where c1 changes sign for uniform growth (r_g = 1)."""
    from scipy.optimize import brentq

    res = res or wn.DEFAULT_RES
    return brentq(
        lambda m: wn.c1_coefficient(Bilayer(m, 1.0, nu), res).c1, *bracket, xtol=ROOT_XTOL
    )


@functools.lru_cache(maxsize=16)
def c1_sign_change_with_bar(nu):
    """``(mu_c1, error bar)``: the default resolution's sign change and its distance from the
    fine resolution's, plus the root tolerance."""
    m = c1_sign_change(float(nu))
    return m, abs(c1_sign_change(float(nu), FINE) - m) + ROOT_XTOL


def _incompressible_limit(nus=(0.49, 0.499, 0.4999, 0.49999)):
    """The r_g = 1 sign change over nu and its nu -> 0.5 limit (linear in 1 - 2 nu through the
    three closest), with the limit from the two closest as the error bar."""
    mus = [c1_sign_change(v) for v in nus]
    x = np.array([1 - 2 * v for v in nus])
    lim3 = float(np.polyval(np.polyfit(x[1:], mus[1:], 1), 0.0))
    lim2 = float(np.polyval(np.polyfit(x[2:], mus[2:], 1), 0.0))
    return nus, mus, lim3, abs(lim3 - lim2)


def literature_sign_row(m_lit, nu_lit, c4_koiter, c4_direct, m_root, runtime_s=0.0):
    """Is the literature's sign change a sign change of this model? ``C4`` at ``m_lit`` by
    Koiter and by the finite-amplitude energies (two methods; their difference is the error
    bar): both away from zero by more than it -> ``differs`` (the literature value is not
    where C4, and so c1, changes sign here); else ``unresolved``."""
    bar = abs(c4_koiter - c4_direct)
    away = min(abs(c4_koiter), abs(c4_direct)) > bar and c4_koiter * c4_direct > 0
    return Row(
        "c1.C4_at_literature_sign_change",
        f"C4 at the literature's sign change mu_f/mu_s = {m_lit:.5f}, r_g = 1, nu = {nu_lit}: "
        "Koiter and finite-amplitude energies",
        "0 (c1 changes sign there)",
        f"Koiter {c4_koiter:+.4e}, finite-amplitude {c4_direct:+.4e}",
        DIFFERS if away else UNRESOLVED,
        against="literature",
        error=c4_direct,
        error_bar=bar,
        runtime_s=runtime_s,
        evidence_of="c1.sign_change_incompressible",
        note=f"our sign change at this nu: {m_root:.6f}; from nu = {nu_lit} to 1/2 the trend "
        "moves it by the difference between this value and the extrapolated limit (row "
        "c1.sign_change_incompressible)",
    )


def c1_rows(pv, nu, boundary=None, accuracy=None, verdicts=None):
    """Rows of the weakly nonlinear stage. ``boundary``: the c1 = 0 curve (stage output);
    ``accuracy``: the c1 accuracy study; ``verdicts``: the FE super/subcritical verdicts, the
    second method for the meeting point with the Biot threshold."""
    rows = []
    wnl = pv["weakly_nonlinear"]
    # 1. Cai & Fu's incompressible sign change, from the nu -> 0.5 trend
    t0 = time.perf_counter()
    nus, mus, lim, bar_mu = _incompressible_limit()
    t = time.perf_counter() - t0
    r_m, bar = 1 / lim, bar_mu / lim**2
    tol = printed_tolerance(wnl[0]["r_m"])
    rows.append(
        value_row(
            "c1.sign_change_incompressible",
            wnl[0]["what"] + " [r_m = mu_s/mu_f, nu -> 0.5 extrapolated]",
            wnl[0]["r_m"],
            r_m,
            tol,
            bar,
            stated_tol=wnl[0].get("tol"),
            against="literature",
            runtime_s=t,
            note="mu_f/mu_s at nu = "
            + ", ".join(f"{v}: {m:.6f}" for v, m in zip(nus, mus, strict=True))
            + f"; limit {lim:.6f} (linear in 1 - 2 nu; error bar: from the two closest)",
        )
    )
    # 1b. the second method at the literature's value, as close to nu = 1/2 as c1 resolves
    t0 = time.perf_counter()
    nu_lit = nus[-1]
    m_lit = 1 / float(wnl[0]["r_m"])
    res = wn.c1_coefficient(Bilayer(m_lit, 1.0, nu_lit))
    c4, _ = fa.direct_C4(
        Bilayer(m_lit, 1.0, nu_lit),
        res.kh_cr,
        res.g_f_cr,
        amplitudes=(0.03, 0.06, 0.09, 0.12),
        nh=4,
    )
    rows.append(literature_sign_row(m_lit, nu_lit, res.C4, c4, mus[-1], time.perf_counter() - t0))
    rows[0].evidence.append("#c1.C4_at_literature_sign_change")
    # 2. the scene's nu, with its error bar (two resolutions and the root tolerance)
    t0 = time.perf_counter()
    m_nu, bar = c1_sign_change_with_bar(nu)
    t = time.perf_counter() - t0
    quoted = wnl[1]["mu_ratio_quoted"]
    tol = printed_tolerance(quoted)
    rows.append(
        value_row(
            "c1.sign_change_scene_nu",
            f"c1 sign change, r_g = 1, nu = {nu:g} (the paper quotes {quoted})",
            quoted,
            m_nu,
            tol,
            bar,
            runtime_s=t,
            evidence=["#c1.sign_change_incompressible"],
            note=f"error bar: default vs fine resolution + root tolerance; the quoted value is "
            f"the incompressible one ({1 / wnl[0]['r_m']:.4f}), which compressibility at nu = "
            f"{nu:g} moves by {m_nu - 1 / wnl[0]['r_m']:+.4f}",
        )
    )
    # 3. the second method for C4 (and so the sign of c1): finite-amplitude energies
    for m, rg in ((10.0, 1.0), (2.5, 1.0), (1.75, 1.0)):
        t0 = time.perf_counter()
        res = wn.c1_coefficient(Bilayer(m, rg, nu))
        c4, _ = fa.direct_C4(
            Bilayer(m, rg, nu), res.kh_cr, res.g_f_cr, amplitudes=(0.03, 0.06, 0.09, 0.12), nh=4
        )
        rel = (c4 - res.C4) / abs(res.C4)
        rows.append(
            error_row(
                f"c1.C4_second_method.mu{m:g}.rg{rg:g}",
                f"C4 (quartic energy), mu_f/mu_s = {m}, r_g = {rg}: finite-amplitude "
                "minimisation vs Koiter (relative)",
                res.C4,
                c4,
                rel,
                C4_TOL,
                against="reference",
                runtime_s=time.perf_counter() - t0,
                note="a second formulation: C4 fitted to finite-amplitude energy minimisations "
                "(four amplitudes, four harmonics), only W, no second-order solve",
            )
        )
    # 4. convergence of c1 in the resolution
    if accuracy is not None:
        d = int(accuracy.attrs["default_level"])
        e = float(np.max(accuracy.c1_rel_err.values[d]))
        tol = 1e-6
        rows.append(
            error_row(
                "c1.resolution",
                "c1 at the default resolution vs finest (max rel. error over 4 points)",
                0.0,
                e,
                e,
                tol,
                against="mesh",
                runtime_s=float(np.max(accuracy.runtime.values[d])),
                note="tolerance: 6 significant digits, the digits the report prints; the same "
                "method at its finest resolution (not an independent second method)",
            )
        )
    if boundary is None:
        return rows
    # 5. the boundary curves
    rc = boundary.growth_ratio_c1.values
    rc = rc[np.isfinite(rc)]
    increasing = bool(rc.size > 1 and np.all(np.diff(rc) > 0))
    rows.append(
        Row(
            "c1.boundary_increasing",
            "subcritical threshold r_g (c1 = 0) increases with mu_f/mu_s",
            "increasing",
            "increasing" if increasing else "not monotone",
            by_verdict(True, {0: increasing}),
            note=f"{rc.size} computed ratios",
        )
    )
    if "transition_mu_ratio" not in boundary:
        return rows
    tm = float(boundary.transition_mu_ratio)
    t0 = time.perf_counter()
    bar = meeting_error_bar(tm, nu)
    rows += transition_rows(
        wnl[2]["mu_ratio_quoted"],
        tm,
        float(boundary.transition_growth_ratio),
        bar,
        nu,
        verdicts,
        runtime_s=time.perf_counter() - t0 + float(boundary.transition_runtime),
    )
    m = boundary.mu_ratio.values
    mode = boundary.mode_on_boundary.values
    same = bool(np.all(mode[m < tm] == 0) and np.all(mode[m > tm] == 1))
    rows.append(
        Row(
            "c1.mode_on_boundary",
            "critical mode on the c1 = 0 boundary: sinusoidal below the meeting point, Biot above",
            "sinusoidal below, Biot above",
            "same" if same else "mixed",
            by_verdict(True, {0: same}),
            note=f"meeting point {tm:.4f} (ours)",
        )
    )
    return rows


def meeting_error_bar(tm, nu):
    """Error bar of the meeting point ``tm`` of the c1 = 0 curve and the Biot threshold: its
    distance from the meeting point at the fine resolution (searched within +-0.1 %; at least
    that if the fine root lies outside) plus the root tolerance."""
    from scipy.optimize import brentq

    def h(m):
        return np.log(wn.c1_boundary(m, nu, FINE) / crit.biot_threshold(m, nu))

    try:
        fine = brentq(h, tm * (1 - 1e-3), tm * (1 + 1e-3), xtol=1e-7, rtol=1e-10)
    except ValueError:
        return 1e-3 * tm
    return abs(fine - tm) + 1e-7


def transition_rows(quoted, tm, tr, bar, nu, verdicts=None, runtime_s=0.0):
    """Where the c1 = 0 curve meets the Biot threshold: ours ``tm`` (at r_g = ``tr``,
    +- ``bar``) beside the quoted value; then the FE verdicts at the ratio closest to the
    quoted one decide a difference (second method): the FE boundary lies in the bracket
    ``[(1 - delta), (1 + delta)]`` times our c1 = 0 growth ratio there, and a meeting at the
    quoted ratio needs the Biot threshold inside that bracket."""
    tol = printed_tolerance(quoted)
    rows = [
        value_row(
            "c1.meets_biot",
            "c1 = 0 curve meets the Biot threshold: mu_f/mu_s",
            quoted,
            tm,
            tol,
            bar,
            runtime_s=runtime_s,
            note=f"at r_g = {tr:.5f}; error bar: the meeting point at the fine resolution",
        )
    ]
    if verdicts is None:
        return rows
    mus = verdicts.mu_ratio.values
    i = int(np.argmin(np.abs(mus / float(quoted) - 1)))
    m = float(mus[i])
    delta = float(verdicts.attrs["delta"])
    rc = float(verdicts.growth_ratio_c1.values[i])
    rb = crit.biot_threshold(m, nu)
    lo, hi = float(verdicts.growth_ratio_lo.values[i]), float(verdicts.growth_ratio_hi.values[i])
    fe_agrees = bool(
        verdicts.supercritical_lo.values[i] == 1 and verdicts.supercritical_hi.values[i] == 0
    )
    gap = rc / rb - 1
    status = DIFFERS if fe_agrees and (lo > rb or hi < rb) else UNRESOLVED
    rows.append(
        Row(
            "c1.meets_biot_fe",
            f"FE verdicts at mu_f/mu_s = {m:g}: the c1 = 0 curve against the Biot threshold there",
            f"meet at {quoted}",
            f"c1 = 0 at r_g = {rc:.4f}, Biot threshold {rb:.4f} ({gap:+.1%})",
            status,
            error=gap,
            tol=delta,
            evidence=[f"#fe.verdict.mu{m:g}", "#c1.meets_biot"],
            evidence_of="c1.meets_biot",
            note=f"FE branch (L = {verdicts.attrs.get('width_over_lcrw', '?')} L_crw) "
            f"{'super' if fe_agrees else 'not super'} at "
            f"r_g = {lo:.4f} and {'sub' if fe_agrees else 'not sub'} at {hi:.4f} (+-{delta:.0%} "
            "of the c1 = 0 ratio): a meeting at the quoted ratio needs the Biot threshold "
            "inside that bracket",
        )
    )
    return rows
