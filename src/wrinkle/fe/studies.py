"""Parameter studies of the FE stage (a width-minimisation point, Table 2 on two widths,
the FE accuracy study), returned as xarray Datasets with units and long names."""

from __future__ import annotations

import time

import numpy as np
import xarray as xr

from wrinkle.bilayer import Bilayer
from wrinkle.datasets import (
    variable,
)
from wrinkle.fe.element import DEFAULT_DEGREE
from wrinkle.fe.families import identity_attrs
from wrinkle.fe.mesh import DEFAULT_LEVEL
from wrinkle.prestate import nominal_strain


# --- FE stage --------------------------------------------------------------------------------
def fe_width_point(bilayer: Bilayer, level=None, degree=None) -> xr.Dataset:
    """One FE width-minimisation result (a Fig 3 triangle or Fig 4 square) on mesh
    ``level`` with elements of ``degree`` (None: the defaults)."""
    from wrinkle.fe.width import fe_width

    r = fe_width(
        bilayer, DEFAULT_LEVEL if level is None else level, degree=degree or DEFAULT_DEGREE
    )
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
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        nu=bilayer.nu,
        **{k: r[k] for k in ("discretisation", "element_degree")},
        **({"level": r["mesh_level"]} if r["mesh_level"] is not None else {}),
        dofs=int(r["dofs"]),
        evaluations=r["evaluations"],
        runtime_s=r["runtime_s"],
        title="FE width minimisation",
    )
    return ds


def _flat_path_points(bilayer: Bilayer, L, depth, count, level, degree=None):
    from wrinkle.fe.eigen import fe_eigen

    out = fe_eigen(bilayer, L, depth, count, level, degree=degree)
    m = out["modes"]
    return (
        [x["g_f"] for x in m],
        [x["g_ref"] for x in m],
        [x["waves"] for x in m],
        out["runtime_s"],
        out["dofs"],
    )


def table2(
    mu_ratio,
    growth_ratios,
    paper_widths,
    nu=0.49,
    level=None,
    count=5,
    depth_over_lcrw=30.0,
    degree=None,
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
        loc = local_minimum(Bilayer(mu_ratio, rg, nu))
        if loc is None:
            raise ValueError(f"table2: no local minimum at mu_ratio={mu_ratio}, r_g={rg}")
        l_crw.append(2 * np.pi / loc.kh)
        for w, L in (("ours", 4 * l_crw[-1]), ("paper", float(paper_widths[i]))):
            g, gr, wv, t, nd = _flat_path_points(
                Bilayer(mu_ratio, rg, nu), L, depth_over_lcrw * L / 4, count, level, degree
            )
            out[w]["g"][i], out[w]["gr"][i], out[w]["waves"][i] = g, gr, wv
            rt[w].append(t)
            dofs[w].append(nd)
    rg = np.asarray(growth_ratios, float)
    dims = ("growth_ratio", "point")
    v = {
        "L_crw_exact": variable(
            ("growth_ratio",), l_crw, "1", "critical wavelength L_crw/h_f (exact local minimum)"
        ),
        "L_over_hf": variable(
            ("growth_ratio",), 4 * np.array(l_crw), "1", "model width L/h_f = 4 L_crw (ours)"
        ),
        "L_over_hf_paper": variable(
            ("growth_ratio",), [float(x) for x in paper_widths], "1", "the paper's width L/h_f"
        ),
    }
    for w, sfx, where in (
        ("ours", "", "on L = 4 L_crw"),
        ("paper", "_paper_width", "on the paper's L"),
    ):
        g = out[w]["g"]
        v["g_f" + sfx] = variable(dims, g, "1", f"FE bifurcation growth g_f {where}")
        v["g_f_exact" + sfx] = variable(
            dims, out[w]["gr"], "1", f"exact finite-model g_f of the same mode {where}"
        )
        v["eps_f" + sfx] = variable(dims, nominal_strain(g), "1", f"film strain {where}")
        v["eps_s" + sfx] = variable(
            dims, nominal_strain(g * rg[:, None]), "1", f"substrate strain {where}"
        )
        v["waves" + sfx] = variable(dims, out[w]["waves"], "1", f"waves over the width {where}")
        v["runtime" + sfx] = variable(
            ("growth_ratio",), rt[w], "s", f"run time, {count} points {where}"
        )
        v["dofs" + sfx] = variable(("growth_ratio",), dofs[w], "1", f"degrees of freedom {where}")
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
        **identity_attrs(DEFAULT_LEVEL if level is None else level, degree or DEFAULT_DEGREE),
        title="Table 2: flat-path bifurcation points",
    )
    return ds


#: the bilayer of the FE accuracy study (Table 2's mu_f/mu_s = 2.5 at r_g = 2.065)
FE_ACCURACY_BILAYER = Bilayer(2.5, 2.065)


def fe_accuracy(
    bilayer: Bilayer = FE_ACCURACY_BILAYER,
    L=67.4701,
    depth_over_L=7.5,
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
    ref = flat_path_spectrum(L, D, bilayer, count=count)
    wl = 2 * _m.pi / local_minimum(bilayer).kh
    err = np.zeros((len(levels), len(ref)))
    rt, dofs = [], []
    for i, lv in enumerate(levels):
        t = time.perf_counter()
        model = BilayerModel(bilayer, L, D, wl, lv)
        for j, (g_ref, n) in enumerate(ref):
            err[i, j] = locate(model, n, g_ref)[0] / g_ref - 1
        rt.append(time.perf_counter() - t)
        dofs.append(model.ndof)
    ds = xr.Dataset(
        {
            "rel_err": variable(
                ("level", "point"), err, "1", "(g_FE - g_exact)/g_exact (finite-model reference)"
            ),
            "runtime": variable(("level",), rt, "s", "run time for the first five points"),
            "dofs": variable(("level",), dofs, "1", "degrees of freedom"),
            "waves": variable(("point",), [n / 2 for _, n in ref], "1", "waves of the mode"),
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
        nu=bilayer.nu,
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        L_over_hf=L,
        title="FE flat-path eigenvalues: error against DOFs and run time",
    )
    return ds
