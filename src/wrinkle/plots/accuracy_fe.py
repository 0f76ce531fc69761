"""FE flat-path eigenvalue error (vs the exact finite-model reference) against DOFs and time."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save


def plot(accuracy_nc, stem):
    ds = open_dataset(accuracy_nc)
    fig, ax = new_figure(ncols=2, height=3.0)
    a, b = ax[0]
    for j in range(ds.sizes["point"]):
        e = np.abs(ds.rel_err.values[:, j])
        a.loglog(ds.dofs, e, "o-", ms=3, label=f"{float(ds.waves[j]):g} waves")
        b.loglog(ds.runtime, e, "o-", ms=3)
    d = ds.dofs.values.astype(float)
    ref = np.abs(ds.rel_err.values).max(axis=1)[-1] * (d / d[-1]) ** -3.0
    a.loglog(d, ref, "k--", lw=0.7, label=r"DOFs$^{-3}$ ($h^6$)")
    for x in (a, b):
        x.axhline(2e-4, color="r", ls=":", lw=0.8)
    a.set(
        xlabel="degrees of freedom",
        ylabel=r"$(g_{FE} - g_{exact})/g_{exact}$",
        title=f"observed rate {ds.attrs['rate_vs_dofs']:.2f} (in DOFs)",
    )
    b.set(xlabel="run time, first five points [s]", title="error vs cost")
    a.legend()
    return save(fig, stem)
