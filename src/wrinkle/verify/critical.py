"""Rows of the linear bifurcation stage: critical states, Biot thresholds, limits, accuracy."""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import minimize_scalar

from wrinkle.analytic import asymptotic as asy
from wrinkle.analytic import critical as crit
from wrinkle.bilayer import Bilayer
from wrinkle.prestate import nominal_strain
from wrinkle.verify.report import (
    Row,
    by_value,
    by_verdict,
    error_row,
    printed_tolerance,
    value_row,
)

#: Roache's safety factor for an error estimated from two discretisations or fits: a check
#: of a converged value against an exact one allows this many estimated errors
SAFETY = 3.0

#: the printed Biot (1963) critical strain of the incompressible neo-Hookean half-space; the
#: row compares our nu -> 0.5 limit with the exact root of the cubic, to these digits
BIOT_1963 = "0.456311"

#: a tolerance wider than the printed digits, with the paper values file's own reason
WIDER = {
    "argmin_mu_ratio_of_L_crw": "paper_values.yaml: read off a coarsely sampled curve; the "
    "minimum is shallow; the row fails the printed digit, the stated accuracy says by how much",
}


def _timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def _tolerance_bar(fn, loose, tight, floor=0.0):
    """``(value, error bar)`` of a root-finder ``fn(**tol)``: the value at the tight
    tolerance, and its change from the loose one plus ``floor`` (the tight tolerance)."""
    v = fn(**tight)
    return v, abs(fn(**loose) - v) + floor


def biot_strain_exact():
    """Biot's surface instability of the incompressible neo-Hookean half-space in plane
    strain: ``xi = lambda^2`` is the real root of ``xi^3 + xi^2 + 3 xi - 1 = 0``; the critical
    nominal strain is ``1 - sqrt(xi)``."""
    r = np.roots([1.0, 1.0, 3.0, -1.0])
    xi = float(r[np.argmin(np.abs(r.imag))].real)
    return 1.0 - math.sqrt(xi)


