"""Verification report: one row per checked quantity, paper value beside ours.

Rows carry ``quantity, paper, ours, error, tol, status, runtime_s, note``; ``status`` is
``pass``/``fail`` for values with a tolerance and ``info`` for the paper's quoted claims
(reproduced and explained, not targets). Later stages append their own row builders.
"""

from __future__ import annotations

import functools
import math
import re
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from wrinkle.analytic import asymptotic as asy
from wrinkle.analytic import critical as crit
from wrinkle.io import open_dataset, write_dataset, write_text
from wrinkle.phase import PERIOD_NAMES, phase_of
from wrinkle.prestate import nominal_strain


def _row(quantity, paper, ours, tol=None, note="", runtime_s=0.0, error=None):
    if error is None and paper is not None and ours is not None:
        try:
            error = float(ours) - float(paper)
        except (TypeError, ValueError):
            error = None
    if tol is None:
        status = "info"
    else:
        status = "pass" if (error is not None and abs(error) <= tol) else "fail"
    return {
        "quantity": quantity,
        "paper": paper,
        "ours": ours,
        "error": error,
        "tol": tol,
        "status": status,
        "runtime_s": runtime_s,
        "note": note,
    }


def _timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def critical_state_rows(pv, nu):
    """Every ``critical_state`` entry of paper_values.yaml, plus our own limit checks."""
    rows = []
    for e in pv["critical_state"]:
        what = e["what"]
        if "eps_cr" in e:
            cs, t = _timed(crit.critical_state, e["mu_ratio"], e["growth_ratio"], nu)
            rows.append(
                _row(
                    what,
                    e["eps_cr"],
                    cs.eps_f_cr,
                    e["tol"],
                    runtime_s=t,
                    note=f"mode {cs.mode}; g_f(kh) is kh-independent here",
                )
            )
        elif "argmin_mu_ratio_of_L_crw" in e:
            from scipy.optimize import minimize_scalar

            def L(m, rg=e["growth_ratio"]):
                return -crit.local_minimum(m, rg, nu).kh  # max kh = min L_crw

            res, t = _timed(
                minimize_scalar, L, bounds=(1.2, 10.0), method="bounded", options={"xatol": 1e-4}
            )
            Lmin = 2 * math.pi / -res.fun
            rows.append(
                _row(
                    what,
                    e["argmin_mu_ratio_of_L_crw"],
                    float(res.x),
                    e["tol"],
                    runtime_s=t,
                    note=f"min L_crw/h_f = {Lmin:.4f}; shallow minimum",
                )
            )
        elif "local_minimum_exists_at_growth_ratio" in e:
            for rg in e["local_minimum_exists_at_growth_ratio"]:
                loc, t = _timed(crit.local_minimum, e["mu_ratio"], rg, nu)
                ok = loc is not None
                r = _row(
                    f"{what}: local minimum at r_g = {rg}",
                    "exists",
                    "exists" if ok else "none",
                    None,
                    runtime_s=t,
                    note=(f"kh_local = {loc.kh:.5f}, g_f = {loc.g_f:.6f}" if ok else ""),
                )
                r["status"] = "pass" if ok else "fail"
                rows.append(r)
            for rg in e["no_local_minimum_at_growth_ratio"]:
                loc, t = _timed(crit.local_minimum, e["mu_ratio"], rg, nu)
                r = _row(
                    f"{what}: local minimum at r_g = {rg}",
                    "none",
                    "none" if loc is None else "exists",
                    None,
                    runtime_s=t,
                )
                r["status"] = "pass" if loc is None else "fail"
                rows.append(r)
        else:  # Biot threshold growth ratio
            thr, t = _timed(crit.biot_threshold, e["mu_ratio"], nu)
            rows.append(
                _row(
                    what + f", mu_f/mu_s = {e['mu_ratio']}",
                    e["growth_ratio"],
                    thr,
                    e["tol"],
                    runtime_s=t,
                )
            )
    return rows


def limit_rows(nu):
    """Checks against closed forms and literature limits (not paper numbers)."""
    rows = []
    g, t = _timed(crit.biot_growth_substrate, 0.4999)
    rows.append(
        _row(
            "Biot strain, nu = 0.4999 -> incompressible 0.456311 (Biot 1963)",
            0.456311,
            nominal_strain(g),
            2e-4,
            runtime_s=t,
            note="compressible log-J neo-Hookean tends to the incompressible value",
        )
    )
    khs = np.geomspace(1e-4, 50, 40)
    gs, t = _timed(crit.curve, khs, 1.0, 1.0, nu)
    spread = float((gs.max() - gs.min()) / gs.mean())
    rows.append(
        _row(
            "mu_f = mu_s, r_g = 1: relative spread of g_f(kh), kh in [1e-4, 50]",
            0.0,
            spread,
            1e-10,
            runtime_s=t,
            note="closed form: kh-independent root",
        )
    )
    # g2 (coefficient of r_m in kh_cr) from the exact solver vs the printed forms
    nu_i = 0.4999
    rms = np.array([1e-4, 2e-4, 4e-4])
    t0 = time.perf_counter()
    fit = []
    for rm in rms:
        loc = crit.local_minimum(1 / rm, 1.0, nu_i, kh_grid=np.geomspace(1e-4, 30, 60))
        fit.append((loc.kh - asy.coef_g1(nu_i) * rm ** (1 / 3)) / rm)
    # remove the O(r_m^(1/3)) remainder of (kh - g1 r_m^(1/3))/r_m by Richardson on r_m^(1/3)
    x = rms ** (1 / 3)
    g2_exact = float(np.polyval(np.polyfit(x, fit, 1), 0.0))
    t = time.perf_counter() - t0
    rows.append(
        _row(
            "kh_cr: coefficient of r_m, nu -> 0.5, exact solver vs general-nu g2",
            asy.coef_g2(nu_i),
            g2_exact,
            0.02,
            runtime_s=t,
            note=f"g2(nu=0.5) = -27/20; exact solver at nu = {nu_i}: {g2_exact:.4f}",
        )
    )
    rows.append(
        _row(
            "kh_cr: printed incompressible coefficient of r_m (Eq. app7: +3/20)",
            3 / 20,
            g2_exact,
            None,
            runtime_s=0.0,
            note="INCONSISTENT in the paper: +3/20 is neither the nu -> 0.5 limit "
            "of g2 (-27/20) nor the exact solver's value; Eq. app7 is a typo",
        )
    )
    return rows


def accuracy_rows(acc: xr.Dataset):
    rows = []
    for name, expect, tol in (
        ("order_err_eps_higher", 2.0, 0.2),
        ("order_err_kh_first", 1.0, 0.1),
        ("order_err_kh_higher", 5 / 3, 0.2),
    ):
        rows.append(
            _row(
                f"observed order of the {name[6:].replace('_', ' ')} (in r_m)",
                expect,
                acc.attrs[name],
                tol,
            )
        )
    rows.append(
        _row(
            "observed order of the err eps first (in r_m)",
            1.0,
            acc.attrs["order_err_eps_first"],
            None,
            note="D(nu=0.49) = 0.0098 is tiny, so the r_m^(4/3) term dominates "
            "for r_m > 1e-5: slope 4/3 over the plotted range",
        )
    )
    best = float(np.nanmax(acc.solver_rel_err_g.values[-1]))
    rows.append(
        _row(
            "exact solver, default settings: rel. error in g_f,cr",
            0.0,
            best,
            1e-10,
            runtime_s=float(np.median(acc.solver_runtime.values[-1])),
        )
    )
    return rows


C1_NEAR = 0.02  # an FE verdict this close (relative) to the c1 sign change is not resolved


@functools.lru_cache(maxsize=16)
def c1_sign_change(nu, res=None, bracket=(1.5, 2.2)):
    """Stiffness ratio where c1 changes sign for uniform growth (r_g = 1)."""
    from scipy.optimize import brentq

    from wrinkle.analytic import weakly_nonlinear as wn

    res = res or wn.DEFAULT_RES
    return brentq(lambda m: wn.c1_coefficient(m, 1.0, nu, res).c1, *bracket, xtol=1e-10)


