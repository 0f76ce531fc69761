"""Error against run time of the analytic stage (asymptotics vs exact; solver settings)."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save


def plot(accuracy_nc, stem):
    ds = open_dataset(accuracy_nc)
    fig, ax = new_figure(ncols=3, height=3.0)
    a, b, c = ax[0]
    r = ds.r_m.values
    for name, st, lab in (
        ("err_eps_first", "b^-", r"$\varepsilon$ first"),
        ("err_eps_higher", "ro-", r"$\varepsilon$ higher"),
        ("err_kh_first", "b^:", r"$kh$ first"),
        ("err_kh_higher", "ro:", r"$kh$ higher"),
    ):
        order = ds.attrs.get(f"order_{name}", np.nan)
        a.loglog(r, ds[name], st, ms=3, mfc="none", label=f"{lab} (slope {order:.2f})")
    a.loglog(r, 0.3 * r**2, "k--", lw=0.7, label=r"$r_m^2$")
    a.loglog(r, 0.05 * r, "k:", lw=0.7, label=r"$r_m$")
    a.set(xlabel=r"$r_m = \mu_s/\mu_f$", ylabel="abs. error vs exact", title="asymptotic vs exact")
    a.legend()
    b.loglog(ds.runtime_first, ds.err_eps_first, "b^", mfc="none", label="first order")
    b.loglog(ds.runtime_higher, ds.err_eps_higher, "ro", mfc="none", label="higher order")
    b.axvline(float(np.median(ds.runtime_exact)), color="k", ls="--", label="exact solver (median)")
    b.set(
        xlabel="run time per point [s]",
        ylabel=r"error in $\varepsilon_{cr}$",
        title="error vs cost",
    )
    b.legend()
    for j in range(ds.sizes["point"]):
        err = np.maximum(ds.solver_rel_err_g.values[:, j], 1e-17)
        c.loglog(
            ds.solver_runtime.values[:, j],
            err,
            "o-",
            ms=3,
            label=(
                rf"$\mu_f/\mu_s$={float(ds.point_mu_ratio[j]):g}, "
                rf"$r_g$={float(ds.point_growth_ratio[j]):g}"
            ),
        )
    c.axhline(1e-10, color="k", ls=":", lw=0.7)
    c.set(xlabel="run time [s]", ylabel=r"rel. error of $g_{f,cr}$", title="exact solver: settings")
    c.legend()
    return save(fig, stem)
