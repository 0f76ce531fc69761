"""Parameter studies of the analytic stages (critical states, Fig 5 curves, the accuracy
study, the (mu_f/mu_s, r_g) landscape, the c1 = 0 boundary and c1's accuracy), returned as
xarray Datasets with units and long names; the CLI writes them with
:func:`wrinkle.io.write_dataset`.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import xarray as xr

from wrinkle.analytic import asymptotic as asy
from wrinkle.analytic import critical as crit
from wrinkle.bilayer import Bilayer
from wrinkle.datasets import (
    MODE_CODES,
    optional,
    single_threaded_pool,
    states_to_vars,
    variable,
)
from wrinkle.prestate import nominal_strain


def critical_vs_mu_ratio(mu_ratios, growth_ratio=1.0, nu=0.49) -> xr.Dataset:
    """Exact and asymptotic critical states over ``mu_f/mu_s`` (Fig 3 data)."""
    t0 = time.perf_counter()
    mu_ratios = np.asarray(mu_ratios, dtype=float)
    states = [crit.critical_state(Bilayer(m, growth_ratio, nu)) for m in mu_ratios]
    v = states_to_vars("mu_ratio", states)
    for order in ("first", "higher"):
        a = [asy.critical_asymptotic(Bilayer(m, growth_ratio, nu), order) for m in mu_ratios]
        v[f"eps_cr_asym_{order}"] = variable(
            ("mu_ratio",),
            [x["eps_f_cr"] for x in a],
            "1",
            f"{order}-order asymptotic critical film strain ({a[0]['formula']})",
        )
        v[f"kh_cr_asym_{order}"] = variable(
            ("mu_ratio",), [x["kh_cr"] for x in a], "1", f"{order}-order asymptotic kh_cr"
        )
        v[f"L_crw_over_hf_asym_{order}"] = variable(
            ("mu_ratio",),
            [2 * math.pi / x["kh_cr"] for x in a],
            "1",
            f"{order}-order asymptotic L_crw/h_f",
        )
    ds = xr.Dataset(
        v,
        coords={
            "mu_ratio": (
                "mu_ratio",
                mu_ratios,
                {"units": "1", "long_name": "stiffness ratio mu_f/mu_s"},
            )
        },
    )
    ds.attrs.update(
        growth_ratio=float(growth_ratio), nu=float(nu), title="critical states vs stiffness ratio"
    )
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


def critical_vs_growth_ratio(mu_ratio, growth_ratios, nu=0.49) -> xr.Dataset:
    """Critical states over ``r_g = g_s/g_f`` at one stiffness ratio (Fig 4 data), with the
    Biot threshold and ``1/Lbar = L_crw(r_g=0)/L_crw`` (0 where the Biot mode is critical)."""
    t0 = time.perf_counter()
    thr = crit.biot_threshold(mu_ratio, nu)
    growth_ratios = np.asarray(growth_ratios, dtype=float)
    if thr is not None and growth_ratios.min() < thr < growth_ratios.max():
        growth_ratios = np.unique(np.append(growth_ratios, thr))  # place the kink exactly
    states = [crit.critical_state(Bilayer(mu_ratio, r, nu)) for r in growth_ratios]
    v = states_to_vars("growth_ratio", states)
    ref = crit.critical_state(Bilayer(mu_ratio, 0.0, nu)).L_crw_over_hf
    inv = [0.0 if s.mode == "biot" else ref / s.L_crw_over_hf for s in states]
    v["inv_Lbar"] = variable(
        ("growth_ratio",), inv, "1", "1/Lbar = L_crw(r_g=0)/L_crw of the critical mode (0 = Biot)"
    )
    ds = xr.Dataset(
        v,
        coords={
            "growth_ratio": (
                "growth_ratio",
                growth_ratios,
                {"units": "1", "long_name": "growth ratio r_g = g_s/g_f"},
            )
        },
    )
    ds["biot_threshold"] = (
        (),
        optional(thr),
        {"units": "1", "long_name": "growth ratio at which the Biot mode becomes critical"},
    )
    ds["L_crw_over_hf_rg0"] = ((), float(ref), {"units": "1", "long_name": "L_crw/h_f at r_g = 0"})
    ds.attrs.update(mu_ratio=float(mu_ratio), nu=float(nu), title="critical states vs growth ratio")
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


def kh_curve(bilayer: Bilayer, khs) -> xr.Dataset:
    """``g_f(kh_f)`` (lowest root) on ``khs`` with the local minimum and Biot value (Fig 5)."""
    t0 = time.perf_counter()
    khs = np.asarray(khs, dtype=float)
    g = crit.curve(khs, bilayer)
    loc = crit.local_minimum(bilayer)
    gb = crit.biot_growth(bilayer.growth_ratio, bilayer.nu)
    ds = xr.Dataset(
        {
            "g_f": variable(("kh",), g, "1", "lowest bifurcation film growth factor g_f(kh_f)"),
            "eps_f": variable(("kh",), nominal_strain(g), "1", "film nominal strain at g_f(kh_f)"),
            "g_f_local": (
                (),
                optional(loc.g_f if loc else None),
                {"units": "1", "long_name": "local minimum of g_f (NaN: none)"},
            ),
            "kh_local": (
                (),
                optional(loc.kh if loc else None),
                {"units": "1", "long_name": "kh_f at the local minimum (NaN: none)"},
            ),
            "g_f_biot": (
                (),
                optional(gb),
                {"units": "1", "long_name": "Biot value g_f(kh_f -> 0)"},
            ),
        },
        coords={"kh": ("kh", khs, {"units": "1", "long_name": "wavenumber k h_f"})},
    )
    ds.attrs.update(
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        nu=bilayer.nu,
        title="g_f versus kh_f",
    )
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


def _timed(fn, *args, repeat=3, **kw):
    best = np.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn(*args, **kw)
        best = min(best, time.perf_counter() - t)
    return out, best


def critical_accuracy(mu_ratios, nu=0.49) -> xr.Dataset:
    """Error against run time for the analytic stage.

    (a) asymptotic first/higher order vs exact over ``mu_f/mu_s`` (error and cost per point);
    (b) the exact solver at loosened settings vs the tightest one (root tolerance ``xtol``,
    minimiser tolerance ``kh_tol``, scan ratio), error in ``g_f,cr`` and ``kh_cr``.
    """
    mu_ratios = np.asarray(mu_ratios, dtype=float)
    exact, t_exact = [], []
    e1, eh, k1, kh1, t1, th = [], [], [], [], [], []
    for m in mu_ratios:
        s, t = _timed(crit.local_minimum, Bilayer(m, 1.0, nu))
        e = nominal_strain(s.g_f)
        exact.append(e)
        t_exact.append(t)
        a1, ta1 = _timed(asy.critical_asymptotic, Bilayer(m, 1.0, nu), "first", repeat=20)
        ah, tah = _timed(asy.critical_asymptotic, Bilayer(m, 1.0, nu), "higher", repeat=20)
        e1.append(abs(a1["eps_f_cr"] - e))
        eh.append(abs(ah["eps_f_cr"] - e))
        k1.append(abs(a1["kh_cr"] - s.kh))
        kh1.append(abs(ah["kh_cr"] - s.kh))
        t1.append(ta1)
        th.append(tah)
    r_m = 1.0 / mu_ratios
    # (b) solver settings
    settings = [
        # (xtol, kh_tol, scan ratio, kh grid points)
        (1e-3, 1e-2, 1.5, 12),
        (1e-4, 1e-3, 1.4, 16),
        (1e-6, 1e-4, 1.3, 20),
        (1e-8, 1e-5, 1.2, 24),
        (1e-10, 1e-6, 1.15, 30),
        (1e-12, 1e-8, 1.12, 36),
        (1e-14, 1e-9, 1.12, 36),
    ]
    ref_pts = [(2.5, 1.0), (10.0, 1.0), (50.0, 1.0), (10.0, 3.0)]
    refs = [
        crit.local_minimum(
            Bilayer(m, r, nu), xtol=1e-15, kh_tol=3e-10, kh_grid=np.geomspace(1e-3, 30, 48)
        )
        for m, r in ref_pts
    ]
    err_g = np.zeros((len(settings), len(ref_pts)))
    err_k = np.zeros_like(err_g)
    cost = np.zeros_like(err_g)
    for i, (xt, kt, ratio, npts) in enumerate(settings):
        for j, (m, r) in enumerate(ref_pts):
            grid = np.geomspace(crit.KH_MIN, crit.KH_MAX, npts)
            s, t = _timed(
                crit.local_minimum, Bilayer(m, r, nu), xtol=xt, kh_tol=kt, ratio=ratio, kh_grid=grid
            )
            err_g[i, j] = abs(s.g_f - refs[j].g_f) / refs[j].g_f
            err_k[i, j] = abs(s.kh - refs[j].kh) / refs[j].kh
            cost[i, j] = t
    ds = xr.Dataset(
        {
            "eps_exact": variable(("mu_ratio",), exact, "1", "exact critical strain (r_g = 1)"),
            "runtime_exact": variable(("mu_ratio",), t_exact, "s", "run time of the exact solver"),
            "err_eps_first": variable(("mu_ratio",), e1, "1", "|eps_cr first-order - exact|"),
            "err_eps_higher": variable(("mu_ratio",), eh, "1", "|eps_cr higher-order - exact|"),
            "err_kh_first": variable(("mu_ratio",), k1, "1", "|kh_cr first-order - exact|"),
            "err_kh_higher": variable(("mu_ratio",), kh1, "1", "|kh_cr higher-order - exact|"),
            "runtime_first": variable(("mu_ratio",), t1, "s", "run time, first-order formula"),
            "runtime_higher": variable(("mu_ratio",), th, "s", "run time, higher-order formula"),
            "r_m": variable(("mu_ratio",), r_m, "1", "modulus ratio r_m = mu_s/mu_f"),
            "solver_rel_err_g": variable(
                ("setting", "point"), err_g, "1", "relative error of g_f,cr vs the tightest solve"
            ),
            "solver_rel_err_kh": variable(
                ("setting", "point"), err_k, "1", "relative error of kh_cr vs the tightest solve"
            ),
            "solver_runtime": variable(("setting", "point"), cost, "s", "run time of the solve"),
            "xtol": variable(("setting",), [s[0] for s in settings], "1", "root tolerance in g_f"),
            "kh_tol": variable(("setting",), [s[1] for s in settings], "1", "minimiser tolerance"),
            "scan_ratio": variable(
                ("setting",), [s[2] for s in settings], "1", "geometric scan ratio in g_f"
            ),
            "kh_points": variable(
                ("setting",), [s[3] for s in settings], "1", "coarse kh grid size"
            ),
            "point_mu_ratio": variable(("point",), [p[0] for p in ref_pts], "1", "mu_f/mu_s"),
            "point_growth_ratio": variable(("point",), [p[1] for p in ref_pts], "1", "g_s/g_f"),
        },
        coords={
            "mu_ratio": (
                "mu_ratio",
                mu_ratios,
                {"units": "1", "long_name": "stiffness ratio mu_f/mu_s"},
            )
        },
    )
    # observed orders from a log-log fit over the small-r_m half
    sel = r_m <= np.median(r_m)
    for name in ("err_eps_first", "err_eps_higher", "err_kh_first", "err_kh_higher"):
        y = ds[name].values[sel]
        ok = y > 0
        ds.attrs[f"order_{name}"] = float(np.polyfit(np.log(r_m[sel][ok]), np.log(y[ok]), 1)[0])
    ds.attrs.update(nu=float(nu), title="analytic stage: error against run time")
    return ds


def _landscape_row(args):
    mu_ratio, growth_ratios, nu = args
    out = np.full((len(growth_ratios), 3), np.nan)
    for j, r in enumerate(growth_ratios):
        try:
            s = crit.critical_state(Bilayer(mu_ratio, r, nu))
            out[j] = (s.g_f_cr, s.kh_cr, MODE_CODES[s.mode])
        except crit.CriticalStateError:
            pass
    return out


def landscape(mu_ratios, growth_ratios, nu=0.49, workers=2) -> xr.Dataset:
    """Critical states on a (mu_f/mu_s, r_g) grid, spread over ``workers`` processes."""
    t0 = time.perf_counter()
    mu_ratios = np.asarray(mu_ratios, float)
    growth_ratios = np.asarray(growth_ratios, float)
    jobs = [(m, growth_ratios, nu) for m in mu_ratios]
    if workers > 1:
        with ProcessPoolExecutor(workers) as ex:
            rows = list(ex.map(_landscape_row, jobs, chunksize=max(1, len(jobs) // (8 * workers))))
    else:
        rows = [_landscape_row(j) for j in jobs]
    arr = np.stack(rows)
    ds = xr.Dataset(
        {
            "g_f_cr": variable(("mu_ratio", "growth_ratio"), arr[..., 0], "1", "critical g_f"),
            "kh_cr": variable(("mu_ratio", "growth_ratio"), arr[..., 1], "1", "critical kh_f"),
            "mode": variable(
                ("mu_ratio", "growth_ratio"),
                arr[..., 2],
                "1",
                "critical mode (0 sinusoidal, 1 Biot)",
            ),
        },
        coords={
            "mu_ratio": ("mu_ratio", mu_ratios, {"units": "1", "long_name": "mu_f/mu_s"}),
            "growth_ratio": ("growth_ratio", growth_ratios, {"units": "1", "long_name": "g_s/g_f"}),
        },
    )
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


# --- weakly nonlinear stage ------------------------------------------------------------------
def _boundary_point(args):
    from wrinkle.analytic import weakly_nonlinear as wn

    m, nu = args
    t = time.perf_counter()
    rb = crit.biot_threshold(m, nu)
    rc = wn.c1_boundary(m, nu)
    return rc, rb, time.perf_counter() - t


def c1_boundary_curve(mu_ratios, nu=0.49, workers=2, with_transition=True) -> xr.Dataset:
    """Fig 6 data: growth ratio of ``c1 = 0`` and the Biot threshold over ``mu_f/mu_s``, the
    critical mode on the ``c1 = 0`` boundary, and where the two curves meet."""
    from wrinkle.analytic import weakly_nonlinear as wn

    t0 = time.perf_counter()
    mu_ratios = np.asarray(mu_ratios, float)
    jobs = [(float(m), nu) for m in mu_ratios]
    if workers > 1:
        with single_threaded_pool(workers) as ex:
            out = list(ex.map(_boundary_point, jobs))
    else:
        out = [_boundary_point(j) for j in jobs]
    rc = np.array([optional(o[0]) for o in out])
    rb = np.array([optional(o[1]) for o in out])
    mode = np.where(rc < rb, 0, 1)
    ds = xr.Dataset(
        {
            "growth_ratio_c1": variable(
                ("mu_ratio",), rc, "1", "growth ratio g_s/g_f at which c1 = 0 (local minimum)"
            ),
            "growth_ratio_biot": variable(
                ("mu_ratio",), rb, "1", "Biot threshold growth ratio (Biot mode critical above)"
            ),
            "mode_on_boundary": variable(
                ("mu_ratio",),
                mode,
                "1",
                "critical mode on the c1 = 0 boundary",
                flag_values="0 1",
                flag_meanings="sinusoidal biot",
            ),
            "runtime": variable(("mu_ratio",), [o[2] for o in out], "s", "run time per ratio"),
        },
        coords={
            "mu_ratio": (
                "mu_ratio",
                mu_ratios,
                {"units": "1", "long_name": "stiffness ratio mu_f/mu_s"},
            )
        },
    )
    if with_transition:
        t1 = time.perf_counter()
        lo_i = np.flatnonzero(mode == 0)
        hi_i = np.flatnonzero(mode == 1)
        if lo_i.size and hi_i.size and lo_i.max() < hi_i.min():
            m, r = wn.transition_point(nu, bracket=(mu_ratios[lo_i.max()], mu_ratios[hi_i.min()]))
            ds["transition_mu_ratio"] = (
                (),
                m,
                {"units": "1", "long_name": "mu_f/mu_s where c1 = 0 meets the Biot threshold"},
            )
            ds["transition_growth_ratio"] = (
                (),
                r,
                {"units": "1", "long_name": "growth ratio there"},
            )
            ds["transition_runtime"] = (
                (),
                time.perf_counter() - t1,
                {"units": "s", "long_name": "run time"},
            )
    ds.attrs.update(
        nu=float(nu), title="super/subcritical boundary (Fig 6)", normalisation=wn.NORMALISATION
    )
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


C1_LEVELS = [  # (p, n_film, n_sub, depth): the convergence study of c1
    (3, 2, 8, 30.0),
    (4, 2, 8, 30.0),
    (5, 2, 10, 35.0),
    (6, 2, 12, 40.0),
    (7, 2, 12, 40.0),
    (8, 2, 14, 45.0),
    (10, 3, 16, 50.0),
    (12, 3, 20, 50.0),
]


def c1_accuracy(
    points=((10.0, 1.0), (1.75, 1.0), (2.5, 2.0), (50.0, 0.5)), nu=0.49, levels=C1_LEVELS
) -> xr.Dataset:
    """c1 against resolution and run time; the finest level is the reference."""
    from wrinkle.analytic import weakly_nonlinear as wn

    c1 = np.zeros((len(levels), len(points)))
    g = np.zeros_like(c1)
    rt = np.zeros_like(c1)
    gex = np.zeros(len(points))
    for j, (m, r) in enumerate(points):
        loc = crit.local_minimum(Bilayer(m, r, nu))
        gex[j] = loc.g_f
        for i, (p, nf, ns, depth) in enumerate(levels):
            res = wn.Resolution(p=p, n_film=nf, n_sub=ns, depth=depth)
            out, t = _timed(wn.c1_coefficient, Bilayer(m, r, nu), res, kh=loc.kh, check_tol=0.05)
            c1[i, j], g[i, j], rt[i, j] = out.c1, out.g_f_cr_discrete, t
    ref = c1[-1]
    dofs = [2 * ((nf + ns) * p + 1) for (p, nf, ns, _) in levels]
    ds = xr.Dataset(
        {
            "c1": variable(("level", "point"), c1, "1", "c1 (normalisation: V2(h_f) = 1)"),
            "c1_rel_err": variable(
                ("level", "point"),
                np.abs(c1 - ref) / np.abs(ref),
                "1",
                "relative difference to the finest level",
            ),
            "g_c_discrete": variable(
                ("level", "point"), g, "1", "critical g_f of the discretisation"
            ),
            "g_c_rel_err": variable(
                ("level", "point"),
                np.abs(g - gex) / gex,
                "1",
                "relative error of the discrete critical g_f vs exact Stroh",
            ),
            "runtime": variable(("level", "point"), rt, "s", "run time of one c1"),
            "p": variable(("level",), [lv[0] for lv in levels], "1", "polynomial degree in X2"),
            "n_elements": variable(("level",), [lv[1] + lv[2] for lv in levels], "1", "elements"),
            "depth": variable(
                ("level",), [lv[3] for lv in levels], "1", "truncation depth k H of the substrate"
            ),
            "dofs": variable(("level",), dofs, "1", "degrees of freedom per harmonic"),
            "point_mu_ratio": variable(("point",), [pt[0] for pt in points], "1", "mu_f/mu_s"),
            "point_growth_ratio": variable(("point",), [pt[1] for pt in points], "1", "g_s/g_f"),
        },
        coords={
            "level": (
                "level",
                np.arange(len(levels)),
                {"units": "1", "long_name": "resolution level"},
            )
        },
    )
    ds.attrs.update(
        nu=float(nu),
        title="c1: error against resolution and run time",
        default_level=int(
            [lv[:3] for lv in levels].index(
                (wn.DEFAULT_RES.p, wn.DEFAULT_RES.n_film, wn.DEFAULT_RES.n_sub)
            )
        ),
    )
    return ds