def _c1_evidence(rows):
    """What the c1 rows computed so far say about c1's own accuracy (for the transition row)."""
    out = []
    for r in rows:
        q = r["quantity"]
        if q.startswith("C4 (quartic energy)"):
            out.append(f"C4 vs finite-amplitude {r['error']:.1e} ({r['status']})")
        elif q.startswith("c1 at the default resolution"):
            out.append(f"c1 resolution {r['ours']:.1e} ({r['status']})")
        elif "Cai & Fu" in q:
            out.append(f"incompressible r_m {r['ours']:.5f} vs Cai & Fu ({r['status']})")
        elif q.startswith("c1 sign change, r_g = 1"):
            out.append(f"r_g = 1 sign change {r['ours']:.5f} ({r['status']})")
    return "; ".join(out) + "; FE verdicts: the rows 'FE verdict (L = 0.5 L_crw)'"


def c1_rows(pv, nu, boundary: xr.Dataset | None, accuracy: xr.Dataset | None):
    """Rows of the weakly nonlinear stage (issue 3)."""
    from wrinkle.analytic import finite_amplitude as fa
    from wrinkle.analytic import weakly_nonlinear as wn

    rows = []
    wnl = pv["weakly_nonlinear"]
    # 1. nu -> 0.5 trend of the r_g = 1 sign change, Richardson in (1 - 2 nu)
    t0 = time.perf_counter()
    nus = [0.49, 0.499, 0.4999, 0.49999]
    mus = [c1_sign_change(v) for v in nus]
    x = np.array([1 - 2 * v for v in nus])
    lim = float(np.polyval(np.polyfit(x[1:], mus[1:], 1), 0.0))
    t = time.perf_counter() - t0
    trend = ", ".join(f"nu={v}: {m:.5f}" for v, m in zip(nus, mus, strict=True))
    rows.append(
        _row(
            wnl[0]["what"] + " [r_m = mu_s/mu_f, nu -> 0.5 extrapolated]",
            wnl[0]["r_m"],
            1 / lim,
            wnl[0]["tol"],
            runtime_s=t,
            note=f"mu_f/mu_s trend {trend}; limit {lim:.5f}; converges like (1-2nu)",
        )
    )
    # 2. nu = 0.49 value with its error bar (resolution and root tolerance)
    fine = wn.Resolution(p=10, n_film=3, n_sub=16, depth=50.0)
    m49, t = _timed(c1_sign_change, 0.49, fine)
    err = abs(m49 - mus[0]) + 1e-9
    lo, hi = wnl[1]["plausible_range"]
    r = _row(
        "c1 sign change, r_g = 1, nu = 0.49 (paper quotes 1.753)",
        wnl[1]["mu_ratio_quoted"],
        mus[0],
        None,
        runtime_s=t,
        note=f"ours {mus[0]:.6f} +- {err:.1e} (p=7 vs p=10); compressibility at nu = 0.49 "
        f"moves the incompressible 1.7530 up by {mus[0] - 1 / 0.57045:.4f}",
    )
    r["status"] = "pass" if lo <= mus[0] <= hi else "fail"
    r["tol"] = f"range [{lo}, {hi}]"
    rows.append(r)
    # 3. independent evidence: finite-amplitude energies vs Koiter
    for m, rg in ((10.0, 1.0), (2.5, 1.0), (1.75, 1.0)):
        t0 = time.perf_counter()
        res = wn.c1_coefficient(m, rg, nu)
        c4, _ = fa.direct_C4(
            m, rg, nu, res.kh_cr, res.g_f_cr, amplitudes=(0.03, 0.06, 0.09, 0.12), nh=4
        )
        rel = (c4 - res.C4) / abs(res.C4)
        rows.append(
            _row(
                f"C4 (quartic energy), mu_f/mu_s = {m}, r_g = {rg}: finite-amplitude "
                "minimisation vs Koiter",
                res.C4,
                c4,
                None,
                error=rel,
                runtime_s=time.perf_counter() - t0,
                note="independent path: only W, no 2nd-order solve; error relative",
            )
        )
        rows[-1]["status"] = "pass" if abs(rel) < 1e-4 else "fail"
        rows[-1]["tol"] = 1e-4
    # 4. convergence
    if accuracy is not None:
        d = int(accuracy.attrs["default_level"])
        e = float(np.max(accuracy.c1_rel_err.values[d]))
        rows.append(
            _row(
                "c1 at the default resolution vs finest (max over 4 points)",
                0.0,
                e,
                1e-6,
                runtime_s=float(np.max(accuracy.runtime.values[d])),
                note="6 significant digits",
            )
        )
    # 5. the boundary curves
    if boundary is not None:
        rc = boundary.growth_ratio_c1.values
        ok = np.all(np.diff(rc[np.isfinite(rc)]) > 0)
        r = _row(
            "subcritical threshold r_g (c1 = 0) increases with mu_f/mu_s",
            "increasing",
            "increasing" if ok else "not monotone",
            None,
        )
        r["status"] = "pass" if ok else "fail"
        rows.append(r)
        if "transition_mu_ratio" in boundary:
            tm = float(boundary.transition_mu_ratio)
            tr = float(boundary.transition_growth_ratio)
            rows.append(
                _row(
                    "c1 = 0 curve meets the Biot threshold: mu_f/mu_s",
                    wnl[2]["mu_ratio_quoted"],
                    tm,
                    None,
                    runtime_s=float(boundary.transition_runtime),
                    note=f"at r_g = {tr:.5f}; evidence: {_c1_evidence(rows)}",
                )
            )
            m = boundary.mu_ratio.values
            mode = boundary.mode_on_boundary.values
            ok = np.all(mode[m < tm] == 0) and np.all(mode[m > tm] == 1)
            r = _row(
                "critical mode on the c1 = 0 boundary: sinusoidal below, Biot above",
                "sinusoidal below, Biot above",
                "same" if ok else "mixed",
                None,
            )
            r["status"] = "pass" if ok else "fail"
            rows.append(r)
    return rows


def fe_rows(pv, nu, table2: xr.Dataset | None, acc: xr.Dataset | None, width_files):
    """Rows of the FE stage (issue 4)."""
    rows = []
    if table2 is not None:
        for i, p in enumerate(pv["table2"]):
            ours = [float(w) for w in table2.waves.values[i]]
            want = [float(w) for w in p["waves"]]
            same = ours == want
            swap = sorted(ours) == sorted(want) and all(
                a == b or {a, b} == {3.5, 4.5} for a, b in zip(ours, want, strict=True)
            )
            r = _row(
                f"Table 2, r_g = {p['growth_ratio']}: waves of the first five points",
                " ".join(f"{w:g}" for w in want),
                " ".join(f"{w:g}" for w in ours),
                None,
                runtime_s=float(table2.runtime.values[i]),
                note="" if same else "3.5/4.5 pair nearly degenerate: order swapped",
            )
            r["status"] = "pass" if (same or swap) else "fail"
            rows.append(r)
            for key, name in (("g_f_cr", "g_f"), ("eps_f_cr", "eps_f"), ("eps_s_cr", "eps_s")):
                rows.append(
                    _row(
                        f"Table 2, r_g = {p['growth_ratio']}: {key} (first point)",
                        p[key],
                        float(table2[name].values[i, 0]),
                        0.002,
                    )
                )
        rel = table2.g_f.values / table2.g_f_exact.values - 1
        rows.append(
            _row(
                "FE flat-path points vs exact finite-model Stroh (Table-2 models, "
                "default mesh): max rel. error",
                0.0,
                float(np.abs(rel).max()),
                2e-4,
            )
        )
        r = _row(
            "FE eigenvalues converge from above (all 15 Table-2 points)",
            "> 0",
            f"min {rel.min():.2e}",
            None,
        )
        r["status"] = "pass" if rel.min() > 0 else "fail"
        rows.append(r)
    if acc is not None:
        rows.append(
            _row(
                "FE eigenvalue error: observed rate in DOFs (bicubic: h^6 = DOFs^-3)",
                3.0,
                acc.attrs["rate_vs_dofs"],
                0.5,
                runtime_s=float(acc.runtime.values.sum()),
            )
        )
    for path in width_files:
        ds = open_dataset(path)
        m, rg = ds.attrs["mu_ratio"], ds.attrs["growth_ratio"]
        e_g = float(ds.g_f_cr) / float(ds.g_f_cr_exact) - 1
        e_l = float(ds.L_crw_over_hf) / float(ds.L_crw_exact) - 1
        rows.append(
            _row(
                f"FE width minimisation, mu_f/mu_s = {m:g}, r_g = {rg:g}: g_f,cr "
                "(FE - exact)/exact",
                0.0,
                e_g,
                2e-4,
                runtime_s=ds.attrs["runtime_s"],
                note=f"L_crw FE/exact - 1 = {e_l:.1e}",
            )
        )
    return rows


