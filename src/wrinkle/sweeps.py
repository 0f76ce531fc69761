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


def _single_threaded_pool(workers):
    """Process pool whose workers run one BLAS thread each: the c1 solves call LAPACK, and
    two processes with two spinning BLAS threads each on two cores run ~8x slower."""
    import multiprocessing as mp
    import os

    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # read by the freshly spawned interpreters
    return ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"))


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
        with _single_threaded_pool(workers) as ex:
            out = list(ex.map(_boundary_point, jobs))
    else:
        out = [_boundary_point(j) for j in jobs]
    rc = np.array([_opt(o[0]) for o in out])
    rb = np.array([_opt(o[1]) for o in out])
    mode = np.where(rc < rb, 0, 1)
    ds = xr.Dataset(
        {
            "growth_ratio_c1": _var(
                ("mu_ratio",), rc, "1", "growth ratio g_s/g_f at which c1 = 0 (local minimum)"
            ),
            "growth_ratio_biot": _var(
                ("mu_ratio",), rb, "1", "Biot threshold growth ratio (Biot mode critical above)"
            ),
            "mode_on_boundary": _var(
                ("mu_ratio",),
                mode,
                "1",
                "critical mode on the c1 = 0 boundary",
                flag_values="0 1",
                flag_meanings="sinusoidal biot",
            ),
            "runtime": _var(("mu_ratio",), [o[2] for o in out], "s", "run time per ratio"),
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
        loc = crit.local_minimum(m, r, nu)
        gex[j] = loc.g_f
        for i, (p, nf, ns, depth) in enumerate(levels):
            res = wn.Resolution(p=p, n_film=nf, n_sub=ns, depth=depth)
            out, t = _timed(wn.c1_coefficient, m, r, nu, res, kh=loc.kh, check_tol=0.05)
            c1[i, j], g[i, j], rt[i, j] = out.c1, out.g_f_cr_discrete, t
    ref = c1[-1]
    dofs = [2 * ((nf + ns) * p + 1) for (p, nf, ns, _) in levels]
    ds = xr.Dataset(
        {
            "c1": _var(("level", "point"), c1, "1", "c1 (normalisation: V2(h_f) = 1)"),
            "c1_rel_err": _var(
                ("level", "point"),
                np.abs(c1 - ref) / np.abs(ref),
                "1",
                "relative difference to the finest level",
            ),
            "g_c_discrete": _var(("level", "point"), g, "1", "critical g_f of the discretisation"),
            "g_c_rel_err": _var(
                ("level", "point"),
                np.abs(g - gex) / gex,
                "1",
                "relative error of the discrete critical g_f vs exact Stroh",
            ),
            "runtime": _var(("level", "point"), rt, "s", "run time of one c1"),
            "p": _var(("level",), [lv[0] for lv in levels], "1", "polynomial degree in X2"),
            "n_elements": _var(("level",), [lv[1] + lv[2] for lv in levels], "1", "elements"),
            "depth": _var(
                ("level",), [lv[3] for lv in levels], "1", "truncation depth k H of the substrate"
            ),
            "dofs": _var(("level",), dofs, "1", "degrees of freedom per harmonic"),
            "point_mu_ratio": _var(("point",), [pt[0] for pt in points], "1", "mu_f/mu_s"),
            "point_growth_ratio": _var(("point",), [pt[1] for pt in points], "1", "g_s/g_f"),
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


# --- FE stage --------------------------------------------------------------------------------
def fe_width_point(mu_ratio, growth_ratio, nu=0.49, level=None) -> xr.Dataset:
    """One FE width-minimisation result (a Fig 3 triangle or Fig 4 square)."""
    from wrinkle.fe.mesh import DEFAULT_LEVEL
    from wrinkle.fe.width import fe_width

    r = fe_width(mu_ratio, growth_ratio, nu, DEFAULT_LEVEL if level is None else level)
    names = {
        "L_crw_over_hf": "FE critical wavelength (minimising width / 1 wave)",
        "L_crw_error": "error bound of the minimiser: stencils h and 2h + rounding (fe.width)",
        "L_crw_brent": "Brent's minimiser before the stencil (noise-limited)",
        "g_f_cr": "FE critical film growth",
        "g_f_cr_noise": "rounding resolution of g_f_cr (bordered-function noise / slope)",
        "eps_f_cr": "FE critical film strain",
        "eps_s_cr": "FE critical substrate strain",
        "L_crw_exact": "exact L_crw/h_f (local minimum)",
        "g_f_cr_exact": "exact g_f at it",
    }
    ds = xr.Dataset(
        {k: ((), float(r[k]), {"units": "1", "long_name": v}) for k, v in names.items()}
    )
    ds.attrs.update(
        mu_ratio=float(mu_ratio),
        growth_ratio=float(growth_ratio),
        nu=float(nu),
        level=int(r["level"]),
        dofs=int(r["dofs"]),
        evaluations=r["evaluations"],
        runtime_s=r["runtime_s"],
        title="FE width minimisation",
    )
    return ds


def _flat_path_points(mu_ratio, growth_ratio, L, depth, nu, count, level):
    from wrinkle.fe.eigen import fe_eigen

    out = fe_eigen(mu_ratio, growth_ratio, L, depth, nu, count, level)
    m = out["modes"]
    return (
        [x["g_f"] for x in m],
        [x["g_ref"] for x in m],
        [x["waves"] for x in m],
        out["runtime_s"],
        out["dofs"],
    )


def table2(
    mu_ratio, growth_ratios, paper_widths, nu=0.49, level=None, count=5, depth_over_lcrw=30.0
):
    """Table 2: the first ``count`` flat-path bifurcation points of the FE model of width
    ``L = 4 L_crw`` (``L_crw = 2 pi / kh`` of our exact local minimum) and depth
    ``depth_over_lcrw L_crw``, and the same on the paper's widths ``paper_widths`` (L/h_f, one
    per growth ratio; depth ``depth_over_lcrw L/4`` likewise), each beside the exact
    finite-model value (finite-depth Stroh) of the same mode."""
    from wrinkle.analytic.critical import local_minimum

    n = len(growth_ratios)
    shape = (n, count)
    out = {w: {k: np.zeros(shape) for k in ("g", "gr", "waves")} for w in ("ours", "paper")}
    rt = {"ours": [], "paper": []}
    dofs = {"ours": [], "paper": []}
    l_crw = []
    for i, rg in enumerate(growth_ratios):
        loc = local_minimum(mu_ratio, rg, nu)
        if loc is None:
            raise ValueError(f"table2: no local minimum at mu_ratio={mu_ratio}, r_g={rg}")
        l_crw.append(2 * np.pi / loc.kh)
        for w, L in (("ours", 4 * l_crw[-1]), ("paper", float(paper_widths[i]))):
            g, gr, wv, t, nd = _flat_path_points(
                mu_ratio, rg, L, depth_over_lcrw * L / 4, nu, count, level
            )
            out[w]["g"][i], out[w]["gr"][i], out[w]["waves"][i] = g, gr, wv
            rt[w].append(t)
            dofs[w].append(nd)
    rg = np.asarray(growth_ratios, float)
    dims = ("growth_ratio", "point")
    v = {
        "L_crw_exact": _var(
            ("growth_ratio",), l_crw, "1", "critical wavelength L_crw/h_f (exact local minimum)"
        ),
        "L_over_hf": _var(
            ("growth_ratio",), 4 * np.array(l_crw), "1", "model width L/h_f = 4 L_crw (ours)"
        ),
        "L_over_hf_paper": _var(
            ("growth_ratio",), [float(x) for x in paper_widths], "1", "the paper's width L/h_f"
        ),
    }
    for w, sfx, where in (
        ("ours", "", "on L = 4 L_crw"),
        ("paper", "_paper_width", "on the paper's L"),
    ):
        g = out[w]["g"]
        v["g_f" + sfx] = _var(dims, g, "1", f"FE bifurcation growth g_f {where}")
        v["g_f_exact" + sfx] = _var(
            dims, out[w]["gr"], "1", f"exact finite-model g_f of the same mode {where}"
        )
        v["eps_f" + sfx] = _var(dims, nominal_strain(g), "1", f"film strain {where}")
        v["eps_s" + sfx] = _var(
            dims, nominal_strain(g * rg[:, None]), "1", f"substrate strain {where}"
        )
        v["waves" + sfx] = _var(dims, out[w]["waves"], "1", f"waves over the width {where}")
        v["runtime" + sfx] = _var(
            ("growth_ratio",), rt[w], "s", f"run time, {count} points {where}"
        )
        v["dofs" + sfx] = _var(("growth_ratio",), dofs[w], "1", f"degrees of freedom {where}")
    ds = xr.Dataset(
        v,
        coords={
            "growth_ratio": ("growth_ratio", rg, {"units": "1", "long_name": "g_s/g_f"}),
            "point": (
                "point",
                np.arange(1, count + 1),
                {"units": "1", "long_name": "order on the path"},
            ),
        },
    )
    ds.attrs.update(
        mu_ratio=float(mu_ratio),
        nu=float(nu),
        depth_over_lcrw=float(depth_over_lcrw),
        title="Table 2: flat-path bifurcation points",
    )
    return ds


def fe_accuracy(
    mu_ratio=2.5,
    growth_ratio=2.065,
    L=67.4701,
    depth_over_L=7.5,
    nu=0.49,
    levels=(0, 1, 2, 3, 4),
    count=5,
) -> xr.Dataset:
    """FE eigenvalue error vs the exact finite-model reference against DOFs and run time, for
    the first ``count`` exact modes (each followed by its number of half-waves ``n``)."""
    import math as _m

    from wrinkle.analytic.critical import local_minimum
    from wrinkle.analytic.finite_depth import flat_path_spectrum
    from wrinkle.fe.eigen import locate
    from wrinkle.fe.model import BilayerModel

    D = depth_over_L * L
    ref = flat_path_spectrum(L, D, mu_ratio, growth_ratio, nu, count=count)
    wl = 2 * _m.pi / local_minimum(mu_ratio, growth_ratio, nu).kh
    err = np.zeros((len(levels), len(ref)))
    rt, dofs = [], []
    for i, lv in enumerate(levels):
        t = time.perf_counter()
        model = BilayerModel(mu_ratio, growth_ratio, L, D, wl, nu, lv)
        for j, (g_ref, n) in enumerate(ref):
            err[i, j] = locate(model, n, g_ref)[0] / g_ref - 1
        rt.append(time.perf_counter() - t)
        dofs.append(model.ndof)
    ds = xr.Dataset(
        {
            "rel_err": _var(
                ("level", "point"), err, "1", "(g_FE - g_exact)/g_exact (finite-model reference)"
            ),
            "runtime": _var(("level",), rt, "s", "run time for the first five points"),
            "dofs": _var(("level",), dofs, "1", "degrees of freedom"),
            "waves": _var(("point",), [n / 2 for _, n in ref], "1", "waves of the mode"),
        },
        coords={
            "level": ("level", list(levels), {"units": "1", "long_name": "mesh level"}),
            "point": (
                "point",
                np.arange(1, len(ref) + 1),
                {"units": "1", "long_name": "exact order"},
            ),
        },
    )
    lo = np.log(np.array(dofs, float))
    e = np.log(np.abs(err).max(axis=1))
    ds.attrs.update(
        rate_vs_dofs=float(-np.polyfit(lo[-3:], e[-3:], 1)[0]),
        nu=float(nu),
        mu_ratio=mu_ratio,
        growth_ratio=growth_ratio,
        L_over_hf=L,
        title="FE flat-path eigenvalues: error against DOFs and run time",
    )
    return ds


def _verdict_pair(args):
    from wrinkle.analytic import weakly_nonlinear as wn
    from wrinkle.path.verdict import fe_verdict

    m, nu, delta = args
    rc = wn.c1_boundary(m, nu)
    lo = fe_verdict(m, rc * (1 - delta), nu)
    hi = fe_verdict(m, rc * (1 + delta), nu)
    return rc, lo, hi


def fe_verdicts(mu_ratios, nu=0.49, delta=0.02, workers=2) -> xr.Dataset:
    """FE super/subcritical verdicts (L = 0.5 L_crw) at ``(1 -+ delta)`` times the analytic
    c1 = 0 growth ratio of each stiffness ratio (Fig 6 FE points)."""
    import os

    t0 = time.perf_counter()
    jobs = [(float(m), nu, delta) for m in mu_ratios]
    if workers > 1:
        os.environ["NUMBA_NUM_THREADS"] = "1"
        with _single_threaded_pool(workers) as ex:
            out = list(ex.map(_verdict_pair, jobs))
    else:
        out = [_verdict_pair(j) for j in jobs]
    mu = np.asarray(mu_ratios, float)

    def col(side, key):
        return [o[1 if side == "lo" else 2][key] for o in out]

    v = {
        "growth_ratio_c1": _var(
            ("mu_ratio",), [o[0] for o in out], "1", "analytic c1 = 0 growth ratio"
        )
    }
    for side, word in (("lo", "below"), ("hi", "above")):
        v[f"growth_ratio_{side}"] = _var(
            ("mu_ratio",),
            col(side, "growth_ratio"),
            "1",
            f"growth ratio {word} the analytic boundary",
        )
        v[f"c1_fe_{side}"] = _var(
            ("mu_ratio",),
            col(side, "c1_fe"),
            "1",
            f"FE slope dg/dA_s^2 of the bifurcated branch ({word})",
        )
        v[f"supercritical_{side}"] = _var(
            ("mu_ratio",),
            np.array(col(side, "supercritical"), int),
            "1",
            f"FE verdict {word}: 1 supercritical, 0 sub",
        )
        v[f"stable_{side}"] = _var(
            ("mu_ratio",),
            np.array(col(side, "branch_stable"), int),
            "1",
            f"bifurcated branch stable ({word})",
        )
    ds = xr.Dataset(
        v, coords={"mu_ratio": ("mu_ratio", mu, {"units": "1", "long_name": "mu_f/mu_s"})}
    )
    ds.attrs.update(
        nu=float(nu),
        delta=float(delta),
        width_over_lcrw=0.5,
        depth_over_lcrw=30.0,
        title="FE super/subcritical verdicts (Fig 6)",
        runtime_s=time.perf_counter() - t0,
    )
    return ds