def critical_state_rows(pv, nu):
    """Every ``critical_state`` entry of the paper values, ours beside it."""
    rows = []
    for e in pv["critical_state"]:
        what = e["what"]
        if "eps_cr" in e:
            m, rg = e["mu_ratio"], e["growth_ratio"]
            t0 = time.perf_counter()
            cs = crit.critical_state(Bilayer(m, rg, nu))
            loose = crit.critical_state(
                Bilayer(m, rg, nu), xtol=1e3 * crit.XTOL, kh_tol=1e3 * crit.KH_TOL
            )
            bar = abs(loose.eps_f_cr - cs.eps_f_cr) + crit.XTOL * cs.eps_f_cr
            tol = printed_tolerance(e["eps_cr"])
            rows.append(
                value_row(
                    f"critical.eps_cr.mu{m:g}.rg{rg:g}",
                    what,
                    e["eps_cr"],
                    cs.eps_f_cr,
                    tol,
                    bar,
                    stated_tol=e.get("tol"),
                    runtime_s=time.perf_counter() - t0,
                    note=f"mode {cs.mode}; error bar: change from a 1000x looser root tolerance",
                )
            )
        elif "argmin_mu_ratio_of_L_crw" in e:
            rg = e["growth_ratio"]
            xatol = 1e-4

            def minus_kh(m, rg=rg):
                return -crit.local_minimum(Bilayer(m, rg, nu)).kh  # max kh = min L_crw

            res, t = _timed(
                minimize_scalar,
                minus_kh,
                bounds=(1.2, 10.0),
                method="bounded",
                options={"xatol": xatol},
            )
            paper = e["argmin_mu_ratio_of_L_crw"]
            tol = printed_tolerance(paper)
            rows.append(
                Row(
                    f"critical.argmin_L_crw.rg{rg:g}",
                    what,
                    paper,
                    float(res.x),
                    by_value(paper, res.x, tol, xatol),
                    tol=tol,
                    stated_tol=e["tol"],
                    error=float(res.x) - paper,
                    error_bar=xatol,
                    runtime_s=t,
                    note=f"stated accuracy {e['tol']} ({WIDER['argmin_mu_ratio_of_L_crw']}); "
                    f"min L_crw/h_f = {2 * math.pi / -res.fun:.4f}; error bar: minimiser xatol",
                )
            )
        elif "local_minimum_exists_at_growth_ratio" in e:
            m = e["mu_ratio"]
            for rg, claim in [(r, True) for r in e["local_minimum_exists_at_growth_ratio"]] + [
                (r, False) for r in e["no_local_minimum_at_growth_ratio"]
            ]:
                loc, t = _timed(crit.local_minimum, Bilayer(m, rg, nu))
                rows.append(
                    Row(
                        f"critical.local_minimum.mu{m:g}.rg{rg:g}",
                        f"{what}: local minimum at r_g = {rg}",
                        "exists" if claim else "none",
                        "exists" if loc is not None else "none",
                        by_verdict(claim, {0: loc is not None}),
                        runtime_s=t,
                        note=f"kh_local = {loc.kh:.5f}, g_f = {loc.g_f:.6f}" if loc else "",
                    )
                )
        else:  # Biot threshold growth ratio
            m = e["mu_ratio"]
            t0 = time.perf_counter()
            thr, bar = _tolerance_bar(
                lambda m=m, **k: crit.biot_threshold(m, nu, **k),
                {"xtol": 1e-9},
                {"xtol": 1e-12},
                floor=1e-12 + 1e-13 * e["growth_ratio"],  # brentq's xtol + rtol |x|
            )
            tol = printed_tolerance(e["growth_ratio"])
            rows.append(
                value_row(
                    f"critical.biot_threshold.mu{m:g}",
                    what + f", mu_f/mu_s = {m}",
                    e["growth_ratio"],
                    thr,
                    tol,
                    bar,
                    stated_tol=e.get("tol"),
                    runtime_s=time.perf_counter() - t0,
                    note="error bar: change from a 1000x looser root tolerance, plus the tight one",
                )
            )
    return rows


def _biot_limit(nus=(0.499, 0.4999, 0.49999)):
    """Biot strain at ``nus``, extrapolated linearly in ``1 - 2 nu`` to 0.5 from the two
    closest and from all three (quadratic): ``(limit, error bar, values)``."""
    x = np.array([1 - 2 * v for v in nus])
    e = np.array([nominal_strain(crit.biot_growth_substrate(v)) for v in nus])
    lin = float(np.polyval(np.polyfit(x[1:], e[1:], 1), 0.0))
    quad = float(np.polyval(np.polyfit(x, e, 2), 0.0))
    return quad, abs(quad - lin), e