def verdict_rows(ver: xr.Dataset, boundary: xr.Dataset | None):
    """FE super/subcritical verdicts bracketing the analytic c1 = 0 boundary."""
    rows = []
    tm = (
        float(boundary.transition_mu_ratio)
        if boundary is not None and "transition_mu_ratio" in boundary
        else np.nan
    )
    n_below = n_above = 0
    for i, m in enumerate(ver.mu_ratio.values):
        lo, hi = int(ver.supercritical_lo.values[i]), int(ver.supercritical_hi.values[i])
        ok = lo == 1 and hi == 0
        n_below += ok and m < tm
        n_above += ok and m > tm
        r = _row(
            f"FE verdict (L = 0.5 L_crw), mu_f/mu_s = {m:g}: super at r_g = "
            f"{ver.growth_ratio_lo.values[i]:.4f}, sub at {ver.growth_ratio_hi.values[i]:.4f}",
            "super / sub",
            f"{'super' if lo else 'sub'} / {'super' if hi else 'sub'}",
            None,
            note=f"c1_FE = {ver.c1_fe_lo.values[i]:.3g} / {ver.c1_fe_hi.values[i]:.3g}"
            f"; analytic boundary r_g = {ver.growth_ratio_c1.values[i]:.4f}",
        )
        r["status"] = "pass" if ok else "fail"
        rows.append(r)
    m_all = ver.mu_ratio.values
    have_below, have_above = int(np.sum(m_all < tm)), int(np.sum(m_all > tm))
    r = _row(
        "FE verdicts bracket the c1 = 0 boundary within 2 %: ratios below / above the transition",
        "all / all",
        f"{n_below} of {have_below} / {n_above} of {have_above}",
        None,
        runtime_s=ver.attrs.get("runtime_s", 0.0),
        note="above the transition the Biot mode is globally critical, yet the FE "
        "sinusoidal branch changes stability where our c1 does"
        if np.isfinite(tm)
        else "no c1 = 0 / Biot transition point computed: nothing to bracket",
    )
    # every computed ratio must agree, with at least one on each side of the transition
    ok = (
        np.isfinite(tm)
        and have_below >= 1
        and have_above >= 1
        and n_below == have_below
        and n_above == have_above
    )
    r["status"] = "pass" if ok else "fail"
    r["tol"] = "every ratio, >= 1 each side"
    rows.append(r)
    return rows


#: the uniform-growth sequences of paper Sec. 5.1 (paper_values.yaml phase_uniform_growth,
#: mu_*): eigenmode at B1, B2, ... and whether the branch bifurcating there is stable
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


def _load_summary(p):
    import json

    t = Path(p).read_text()
    return json.loads(t[t.index("{") :])  # BLAS may print warnings to stdout first


def _path_summary(path):
    d = _load_summary(path)
    parts = {k: v for k, v in (p.split("~") for p in Path(path).with_suffix("").parts[-3:])}
    return d, float(parts["mu_ratio"]), float(parts["growth_ratio"]), float(parts["width"])


def _sequence(pts):
    return " -> ".join(
        f"{p['label']} {p['mode']} ({p['waves']:g} w, "
        f"{'stable' if p['stable_branch'] else 'unstable'} branch"
        f"{'' if p.get('on_observable_path', True) else ', unstable path'})"
        for p in pts
    )


def _by_structure(pts):
    """``[(mode, stable branch)]`` with the paper's name for the side-band mode where period
    doubling loses stability (odd, at N -+ 1/2 waves of the N-wave wrinkle: the one-hump
    modulation the paper calls period quadrupling; see NAMING); other names unchanged."""
    out, first = [], None
    for k, p in enumerate(pts):
        mode = p["mode"]
        if first is None and mode == "sinusoidal":
            first = p["waves"]
        after_doubling = k > 0 and pts[k - 1]["mode"] == "period-doubling"
        side_band = first is not None and abs(abs(p["waves"] - first) - 0.5) < 1e-9
        if mode == "anti-symmetric" and after_doubling and side_band:
            mode = "period-quadrupling"
        out.append((mode, bool(p["stable_branch"])))
    return out


def sequence_status(ours, paper, stop=None):
    """``(status, why, k)`` of a B1, B2, ... sequence ``[(mode, stable branch)]`` against the
    paper's: ``fail`` when the structure differs, i.e. the branch at a point both have
    (index ``k``) is stable in one and unstable in the other; else ``info`` when only the mode
    names differ or the paper has points beyond our exploration's end (``stop``); else
    ``pass``."""
    word = {True: "stable", False: "unstable"}
    n = min(len(ours), len(paper))
    for k in range(n):
        if ours[k][1] != paper[k][1]:
            return (
                "fail",
                f"structure differs: the branch at B{k + 1} is {word[ours[k][1]]} "
                f"(paper: {word[paper[k][1]]})",
                k,
            )
    why = []
    names = ", ".join(
        f"B{i + 1} {a} (paper: {b})"
        for i, ((a, _), (b, _)) in enumerate(zip(ours[:n], paper[:n], strict=True))
        if a != b
    )
    if names:
        why.append(f"same stability structure, names differ: {names}")
    if len(ours) < len(paper):
        beyond = f"B{n + 1}" + (f"-B{len(paper)}" if len(paper) > n + 1 else "")
        why.append(
            f"the paper's {beyond} beyond our exploration"
            + (f" (stop: {stop})" if stop else "")
            + ": not compared"
        )
    return ("info" if why else "pass"), "; ".join(why), None


def stable_after_doubling(pts):
    """Is the branch bifurcating at the observable point that follows a stable period
    doubling stable? (The paper's "stable period quadrupling", whatever the eigenmode's name.)"""
    obs = [p for p in pts if p.get("on_observable_path", True)]
    for k, p in enumerate(obs[:-1]):
        if p["mode"] == "period-doubling" and p["stable_branch"]:
            return bool(obs[k + 1]["stable_branch"]), obs[k + 1]
    return False, None


def onset_gap(lo, hi, mu_c1):
    """Relative distance of the onset bracket ``(lo, hi]`` from ``mu_c1`` (0 inside it): a
    bracket far above or far below the c1 sign change is not explained by it."""
    return max(0.0, (lo or 0.0) / mu_c1 - 1, 1 - hi / mu_c1)


def _near_c1(x, mu_c1):
    """Relative distance of the ratio ``x`` from the computed c1 sign change (None: unknown)."""
    return None if mu_c1 is None else abs(x / mu_c1 - 1)


