"""Path-following accuracy: pinpointed g_f of the observable points vs DOFs and run time."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, panel_letters, save


def plot(accuracy_nc, stem):
    ds = open_dataset(accuracy_nc)
    fig, ax = new_figure(ncols=2, height=3.0)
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
    # the reference itself has error 0, which a log axis cannot show: mark it at the bottom
    ref = (ds.level.values == ds.level.values.max()) & np.isclose(fac, fac.min())
    floor = np.nanmin(np.abs(ds.rel_err.values)[np.abs(ds.rel_err.values) > 0]) / 10
    for axis, x in ((a, ds.dofs.values[ref]), (b, ds.runtime.values[ref])):
        axis.loglog(x, np.full(x.shape, floor), "kv", ms=6, mfc="none")
    a.plot([], [], "kv", mfc="none", label="reference (error 0, drawn at the bottom)")
    e1 = np.abs(ds.rel_err_b1_exact.values)
    a.loglog(ds.dofs.values, e1, "k+", ms=6, label="B1 vs exact (Stroh)")
    a.set(
        xlabel="degrees of freedom",
        ylabel=r"$|g_\mathrm{f} - g_\mathrm{ref}|/g_\mathrm{ref}$",
        title=rf"$\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {ds.attrs['mu_ratio']:g}$, "
        rf"$L = {ds.attrs['width_over_lcrw']:g}\,L_\mathrm{{crw}}$; "
        f"reference: {ds.attrs['reference']}",
    )
    b.set(xlabel="exploration run time [s]", title="error vs cost")
    a.legend()
    panel_letters(ax)
    return save(fig, stem)
