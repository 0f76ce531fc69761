"""Parameter studies of the analytic stage, returned as xarray Datasets (units, long names).

Each function is what one workflow rule computes; the CLI writes the result with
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
from wrinkle.prestate import nominal_strain

MODE_CODES = {"sinusoidal": 0, "biot": 1}
_NAN = float("nan")


def _opt(x):
    return _NAN if x is None else float(x)


def _var(dims, data, units, long_name, **extra):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **extra})


def _cs_fields(states):
    return {
        "g_f_cr": ("1", "critical film growth factor g_f,cr"),
        "kh_cr": ("1", "critical wavenumber k h_f (0 = Biot mode)"),
        "eps_f_cr": ("1", "critical nominal strain of the film g_f/(1+g_f)"),
        "eps_s_cr": ("1", "critical nominal strain of the substrate g_s/(1+g_s)"),
        "g_f_local": ("1", "g_f at the local minimum kh_f > 0 (sinusoidal mode)"),
        "kh_local": ("1", "kh_f at the local minimum"),
        "L_crw_over_hf": ("1", "critical wrinkle wavelength 2 pi/kh_local in units of h_f"),
        "g_f_biot": ("1", "g_f of the Biot mode (kh_f -> 0)"),
        "runtime_s": ("s", "wall time of this critical state"),
    }


def _states_to_vars(dim, states):
    out = {}
    for name, (units, long_name) in _cs_fields(states).items():
        vals = [_opt(getattr(s, name)) for s in states]
        out[name] = _var((dim,), vals, units, long_name)
    out["mode"] = _var(
        (dim,),
        [MODE_CODES[s.mode] for s in states],
        "1",
        "critical mode",
        flag_values="0 1",
        flag_meanings="sinusoidal biot",
    )
    return out


def critical_vs_mu_ratio(mu_ratios, growth_ratio=1.0, nu=0.49) -> xr.Dataset:
    """Exact and asymptotic critical states over ``mu_f/mu_s`` (Fig 3 data)."""
    t0 = time.perf_counter()
    mu_ratios = np.asarray(mu_ratios, dtype=float)
    states = [crit.critical_state(m, growth_ratio, nu) for m in mu_ratios]
    v = _states_to_vars("mu_ratio", states)
    for order in ("first", "higher"):
        a = [asy.critical_asymptotic(m, growth_ratio, nu, order) for m in mu_ratios]
        v[f"eps_cr_asym_{order}"] = _var(
            ("mu_ratio",),
            [x["eps_f_cr"] for x in a],
            "1",
            f"{order}-order asymptotic critical film strain ({a[0]['formula']})",
        )
        v[f"kh_cr_asym_{order}"] = _var(
            ("mu_ratio",), [x["kh_cr"] for x in a], "1", f"{order}-order asymptotic kh_cr"
        )
        v[f"L_crw_over_hf_asym_{order}"] = _var(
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
    states = [crit.critical_state(mu_ratio, r, nu) for r in growth_ratios]
    v = _states_to_vars("growth_ratio", states)
    ref = crit.critical_state(mu_ratio, 0.0, nu).L_crw_over_hf
    inv = [0.0 if s.mode == "biot" else ref / s.L_crw_over_hf for s in states]
    v["inv_Lbar"] = _var(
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
        _opt(thr),
        {"units": "1", "long_name": "growth ratio at which the Biot mode becomes critical"},
    )
    ds["L_crw_over_hf_rg0"] = ((), float(ref), {"units": "1", "long_name": "L_crw/h_f at r_g = 0"})
    ds.attrs.update(mu_ratio=float(mu_ratio), nu=float(nu), title="critical states vs growth ratio")
    ds.attrs["runtime_s"] = time.perf_counter() - t0
    return ds


def kh_curve(mu_ratio, growth_ratio, khs, nu=0.49) -> xr.Dataset:
    """``g_f(kh_f)`` (lowest root) on ``khs`` with the local minimum and Biot value (Fig 5)."""
    t0 = time.perf_counter()
    khs = np.asarray(khs, dtype=float)
    g = crit.curve(khs, mu_ratio, growth_ratio, nu)
    loc = crit.local_minimum(mu_ratio, growth_ratio, nu)
    gb = crit.biot_growth(growth_ratio, nu)
    ds = xr.Dataset(
        {
            "g_f": _var(("kh",), g, "1", "lowest bifurcation film growth factor g_f(kh_f)"),
            "eps_f": _var(("kh",), nominal_strain(g), "1", "film nominal strain at g_f(kh_f)"),
            "g_f_local": (
                (),
                _opt(loc.g_f if loc else None),
                {"units": "1", "long_name": "local minimum of g_f (NaN: none)"},
            ),
            "kh_local": (
                (),
                _opt(loc.kh if loc else None),
                {"units": "1", "long_name": "kh_f at the local minimum (NaN: none)"},
            ),
            "g_f_biot": ((), _opt(gb), {"units": "1", "long_name": "Biot value g_f(kh_f -> 0)"}),
        },
        coords={"kh": ("kh", khs, {"units": "1", "long_name": "wavenumber k h_f"})},
    )
    ds.attrs.update(
        mu_ratio=float(mu_ratio),
        growth_ratio=float(growth_ratio),
        nu=float(nu),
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
        s, t = _timed(crit.local_minimum, m, 1.0, nu)
        e = nominal_strain(s.g_f)
        exact.append(e)
        t_exact.append(t)
        a1, ta1 = _timed(asy.critical_asymptotic, m, 1.0, nu, "first", repeat=20)
        ah, tah = _timed(asy.critical_asymptotic, m, 1.0, nu, "higher", repeat=20)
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
        crit.local_minimum(m, r, nu, xtol=1e-15, kh_tol=3e-10, kh_grid=np.geomspace(1e-3, 30, 48))
        for m, r in ref_pts
    ]
    err_g = np.zeros((len(settings), len(ref_pts)))
    err_k = np.zeros_like(err_g)
    cost = np.zeros_like(err_g)
    for i, (xt, kt, ratio, npts) in enumerate(settings):
        for j, (m, r) in enumerate(ref_pts):
            grid = np.geomspace(crit.KH_MIN, crit.KH_MAX, npts)
            s, t = _timed(
                crit.local_minimum, m, r, nu, xtol=xt, kh_tol=kt, ratio=ratio, kh_grid=grid
            )
            err_g[i, j] = abs(s.g_f - refs[j].g_f) / refs[j].g_f
            err_k[i, j] = abs(s.kh - refs[j].kh) / refs[j].kh
            cost[i, j] = t
    ds = xr.Dataset(
        {
            "eps_exact": _var(("mu_ratio",), exact, "1", "exact critical strain (r_g = 1)"),
            "runtime_exact": _var(("mu_ratio",), t_exact, "s", "run time of the exact solver"),
            "err_eps_first": _var(("mu_ratio",), e1, "1", "|eps_cr first-order - exact|"),
            "err_eps_higher": _var(("mu_ratio",), eh, "1", "|eps_cr higher-order - exact|"),
            "err_kh_first": _var(("mu_ratio",), k1, "1", "|kh_cr first-order - exact|"),
            "err_kh_higher": _var(("mu_ratio",), kh1, "1", "|kh_cr higher-order - exact|"),
            "runtime_first": _var(("mu_ratio",), t1, "s", "run time, first-order formula"),
            "runtime_higher": _var(("mu_ratio",), th, "s", "run time, higher-order formula"),
            "r_m": _var(("mu_ratio",), r_m, "1", "modulus ratio r_m = mu_s/mu_f"),
            "solver_rel_err_g": _var(
                ("setting", "point"), err_g, "1", "relative error of g_f,cr vs the tightest solve"
            ),
            "solver_rel_err_kh": _var(
                ("setting", "point"), err_k, "1", "relative error of kh_cr vs the tightest solve"
            ),
            "solver_runtime": _var(("setting", "point"), cost, "s", "run time of the solve"),
            "xtol": _var(("setting",), [s[0] for s in settings], "1", "root tolerance in g_f"),
            "kh_tol": _var(("setting",), [s[1] for s in settings], "1", "minimiser tolerance"),
            "scan_ratio": _var(
                ("setting",), [s[2] for s in settings], "1", "geometric scan ratio in g_f"
            ),
            "kh_points": _var(("setting",), [s[3] for s in settings], "1", "coarse kh grid size"),
            "point_mu_ratio": _var(("point",), [p[0] for p in ref_pts], "1", "mu_f/mu_s"),
            "point_growth_ratio": _var(("point",), [p[1] for p in ref_pts], "1", "g_s/g_f"),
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
            s = crit.critical_state(mu_ratio, r, nu)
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
            "g_f_cr": _var(("mu_ratio", "growth_ratio"), arr[..., 0], "1", "critical g_f"),
            "kh_cr": _var(("mu_ratio", "growth_ratio"), arr[..., 1], "1", "critical kh_f"),
            "mode": _var(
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