def path_rows(pv, paths, mu_c1=None, evidence=None):
    """Uniform growth, L = 4 L_crw: stable patterns on the observable path against the
    paper's thresholds, the B1, B2, ... sequence, and the pathway to the crease. ``mu_c1``:
    the c1 sign change at r_g = 1 and the scene's nu (:func:`c1_sign_change`), which a
    sinusoidal verdict this close to cannot resolve. ``evidence``: the level check
    (:func:`level_evidence`), which can confirm a sequence's stability after doubling."""
    pu = pv["phase_uniform_growth"]
    rows = []
    for path in paths:
        d, m, rg, w = _path_summary(path)
        if rg != 1.0 or w != 4.0:
            continue
        pts = d["bifurcation_points"]
        seq = _sequence(pts)
        obs = [p for p in pts if p.get("on_observable_path", True)]
        after, third = stable_after_doubling(pts)
        got = {
            "sinusoidal": any(p["mode"] == "sinusoidal" and p["stable_branch"] for p in obs),
            "period-doubling": any(
                p["mode"] == "period-doubling" and p["stable_branch"] for p in obs
            ),
            "period-quadrupling": after,
        }
        for name, key in (
            ("sinusoidal", "stable_sinusoidal_for_mu_ratio_above"),
            ("period-doubling", "stable_period_doubling_for_mu_ratio_above"),
            ("period-quadrupling", "stable_period_quadrupling_for_mu_ratio_above"),
        ):
            want = m > pu[key]
            label = (
                "stable pattern after period doubling (paper: period quadrupling)"
                if name == "period-quadrupling"
                else f"stable {name}"
            )
            note = f"paper: above {pu[key]}; stop: {d['stop']}"
            if name == "period-quadrupling" and third is not None:
                note = f"ours: {third['label']} {third['mode']} ({third['waves']:g} w); " + note
            r = _row(
                f"observable path, mu_f/mu_s = {m:g}, L = 4 L_crw: {label}",
                "yes" if want else "no",
                "yes" if got[name] else "no",
                None,
                runtime_s=d["runtime_s"],
                note=note,
            )
            r["status"] = "pass" if want == got[name] else "fail"
            near = _near_c1(m, mu_c1)
            if r["status"] == "fail" and name == "sinusoidal" and near is not None:
                if near <= C1_NEAR:
                    r["status"] = "explained"
                    r["note"] = (
                        f"{near:.1%} from the c1 sign change at this nu ({mu_c1:.5f}, c1 rows; "
                        "the paper quotes the incompressible 1.753): the FE verdict at "
                        f"L = 4 L_crw is not resolved within {C1_NEAR:.0%} of c1 = 0; " + r["note"]
                    )
            rows.append(r)
        if m in PAPER_SEQUENCES:
            paper = PAPER_SEQUENCES[m]
            key = "mu_" + f"{m:g}".replace(".", "p")
            r = _row(
                f"sequence of bifurcation points, mu_f/mu_s = {m:g}, L = 4 L_crw",
                " -> ".join(f"{a} ({'stable' if b else 'unstable'})" for a, b in paper),
                seq,
                None,
                runtime_s=d["runtime_s"],
                note=f"paper: {pu.get(key, '')}; {NAMING}",
            )
            r["status"], why, k = sequence_status(_by_structure(pts), paper, d.get("stop"))
            if r["status"] == "fail" and k and paper[k - 1][0] == "period-doubling":
                # the stability after doubling is what the level check measures at this ratio
                ev = next(
                    (
                        e
                        for e in evidence or []
                        if np.isclose(e["point"]["mu_ratio"], m)
                        and np.isclose(e["point"]["growth_ratio"], 1.0)
                    ),
                    None,
                )
                confirmed, mesh_note = _mesh_confirms(ev, paper[k][1], "after")
                if mesh_note:
                    why += "; " + mesh_note
                if confirmed:
                    r["status"] = "explained"
            if why:
                r["note"] = why + "; " + r["note"]
            rows.append(r)
        last = pts[-1] if pts else None
        crease_ok = bool(
            d.get("crease")
            and last is not None
            and last["mode"] == "anti-symmetric"
            and not last["stable_branch"]
        )
        r = _row(
            f"crease pathway, mu_f/mu_s = {m:g}: crease via an unstable path from an "
            "anti-symmetric point",
            "yes",
            "yes" if crease_ok else "no",
            None,
            runtime_s=d["runtime_s"],
            note=f"{pu['crease']}; stop: {d['stop']}; last point: "
            + (f"{last['label']} {last['mode']}" if last else "none"),
        )
        r["status"] = "pass" if crease_ok else "fail"
        if not d.get("crease"):  # the claim is not tested where no crease was reached
            r["status"] = "info"
            r["note"] = "no crease reached within the growth range / step budget; " + r["note"]
        rows.append(r)
    return rows


def path_accuracy_rows(ds, cfg):
    """The path stage against the exact finite-model eigenvalue (B1) and against its finest
    mesh / smallest step (B2), at the mesh level the scene's explorations use."""
    level = int(cfg.get("path", {}).get("mesh", 2))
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
    )
    rows.append(
        _row(
            f"path: B1 pinpointed by continuation vs exact finite-model eigenvalue ({where})",
            0.0,
            float(ds.rel_err_b1_exact.values[i]),
            1e-3,
            runtime_s=rt,
            note="relative; exact = finite-depth Stroh solution of the FE geometry",
        )
    )
    if ds.sizes["point"] > 1:
        e = ds.rel_err.values[i, 1]
        rows.append(
            _row(
                f"path: B2 (period doubling) g_f vs finest mesh, smallest step ({where})",
                0.0,
                float(e),
                1e-2,
                runtime_s=rt,
                note=f"relative; reference {ds.attrs['reference']}",
            )
        )
    steps = np.flatnonzero(lev == lev.max())
    if steps.size > 1:
        spread = float(np.nanmax(np.abs(ds.rel_err.values[steps, :])))
        rows.append(
            _row(
                "path: pinpointed g_f independent of the step size (finest mesh, all factors)",
                0.0,
                spread,
                1e-6,
                note="pinpointing to 1e-10 relative makes the located points step-independent",
            )
        )
    return rows


def level_check_points(cfg):
    """The level check's points ``[(mu_ratio, growth_ratio, meshes)]`` from the config."""
    c = (cfg.get("accuracy_path", {}) or {}).get("level_check") or {}
    return [
        (float(p["mu_ratio"]), float(p["growth_ratio"]), p["meshes"]) for p in c.get("points", [])
    ]


def level_evidence(check_jsons, paths, cfg):
    """The level check: phase-diagram points explored again at other mesh levels. One dict
    per point explored at the scene's mesh (``paths``) and at least one other level
    (``check_jsons``, ``.../mu_ratio~M/growth_ratio~G/width~W/mesh~K.json``): the point, the
    scene's level and, per level (the scene's included), the summary, its observable
    patterns and whether a stable pattern follows period doubling."""
    level = int(cfg.get("path", {}).get("mesh", 2))
    w = ((cfg.get("accuracy_path", {}) or {}).get("level_check") or {}).get("width_over_lcrw", 4)
    out = []
    for mu, rg, _ in level_check_points(cfg):
        key = f"mu_ratio~{num_str(mu)}/growth_ratio~{num_str(rg)}/"
        base = next((p for p in paths if key in p), None)
        at = f"{key}width~{num_str(float(w))}/mesh~"  # (Fig 9's checks share the directory)
        checks = [q for q in check_jsons if at in q]
        if base is None or not checks:
            continue
        by = {}
        for lev, p in [(level, base)] + [(_mesh_level(q), q) for q in checks]:
            d = _load_summary(p)
            pats = [o["pattern"] for o in d["observable_path"]]
            phases = [phase_of(q) for q in pats]
            by[lev] = {
                "summary": d,
                "patterns": pats,
                "after": _after_doubling(phases),
                "doubling": "period doubling" in phases,
            }
        out.append({"point": {"mu_ratio": mu, "growth_ratio": rg}, "level": level, "by_level": by})
    return out


def _jumps_alike(patterns):
    return ["unstable: jump" if p == "crease" else p for p in patterns]


def level_check_rows(check_jsons, paths, cfg):
    """The observable phase sequence of each level-check point at other mesh levels vs the
    scene's: a finer level must reproduce it (pass/fail); a coarser one is shown (info)."""
    w = ((cfg.get("accuracy_path", {}) or {}).get("level_check") or {}).get("width_over_lcrw", 4)
    return [r for ev in level_evidence(check_jsons, paths, cfg) for r in _level_rows(ev, float(w))]


def _level_rows(ev, width):
    c, level, by = ev["point"], ev["level"], ev["by_level"]

    def gs(x):
        return [p["g_f"] for p in x["bifurcation_points"] if p["on_observable_path"]]

    def folds(x):
        return "; ".join(
            f"{p['label']} subcritical, fold at {p['fold_g_f']:.6f}, stable from "
            f"{p['restabilises_g_f']:.6f}"
            for p in x["bifurcation_points"]
            if p.get("restabilises_g_f") is not None
        )

    def describe(lev):
        d = by[lev]["summary"]
        f = folds(d)
        return f"level {lev}: " + ", ".join(f"{g:.4f}" for g in gs(d)) + (f" ({f})" if f else "")

    rows = []
    for lev in sorted(k for k in by if k != level):
        ours, other = by[level]["patterns"], by[lev]["patterns"]
        n = min(len(ours), len(other))
        r = _row(
            f"path: observable phase sequence at mesh level {lev} vs level {level} "
            f"(mu_f/mu_s = {c['mu_ratio']:g}, r_g = {c['growth_ratio']:g}, "
            f"L = {width:g} L_crw)",
            " -> ".join(other[:n]),
            " -> ".join(ours[:n]),
            None,
            runtime_s=by[lev]["summary"].get("runtime_s", 0.0),
            note="observable points g_f, " + describe(level) + "; " + describe(lev),
        )
        # the check runs stop where the observable path jumps (no crease pathway): a jump
        # that the scene's run followed to self-contact is the same observable
        same = _jumps_alike(ours[:n]) == _jumps_alike(other[:n])
        if lev > level:
            r["status"] = "pass" if same else "fail"
        else:
            r["status"] = "info"
            r["note"] = (
                f"coarser mesh (shown, not a target){'' if same else ': differs'}; " + r["note"]
            )
        rows.append(r)
    return rows


