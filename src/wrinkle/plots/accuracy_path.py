"""Path-following accuracy: pinpointed g_f of the observable points vs DOFs and run time."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure


def plot(accuracy_nc, stem):
    ds = open_dataset(accuracy_nc)
    fig, ax = new_figure(ncols=2, width=3.8, height=3.0)
    a, b = ax[0]
    fac = ds.ds_factor.values
    for f in np.unique(fac):
        s = fac == f
        for j in range(ds.sizes["point"]):
            e = np.abs(ds.rel_err.values[s, j])
            ok = e > 0
            mk = "os^v"[j % 4]
            a.loglog(ds.dofs.values[s][ok], e[ok], mk + "-", ms=3, label=f"B{j + 1}, ds x{f:g}")
            b.loglog(ds.runtime.values[s][ok], e[ok], mk + "-", ms=3)
    e1 = np.abs(ds.rel_err_b1_exact.values)
    a.loglog(ds.dofs.values, e1, "k+", ms=6, label="B1 vs exact (Stroh)")
    a.set(
        xlabel="degrees of freedom",
        ylabel=r"$|g_\mathrm{f} - g_\mathrm{ref}|/g_\mathrm{ref}$",
        title=f"mu_f/mu_s = {ds.attrs['mu_ratio']:g}, L = {ds.attrs['width_over_lcrw']:g} "
        f"L_crw; ref: {ds.attrs['reference']}",
    )
    a.title.set_fontsize(7)
    b.set(xlabel="exploration run time [s]", title="error vs cost")
    a.legend(fontsize=6)
    return save_figure(fig, stem)