def limit_rows(nu):
    """Our solver against closed forms (not paper numbers): against ``reference``."""
    rows = []
    (lim, bar, vals), t = _timed(_biot_limit)
    exact = biot_strain_exact()
    tol = printed_tolerance(BIOT_1963)
    rows.append(
        error_row(
            "limit.biot_strain_incompressible",
            f"Biot strain, nu -> 0.5 (extrapolated in 1 - 2 nu) vs the incompressible root "
            f"(Biot 1963: {BIOT_1963})",
            exact,
            lim,
            lim - exact,
            tol,
            against="reference",
            error_bar=bar,
            runtime_s=t,
            note="nu = 0.499 / 0.4999 / 0.49999: "
            + ", ".join(f"{v:.7f}" for v in vals)
            + "; tolerance: half a unit of Biot's printed digit",
        )
    )
    khs = np.geomspace(1e-4, 50, 40)
    gs, t = _timed(crit.curve, khs, Bilayer(1.0, 1.0, nu))
    spread = float((gs.max() - gs.min()) / gs.mean())
    tol = 1e4 * crit.XTOL
    rows.append(
        error_row(
            "limit.homogeneous_flat_curve",
            "mu_f = mu_s, r_g = 1: relative spread of g_f(kh), kh in [1e-4, 50]",
            0.0,
            spread,
            spread,
            tol,
            against="reference",
            runtime_s=t,
            note="closed form: a homogeneous half-space has a kh-independent root; tolerance "
            "1e4 x the root tolerance (conditioning of the determinant at kh = 50)",
        )
    )
    # g2 (coefficient of r_m in kh_cr) from the exact solver vs the printed forms
    nu_i = 0.4999
    rms = np.array([1e-4, 2e-4, 4e-4, 8e-4])
    t0 = time.perf_counter()
    fit = []
    for rm in rms:
        loc = crit.local_minimum(Bilayer(1 / rm, 1.0, nu_i), kh_grid=np.geomspace(1e-4, 30, 60))
        fit.append((loc.kh - asy.coef_g1(nu_i) * rm ** (1 / 3)) / rm)
    # (kh - g1 r_m^(1/3))/r_m = g2 + g3 r_m^(1/3) + ...: extrapolate in r_m^(1/3) to 0
    x = rms ** (1 / 3)
    g2 = float(np.polyval(np.polyfit(x[:3], fit[:3], 1), 0.0))
    g2_next = float(np.polyval(np.polyfit(x[1:], fit[1:], 1), 0.0))
    bar = abs(g2 - g2_next)
    t = time.perf_counter() - t0
    g2_formula = asy.coef_g2(nu_i)
    rows.append(
        error_row(
            "limit.g2_exact_solver",
            "kh_cr: coefficient of r_m, nu -> 0.5, exact solver vs the general-nu g2",
            g2_formula,
            g2,
            g2 - g2_formula,
            SAFETY * bar,
            against="reference",
            error_bar=bar,
            runtime_s=t,
            note=f"extrapolated in r_m^(1/3) from r_m = {rms[:3].tolist()}; error bar: the "
            f"same from {rms[1:].tolist()}; tolerance {SAFETY:g} error bars; g2(nu = 0.5) = "
            "-27/20",
        )
    )
    printed = 3 / 20
    rows.append(
        value_row(
            "limit.g2_printed_incompressible",
            "kh_cr: printed incompressible coefficient of r_m (Eq. app7: +3/20)",
            printed,
            g2,
            0.0,
            bar,
            evidence=["#limit.g2_exact_solver"],
            note="an exact fraction (tolerance 0); the nu -> 0.5 limit of the paper's own g2 "
            "is -27/20: Eq. app7's +3/20 is a typo",
        )
    )
    return rows


#: the theory's orders of the asymptotic errors in r_m (paper Sec 3): tolerance 0.2 (0.1 for
#: an integer order over many decades), since an observed order over a finite range carries
#: the next term's share
ORDERS = (
    ("order_err_eps_higher", 2.0, 0.2),
    ("order_err_kh_first", 1.0, 0.1),
    ("order_err_kh_higher", 5 / 3, 0.2),
    # D(nu) is tiny at nu = 0.49, so the r_m^(4/3) term dominates the first-order strain
    # error over the plotted range
    ("order_err_eps_first", 4 / 3, 0.2),
)


def accuracy_rows(acc):
    rows = []
    for name, expect, tol in ORDERS:
        got = float(acc.attrs[name])
        rows.append(
            error_row(
                f"accuracy.{name}",
                f"observed order of the {name[6:].replace('_', ' ')} (in r_m)",
                expect,
                got,
                got - expect,
                tol,
                against="reference",
            )
        )
    best = float(np.nanmax(acc.solver_rel_err_g.values[-1]))
    tol = 1e4 * crit.XTOL
    rows.append(
        error_row(
            "accuracy.exact_solver_default",
            "exact solver, default settings: max rel. error in g_f,cr vs the tightest",
            0.0,
            best,
            best,
            tol,
            against="mesh",
            runtime_s=float(np.median(acc.solver_runtime.values[-1])),
            note="tolerance 1e4 x the root tolerance; the same solver at its tightest "
            "settings (not an independent second method)",
        )
    )
    return rows