def num_str(x):
    return f"{float(x):g}"


def _after_doubling(phases):
    """A stable pattern follows a period-doubling interval (phase names, :mod:`wrinkle.phase`)."""
    return any(
        a == "period doubling" and b not in ("crease", "jump", "flat")
        for a, b in zip(phases, phases[1:], strict=False)
    )


def _has_phase(ds, i, phase):
    """Phase ``phase`` observed in case ``i``; ``"after doubling"``: :func:`_after_doubling`."""
    phases = [str(p) for p in ds.phase.values[i] if str(p)]
    return _after_doubling(phases) if phase == "after doubling" else phase in phases


def _bracket(ds, phase):
    """``(largest mu without, smallest mu with)`` stable ``phase`` at r_g = 1 (FE cases)."""
    mus, has = [], []
    for i in range(ds.sizes["case"]):
        if str(ds.source.values[i]) != "FE" or not np.isclose(float(ds.growth_ratio[i]), 1.0):
            continue
        mus.append(float(ds.mu_ratio[i]))
        has.append(_has_phase(ds, i, phase))
    mus, has = np.array(mus), np.array(has)
    order = np.argsort(mus)
    mus, has = mus[order], has[order]
    if not has.any():
        return None
    first = int(np.argmax(has))
    return (float(mus[first - 1]) if first > 0 else None, float(mus[first])), bool(
        has[first:].all()
    )


_VERDICTS = {
    "after": ("stable branch after doubling", "none (jump)"),
    "doubling": ("stable period doubling", "no stable period doubling"),
}


def _mesh_confirms(evidence, paper_after, kind="after"):
    """Does the level check confirm, at its point, a verdict that contradicts the paper's
    (``paper_after``)? ``kind``: ``"after"`` (a stable pattern after period doubling) or
    ``"doubling"`` (stable period doubling). ``(confirmed, note)``: confirmed when the scene's
    level and every finer level agree and differ from the paper."""
    if not evidence:
        return False, ""
    by, level, c = evidence["by_level"], evidence["level"], evidence["point"]
    ours = by[level][kind]
    finer = [k for k in by if k > level]
    confirmed = ours != paper_after and bool(finer) and all(by[k][kind] == ours for k in finer)
    yes, no = _VERDICTS[kind]
    note = (
        f"mesh evidence at mu_f/mu_s = {c['mu_ratio']:g}, r_g = {c['growth_ratio']:g}: "
        + ", ".join(f"level {k}: {yes if by[k][kind] else no}" for k in sorted(by))
        + f" (scene: level {level}; level-check rows)"
    )
    return confirmed, note


def _explain_threshold(r, evidence, paper, kind):
    """Threshold row ``r`` (the paper: ``kind`` is stable above ``paper``) with the level
    check's uniform-growth points: their evidence goes in the note, and a failing row is
    explained where a finer mesh confirms ours against the paper (:func:`_mesh_confirms`)."""
    checked = [e for e in evidence or [] if np.isclose(e["point"]["growth_ratio"], 1.0)]
    found = [_mesh_confirms(e, e["point"]["mu_ratio"] > paper, kind) for e in checked]
    if found:
        r["note"] = "; ".join(n for _, n in found) + "; " + r["note"]
    if r["status"] == "fail" and any(ok for ok, _ in found):
        r["status"] = "explained"


def _follow_threshold(rows):
    """Per-ratio rows ("observable path, mu_f/mu_s = m: stable ...") that differ from the
    paper only because its threshold differs from ours take the threshold row's explained
    status: the same difference, in the direction the threshold row explains (ours "yes"
    below the paper's threshold after doubling; ours "no" above it for period doubling)."""
    for per_ratio, threshold, direction in (
        (
            "stable pattern after period doubling",
            "a stable pattern after period doubling",
            ("no", "yes"),
        ),
        ("stable period-doubling", "stable period doubling appears", ("yes", "no")),
    ):
        thr = next(
            (
                r
                for r in rows
                if r["quantity"].startswith("phase diagram (uniform)")
                and threshold in r["quantity"]
            ),
            None,
        )
        if thr is None or thr["status"] != "explained":
            continue
        for r in rows:
            if (
                r["quantity"].startswith("observable path, mu_f/mu_s")
                and per_ratio in r["quantity"]
                and r["status"] == "fail"
                and (r["paper"], r["ours"]) == direction
            ):
                r["status"] = "explained"
                r["note"] = (
                    "the threshold row's difference (ours " + str(thr["ours"]) + ", explained "
                    "there by the level check); " + r["note"]
                )


def phase_uniform_rows(pv, ds, evidence=None, mu_c1=None):
    """Fig 7(a): the stiffness ratios above which a stable pattern is observed. A difference
    from the paper after doubling is explained when the level check confirms ours at a ratio
    the paper's threshold excludes (:func:`_mesh_confirms`)."""
    pu = pv["phase_uniform_growth"]
    rows = []
    for phase, key in (
        ("sinusoidal", "stable_sinusoidal_for_mu_ratio_above"),
        ("period doubling", "stable_period_doubling_for_mu_ratio_above"),
        ("after doubling", "stable_period_quadrupling_for_mu_ratio_above"),
    ):
        paper = float(pu[key])
        br = _bracket(ds, phase)
        if br is None:
            r = _row(
                f"phase diagram (uniform): stable {phase} appears above mu_f/mu_s",
                paper,
                "never",
                None,
                note="no FE case shows it",
            )
            r["status"] = "fail"
        else:
            (lo, hi), monotone = br
            r = _row(
                f"phase diagram (uniform): stable {phase} appears above mu_f/mu_s",
                paper,
                f"in ({lo}, {hi}]" + ("" if monotone else ", not at every larger ratio"),
                None,
                note="bracket between neighbouring computed ratios",
            )
            inside = (lo is None or lo < paper) and paper <= hi
            # "stable above X" also claims every larger ratio: a phase that comes and goes
            # above its onset contradicts it, whatever the onset
            r["status"] = "pass" if inside and monotone else "fail"
            if not monotone:
                r["note"] = (
                    f"not monotone: stable {phase} at {hi} but absent at a larger computed "
                    "ratio; " + r["note"]
                )
        monotone = br is None or br[1]
        if phase == "after doubling":
            r["quantity"] = (
                "phase diagram (uniform): a stable pattern after period doubling (paper: "
                "period quadrupling) appears above mu_f/mu_s"
            )
            r["note"] += "; " + NAMING
            if monotone:
                _explain_threshold(r, evidence, paper, "after")
        if r["status"] == "fail" and phase == "sinusoidal" and monotone and br and mu_c1:
            (lo, hi), _ = br
            gap = onset_gap(lo, hi, mu_c1)
            if gap <= C1_NEAR:
                r["status"] = "explained"
                r["note"] = (
                    f"the paper quotes the incompressible 1.753; at this nu c1 changes sign at "
                    f"{mu_c1:.5f} (c1 rows); the FE onset bracket ({lo}, {hi}] reaches "
                    f"within {gap:.1%} of it (resolution {C1_NEAR:.0%})"
                )
        if phase == "period doubling" and monotone:
            _explain_threshold(r, evidence, paper, "doubling")
        rows.append(r)
    return rows


