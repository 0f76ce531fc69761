"""c1 error against resolution and run time."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save


def plot(accuracy_nc, stem):
    ds = open_dataset(accuracy_nc)
    fig, ax = new_figure(ncols=2, height=3.0)
    a, b = ax[0]
    n = ds.sizes["level"] - 1  # the finest level is the reference
    for j in range(ds.sizes["point"]):
        lab = (
            rf"$\mu_f/\mu_s$={float(ds.point_mu_ratio[j]):g}, "
            rf"$r_g$={float(ds.point_growth_ratio[j]):g}"
        )
        err = np.maximum(ds.c1_rel_err.values[:n, j], 1e-16)
        a.semilogy(ds.p.values[:n], err, "o-", ms=3, label=lab)
        b.loglog(ds.runtime.values[:n, j], err, "o-", ms=3, label=lab)
    for x in (a, b):
        x.axhline(1e-6, color="k", ls=":", lw=0.7)
    d = int(ds.attrs.get("default_level", 0))
    a.axvline(float(ds.p[d]), color="gray", ls="--", lw=0.7, label="default")
    a.set(
        xlabel="polynomial degree p in $X_2$", ylabel=r"rel. error of $c_1$", title="c1 convergence"
    )
    b.set(xlabel="run time of one c1 [s]", ylabel=r"rel. error of $c_1$", title="error vs cost")
    a.legend()
    return save(fig, stem)