def phase_differential_rows(pv, ds, evidence=None):
    """Fig 8: Biot kinks, stable quadrupling ranges, period doubling as r_g -> 0."""
    pd = pv["phase_differential_growth"]
    rows = []
    kinks = dict(
        zip(ds.kink_mu_ratio.values.tolist(), ds.kink_growth_ratio.values.tolist(), strict=True)
    )
    for mu, key in ((10.0, "mu_10_biot_kink_growth_ratio"), (2.5, "mu_2p5_biot_kink_growth_ratio")):
        if mu in kinks:
            rows.append(
                _row(
                    f"phase diagram (differential): Biot kink, mu_f/mu_s = {mu:g}",
                    float(pd[key]),
                    float(kinks[mu]),
                    0.01,
                    note="exact analysis",
                )
            )

    def with_phase(mu, phase):
        return sorted(
            float(ds.growth_ratio[i])
            for i in range(ds.sizes["case"])
            if np.isclose(float(ds.mu_ratio[i]), mu)
            and str(ds.source.values[i]) == "FE"
            and _has_phase(ds, i, phase)
        )

    def fe_rgs(mu):
        return sorted(
            float(ds.growth_ratio[i])
            for i in range(ds.sizes["case"])
            if np.isclose(float(ds.mu_ratio[i]), mu) and str(ds.source.values[i]) == "FE"
        )

    lo, hi = pd["mu_10_stable_quadrupling_growth_ratio_range"]
    got = with_phase(10.0, "after doubling")
    grid = fe_rgs(10.0)
    want = [r for r in grid if lo <= r <= hi]
    r = _row(
        "phase diagram (differential): stable pattern after doubling (paper: quadrupling) "
        "at mu_f/mu_s = 10, r_g in",
        f"[{lo}, {hi}]",
        str(got),
        None,
        note=f"computed r_g: {grid}; expected at {want}",
    )
    r["status"] = "pass" if got == want else "fail"
    checked = [e for e in evidence or [] if np.isclose(e["point"]["mu_ratio"], 10.0)]
    confirmed = []
    for e in checked:
        rg_c = e["point"]["growth_ratio"]
        ok, note = _mesh_confirms(e, paper_after=lo <= rg_c <= hi)
        r["note"] = note + "; " + r["note"]
        if ok:
            confirmed.append(rg_c)
    # explained only if a finer mesh confirms ours at every r_g where we differ
    differ = sorted(set(got) ^ set(want))
    if r["status"] == "fail" and all(any(np.isclose(x, c) for c in confirmed) for x in differ):
        r["status"] = "explained"
        r["note"] = f"differs at r_g = {differ}, each confirmed on a finer mesh; " + r["note"]
    elif r["status"] == "fail":
        r["note"] = f"differs at r_g = {differ}; " + r["note"]
    rows.append(r)
    got25 = with_phase(2.5, "after doubling")
    r = _row(
        "phase diagram (differential): stable pattern after doubling (paper: quadrupling) "
        "at mu_f/mu_s = 2.5",
        "none",
        str(got25) if got25 else "none",
        None,
        note=f"computed r_g: {fe_rgs(2.5)}",
    )
    r["status"] = "pass" if not got25 else "fail"
    rows.append(r)
    for mu in (10.0, 2.5):
        grid = fe_rgs(mu)
        if not grid or grid[0] != 0.0:
            continue
        pdb = with_phase(mu, "period doubling")
        r = _row(
            f"phase diagram (differential): no stable period doubling at r_g = 0, "
            f"mu_f/mu_s = {mu:g}",
            "none",
            "present" if 0.0 in pdb else "none",
            None,
            note=f"stable doubling at r_g = {pdb}; paper: disappears as r_g -> "
            f"{pd['period_doubling_disappears_as_growth_ratio_to']}",
        )
        r["status"] = "pass" if 0.0 not in pdb else "fail"
        rows.append(r)
    return rows


def _off_path_only(d, rel=1e-3):
    """The search's stable states without those whose stable stretch is an interval of the
    observable path (a state unstable at g* whose branch restabilises where the observable
    path runs, e.g. the doubling branch between B2 and B3)."""
    obs = sorted(p["g_f"] for p in d["bifurcation_points"] if p["on_observable_path"])
    spans = list(zip(obs[:-1], obs[1:], strict=True))

    def on_path(s):
        return not s.get("stable_at_g_star", True) and any(
            abs(s["g_f_from"] - a) <= rel * a and abs(s["g_f_to"] - b) <= rel * b for a, b in spans
        )

    return [s for s in d["stable_off_observable_path"] if not on_path(s)]


def _aimed_at(shape, width):
    """The pattern a search's dent layout aims at (:func:`wrinkle.path.search.block_name` of
    its blocks, a dent's distance to a sliding end counted twice): ``"dents every 5 at 2.5"``
    in a model of 5 wavelengths -> ``"period-quintupling"``."""
    from wrinkle.path.search import block_name

    pos = [float(v) for v in shape.split(" at ")[1].split(",")]
    return block_name([2 * pos[0], *np.diff(pos), 2 * (width - pos[-1])])


def _aimed_outcomes(d, name, width):
    """What the search states from the dent layouts aimed at ``name`` turned into."""
    return [
        f"{f['shape']} -> "
        + (
            f"no perfect state (homotopy ends at delta {f['homotopy_fold_delta']:.2g})"
            if f["homotopy_fold_delta"] is not None
            else f"{f['pattern'] or 'none'} (neg {f['negative']} at g*"
            + (f", same as {f['same_as']})" if f["same_as"] else ")")
        )
        for f in d.get("search", [])
        if _aimed_at(f["shape"], width) == name
    ]


def _why_not_stable(d, name, width):
    """What a multistability run shows about a pattern it did not find stable: the loading
    path's bifurcation points after B1, the search states of that name and what the dent
    layouts aimed at it gave."""
    pts = [
        f"{p['label']} {p['g_f']:.4f} {p['mode']} ({p['waves']:g} waves, branch "
        f"{'stable' if p['stable_branch'] else 'unstable'})"
        for p in d["bifurcation_points"][1:]
        if p["on_observable_path"] and p["kind"] == "bifurcation"
    ]
    named = [
        f"{f['shape']} (neg {f['negative']} at g*)"
        for f in d.get("search", [])
        if f["pattern"] == name and f["homotopy_fold_delta"] is None
    ]
    aimed = _aimed_outcomes(d, name, width)
    return (
        f"loading path {', '.join(pts) or 'without further points'}; search states "
        f"named so: {', '.join(named) or 'none'}"
        + (f"; aimed at it: {', '.join(aimed)}" if aimed else "")
    )


def _loading_path(d):
    """The stable patterns of a run's loading path (its observable bifurcation points whose
    branch is stable, in order) and whether one follows period doubling."""
    pats = [
        p["mode"]
        for p in d["bifurcation_points"]
        if p["on_observable_path"] and p["kind"] == "bifurcation" and p["stable_branch"]
    ]
    return pats, "period-doubling" in pats[:-1]


def _multistability_check_rows(d, w, checks, mesh):
    """The loading path of a Fig 9 run at its mesh vs explorations of the same point and width
    on other meshes (a finer one must reproduce whether a stable pattern follows doubling).
    Returns the rows and, per other level, whether it agrees."""
    pats, after = _loading_path(d)
    rows, agree = [], {}
    for q in checks:
        k = _mesh_level(q)
        c = _load_summary(q)
        pats_k, after_k = _loading_path(c)
        r = _row(
            f"multistability, L = {w:g} L_crw: a stable pattern after doubling on the loading "
            f"path, mesh level {k} vs the scene's {mesh}",
            "-",
            "yes" if after_k else "no",
            None,
            runtime_s=c["runtime_s"],
            note=f"level {mesh}: {' -> '.join(pats)} ({'yes' if after else 'no'}); level {k}: "
            f"{' -> '.join(pats_k)}",
        )
        r["status"] = "info" if k < mesh else ("pass" if after_k == after else "fail")
        agree[k] = after_k == after
        rows.append(r)
    return rows, agree


def _mesh_level(q):
    """The mesh level ``K`` of a check file: ``.../mesh~K.json`` or ``.../mesh~K/blocks~B.json``."""
    return int(re.search(r"mesh~(\d+)", q).group(1))


def _search_verdict(name, c, k):
    """What the search ``c`` (a loaded ``.../mesh~K/blocks~B.json``, level ``k``) finds for
    the states named ``name``: ``("stable", note)`` if one is stable (at ``g*`` or where its
    branch restabilises), ``("unstable", note)`` if all are unstable and do not restabilise,
    ``(None, "")`` without such a state."""
    verdict, notes = None, []
    for f in c.get("search", []):
        if f["pattern"] != name or f["homotopy_fold_delta"] is not None:
            continue
        if f["negative"] == 0 or f.get("stable_pattern"):
            verdict = "stable"
            notes.append(
                f"{f['shape']} on level {k}: neg {f['negative']} at g*, stable "
                f"{f['g_f_from']:.4f}-{f['g_f_to']:.4f}"
            )
        else:
            verdict = verdict or "unstable"
            notes.append(f"{f['shape']} neg {f['negative']} at g* on level {k}")
    return verdict, "; ".join(notes)


def _not_found(r, d, name, width, one_hump, path_agree, search_checks, mesh):
    """Annotate the row ``r`` of a paper pattern that the run ``d`` (on mesh ``mesh``) did not
    find stable: why (:func:`_why_not_stable`), then the searches repeated on other meshes
    (``search_checks``, ``.../mesh~K/blocks~B.json``):

    - a finer mesh finding it unstable again explains the row; finding it stable passes it
      with the finer mesh's answer (noted as mesh-dependent);
    - on the finest level (:data:`wrinkle.fe.mesh.LEVELS`), a coarser search that repeats the
      dent layouts aimed at it and does not find it stable either, with (for the one-hump
      n-tupling) that level's loading path agreeing (``path_agree``: level -> bool), explains
      it: two mesh levels agree; a coarser one finding it stable is noted (mesh-dependent),
      the row stays "info".
    """
    r["note"] = f"not found stable: {_why_not_stable(d, name, width)}; " + r["note"]
    if one_hump and any(v for k, v in path_agree.items() if k > mesh):
        r["note"] = (
            f"mesh level {max(k for k, v in path_agree.items() if v and k > mesh)} confirms "
            "the loading path (no stable one-hump branch after doubling); " + r["note"]
        )
    checks = sorted(
        ((_mesh_level(q), _load_summary(q)) for q in search_checks),
        reverse=True,
        key=lambda kc: kc[0],
    )
    finer = [_search_verdict(name, c, k) for k, c in checks if k > mesh]
    if any(v == "stable" for v, _ in finer):
        r["ours"], r["status"] = "yes (finer mesh)", "pass"
        r["note"] = (
            f"found stable by the search on a finer mesh "
            f"({'; '.join(e for v, e in finer if v == 'stable')}); not at mesh level {mesh}, "
            "so mesh-dependent; " + r["note"]
        )
        return
    if any(v == "unstable" for v, _ in finer):
        r["status"] = "explained"
        r["note"] = (
            "the search on a finer mesh confirms: "
            f"{'; '.join(e for v, e in finer if v)}; " + r["note"]
        )
        return
    from wrinkle.fe.mesh import LEVELS

    if mesh is None or mesh < max(LEVELS):
        return  # a finer level exists: a coarser one agreeing is no evidence
    aims = {f["shape"] for f in d.get("search", []) if _aimed_at(f["shape"], width) == name}
    for k, c in checks:
        if k >= mesh or not aims or not aims <= {f["shape"] for f in c.get("search", [])}:
            continue
        verdict, evidence = _search_verdict(name, c, k)
        if verdict == "stable":
            r["note"] = (
                f"level {k} finds it stable ({evidence}): mesh-dependent, level {mesh} is the "
                "finer; " + r["note"]
            )
            return
        if one_hump and not path_agree.get(k):
            continue
        r["status"] = "explained"
        r["note"] = (
            f"levels {k} and {mesh} agree, not found stable: on level {k} "
            f"{', '.join(_aimed_outcomes(c, name, width))}"
            + (", and the same loading path" if one_hump else "")
            + "; "
            + r["note"]
        )
        return


def multistability_rows(pv, paths, checks=(), mesh=None, search_checks=()):
    """Fig 9 (mu_f/mu_s = 10, r_g = 2.5): stable n-tupling patterns at L = 5, 6, 7 L_crw
    (on the observable path or off it) and the modal-nudging check. ``checks``: explorations
    of the same point and widths on other mesh levels (``.../width~W/mesh~K.json``) than the
    runs' ``mesh`` (a finer level must reproduce whether a stable pattern follows doubling;
    a one-hump n-tupling not found stable says so in its note, but stays "info": the paper's
    n-tuplings lie off the loading path).
    ``search_checks``: searches repeated on other meshes (``.../width~W/mesh~K/blocks~B.json``),
    for a paper pattern not found stable: see :func:`_not_found` (a finer search decides it;
    on the finest level a coarser one agreeing explains it)."""

    ms = pv["multistability"]
    want = {
        5.0: (["period-quintupling"], ms["L_5_Lcrw"]),
        6.0: (["period-tripling", "period-sextupling"], ms["L_6_Lcrw"]),
        # "later adjacent quadrupling + tripling blocks": one dent 4 and 3 wavelengths from the
        # ends (a dent's distance to a sliding end counts twice in the block name)
        7.0: (["period-septupling", "blocks 4+3"], ms["L_7_Lcrw"]),
    }
    rows = []
    for path in paths:
        d = _load_summary(path)
        w = float(Path(path).stem.split("~")[1])
        d["stable_off_observable_path"] = _off_path_only(d)
        found = {p["pattern"] for p in d["observable_stable_patterns"]} | {
            p["pattern"] for p in d["stable_off_observable_path"]
        }
        # the paper's "period n-tupling" at L = n L_crw is the one-hump amplitude modulation
        # of the n waves, which we name by its period: anti-symmetric at n -+ 1/2 waves
        n_w = int(round(w))
        one_hump = any(
            p["mode"] == "anti-symmetric"
            and abs(abs(p["waves"] - n_w) - 0.5) < 1e-9
            and p["stable_branch"]
            for p in d["bifurcation_points"]
        )
        if one_hump:
            found = found | {f"one-hump modulation of {n_w} waves"}
        off = sorted({p["pattern"] for p in d["stable_off_observable_path"]})
        mine = [q for q in checks if f"/width~{num_str(w)}/mesh~" in q]
        check_rows, path_agree = _multistability_check_rows(d, w, mine, mesh)
        rows += check_rows
        if w in want:
            names, text_paper = want[w]
            for name in names:
                hit = name in found or (name == PERIOD_NAMES.get(n_w) and one_hump)
                label = f"{name} (adjacent quadrupling + tripling)" if "+" in name else name
                r = _row(
                    f"multistability, L = {w:g} L_crw: stable {label}",
                    "yes",
                    "yes" if hit else "no",
                    None,
                    runtime_s=d["runtime_s"],
                    note=f"paper: {text_paper}; ours stable: {sorted(found)} "
                    f"(off the loading path: {off})",
                )
                r["status"] = "pass" if hit else "info"
                if not hit:
                    other = [q for q in search_checks if f"/width~{num_str(w)}/" in q]
                    one = name == PERIOD_NAMES.get(n_w)
                    _not_found(r, d, name, w, one, path_agree, other, mesh)
                rows.append(r)
        targets = sorted({n["shape"] for n in d.get("nudging", [])})
        for shape in targets:
            nud = [n for n in d["nudging"] if n["shape"] == shape]
            landed = [n["delta"] for n in nud if n["lands"]]
            r = _row(
                f"modal nudging, L = {w:g} L_crw: a dent imperfection ({shape}) steers the "
                f"loading path onto the stable {nud[0]['target']} state off the natural path",
                "idea only (Sec 5.3)",
                f"lands from traction {min(landed):g} mu_s" if landed else "does not land",
                None,
                runtime_s=d["runtime_s"],
                note="; ".join(
                    f"traction {n['delta']:g}: lands {n['lands']}, corr target "
                    f"{n['corr_target']:.3f} / natural {n['corr_natural']:.3f}"
                    for n in nud
                ),
            )
            r["status"] = "info"  # the paper names the idea only: no claim to reproduce
            rows.append(r)
        srch = d.get("search", [])
        if srch:
            keep = {(s["shape"], s["g_f_from"]) for s in d["stable_off_observable_path"]}
            found = [
                f
                for f in srch
                if f["new"] and f.get("stable_pattern") and (f["shape"], f["g_f_from"]) in keep
            ]
            r = _row(
                f"multistability search, L = {w:g} L_crw: stable states off the natural "
                f"path at g* = {d['g_star']:.4f} ({len(srch)} dent patterns)",
                "found by exploring the branch tree (paper)",
                ", ".join(
                    f"{f['stable_pattern']} (stable {f['g_f_from']:.4f}-{f['g_f_to']:.4f})"
                    for f in found
                )
                or "none",
                None,
                runtime_s=d["runtime_s"],
                note="; ".join(
                    f"{f['shape']}: "
                    + (
                        f"neg {f['negative']}, {'new' if f['new'] else f['same_as']}, "
                        f"{f['pattern']}"
                        if f["homotopy_fold_delta"] is None
                        else "no perfect state"
                    )
                    for f in srch
                ),
            )
            r["status"] = "info"
            rows.append(r)
    return rows


def locking_row(nu_lock=0.499):
    """Near-incompressibility: a one-wave model at nu = 0.499 vs its exact reference."""
    from wrinkle.analytic.finite_depth import modal_growths
    from wrinkle.fe.eigen import locate
    from wrinkle.fe.model import BilayerModel

    t0 = time.perf_counter()
    loc = crit.local_minimum(10.0, 1.0, nu_lock)
    L = 2 * math.pi / loc.kh
    model = BilayerModel(10.0, 1.0, 4 * L, 30 * L, L, nu_lock)
    g_ref = modal_growths(8, 4 * L, 30 * L, 10.0, 1.0, nu_lock)[0]
    g, _ = locate(model, 8, g_ref)
    return _row(
        f"no locking at nu = {nu_lock}: FE vs exact, mu_f/mu_s = 10, L = 4 L_crw, 4 waves",
        0.0,
        g / g_ref - 1,
        1e-3,
        runtime_s=time.perf_counter() - t0,
    )


def _mu_c1(files, nu):
    """The c1 sign change at r_g = 1 for the scene's nu, when the scene has the c1 stage."""
    if "c1_boundary" not in files and "accuracy_c1" not in files:
        return None
    return float(c1_sign_change(float(nu)))


def build(paper_values_path, inputs, cfg):
    pv = yaml.safe_load(Path(paper_values_path).read_text())
    nu = float(cfg.get("nu", 0.49))
    files = dict(s.split("=", 1) for s in inputs)
    rows = critical_state_rows(pv, nu) + limit_rows(nu)
    if "accuracy_critical" in files:
        rows += accuracy_rows(open_dataset(files["accuracy_critical"]))
    if "c1_boundary" in files or "accuracy_c1" in files:
        rows += c1_rows(
            pv,
            nu,
            open_dataset(files["c1_boundary"]) if "c1_boundary" in files else None,
            open_dataset(files["accuracy_c1"]) if "accuracy_c1" in files else None,
        )
    if "table2" in files or "fe_width" in files:
        rows += fe_rows(
            pv,
            nu,
            open_dataset(files["table2"]) if "table2" in files else None,
            open_dataset(files["accuracy_fe"]) if "accuracy_fe" in files else None,
            [p for p in files.get("fe_width", "").split(",") if p],
        )
        rows.append(locking_row())
    checks = [p for p in files.get("level_check", "").split(",") if p]
    paths = [p for p in files.get("paths", "").split(",") if p]
    evidence = level_evidence(checks, paths, cfg) if checks and paths else []
    if paths:
        rows += path_rows(pv, paths, _mu_c1(files, nu), evidence)
    if "accuracy_path" in files:
        rows += path_accuracy_rows(open_dataset(files["accuracy_path"]), cfg)
    if evidence:
        rows += level_check_rows(checks, paths, cfg)
    if "phase_uniform" in files:
        rows += phase_uniform_rows(
            pv, open_dataset(files["phase_uniform"]), evidence, _mu_c1(files, nu)
        )
    _follow_threshold(rows)
    if files.get("multistability"):
        rows += multistability_rows(
            pv,
            [p for p in files["multistability"].split(",") if p],
            [p for p in files.get("multistability_check", "").split(",") if p],
            int((cfg.get("multistability") or {}).get("mesh", cfg.get("path", {}).get("mesh", 2))),
            [p for p in files.get("multistability_search_check", "").split(",") if p],
        )
    if "phase_differential" in files:
        rows += phase_differential_rows(pv, open_dataset(files["phase_differential"]), evidence)
    if "fe_verdicts" in files:
        rows += verdict_rows(
            open_dataset(files["fe_verdicts"]),
            open_dataset(files["c1_boundary"]) if "c1_boundary" in files else None,
        )
    return rows


def _fmt(x):
    if isinstance(x, bool | np.bool_):
        return str(bool(x))
    if x is None:
        return "-"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "nan"
        return f"{x:.6g}"
    return str(x)


def _first_clause(note, limit=160):
    """The note up to its first ``;`` (the row's own evidence comes first), at most ``limit``
    characters."""
    head = str(note).split("; ")[0].strip()
    return head if len(head) <= limit else head[: limit - 3].rstrip() + "..."


def reviewer_summary(rows):
    """Markdown lines: every row that is not a plain ``pass`` (fail first, then explained,
    then info), with its row number in the full table and its note's first clause, so that a
    reviewer sees each disagreement with the paper before the full table."""
    order = {"fail": 0, "explained": 1, "info": 2}
    picked = sorted(
        ((i, r) for i, r in enumerate(rows, 1) if r["status"] != "pass"),
        key=lambda ir: (order.get(ir[1]["status"], 3), ir[0]),
    )
    out = [
        "",
        "## For the reviewer: every row that is not a plain pass",
        "",
        "| # | status | quantity | paper | ours | evidence (first clause of the note) |",
        "|---|---|---|---|---|---|",
    ]
    for i, r in picked:
        cells = (r["status"], r["quantity"], _fmt(r["paper"]), _fmt(r["ours"]))
        out.append(f"| {i} | " + " | ".join(cells) + f" | {_first_clause(r['note'])} |")
    if not picked:
        out.append("| - | - | every row passes | - | - | - |")
    return out


def write(rows, out_md, out_nc, cfg):
    n_fail = sum(r["status"] == "fail" for r in rows)
    lines = [
        f"# Verification report (scene `{cfg.get('scene', '?')}`)",
        "",
        f"{len(rows)} rows, {sum(r['status'] == 'pass' for r in rows)} pass, {n_fail} fail, "
        f"{sum(r['status'] == 'explained' for r in rows)} explained (we differ from the paper; "
        "the note gives the evidence), "
        f"{sum(r['status'] == 'info' for r in rows)} info (quoted claims, not targets).",
        "",
    ]
    lines += reviewer_summary(rows)
    lines += [
        "",
        "## All rows",
        "",
        "| # | quantity | paper | ours | error | tol | status | run time [s] | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, r in enumerate(rows, 1):
        lines.append(
            f"| {i} | "
            + " | ".join(
                _fmt(r[k])
                for k in (
                    "quantity",
                    "paper",
                    "ours",
                    "error",
                    "tol",
                    "status",
                    "runtime_s",
                    "note",
                )
            )
            + " |"
        )
    write_text("\n".join(lines) + "\n", out_md)
    n = len(rows)
    ds = xr.Dataset(
        {
            "quantity": (
                ("row",),
                np.array([r["quantity"] for r in rows], dtype=object),
                {"units": "1", "long_name": "checked quantity"},
            ),
            "paper": (
                ("row",),
                np.array([_fmt(r["paper"]) for r in rows], dtype=object),
                {"units": "1", "long_name": "paper / reference value"},
            ),
            "ours": (
                ("row",),
                np.array([_fmt(r["ours"]) for r in rows], dtype=object),
                {"units": "1", "long_name": "our value"},
            ),
            "error": (
                ("row",),
                np.array([r["error"] if isinstance(r["error"], float) else np.nan for r in rows]),
                {"units": "1", "long_name": "ours - paper"},
            ),
            "status": (
                ("row",),
                np.array([r["status"] for r in rows], dtype=object),
                {"units": "1", "long_name": "pass / fail / info"},
            ),
            "runtime_s": (
                ("row",),
                np.array([float(r["runtime_s"]) for r in rows]),
                {"units": "s", "long_name": "run time of the check"},
            ),
        },
        coords={"row": ("row", np.arange(n), {"units": "1", "long_name": "row index"})},
    )
    write_dataset(ds, out_nc, config=cfg)
    return n_fail
