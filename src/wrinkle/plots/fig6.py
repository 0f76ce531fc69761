"""Fig 6 (analytic): the c1 = 0 curve (solid) and the Biot threshold (dashed)."""

from __future__ import annotations

import matplotlib.ticker
import numpy as np

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure


def plot(boundary_nc, stem, fe_nc=None):
    ds = open_dataset(boundary_nc)
    fig, ax = new_figure(width=4.8, height=3.6)
    a = ax[0, 0]
    m = ds.mu_ratio.values
    rc, rb = ds.growth_ratio_c1.values, ds.growth_ratio_biot.values
    a.plot(m, rc, "k-", label=r"$c_1 = 0$ (sinusoidal mode, local minimum)")
    a.plot(m, rb, "k--", label="Biot threshold")
    top = np.nanmax(np.concatenate([rc, rb])) * 1.1
    low = np.fmin(rc, rb)
    a.fill_between(m, 0, low, color="tab:green", alpha=0.18, lw=0, label="stable wrinkling")
    a.fill_between(
        m,
        rc,
        rb,
        where=rc < rb,
        color="tab:orange",
        alpha=0.45,
        lw=0,
        label="unstable (subcritical) wrinkling",
    )
    a.fill_between(m, rb, top, color="tab:red", alpha=0.12, lw=0, label="Biot mode critical")
    if "transition_mu_ratio" in ds:
        tm, tr = float(ds.transition_mu_ratio), float(ds.transition_growth_ratio)
        a.plot(
            tm,
            tr,
            "ko",
            mfc="w",
            ms=5,
            label=rf"curves meet: $\mu_f/\mu_s$ = {tm:.3f} (paper: 6.31)",
        )
    a.set(
        xscale="log",
        xlabel=r"$\mu_f/\mu_s$",
        ylabel=r"$g_s/g_f$",
        ylim=(0, top),
        xlim=(m.min(), m.max()),
    )
    if fe_nc:
        fe = open_dataset(fe_nc)
        for side in ("lo", "hi"):
            sup = fe[f"supercritical_{side}"].values.astype(bool)
            r = fe[f"growth_ratio_{side}"].values
            mm = fe.mu_ratio.values
            a.plot(mm[sup], r[sup], "bs", ms=4, label="FE: supercritical" if side == "lo" else None)
            a.plot(
                mm[~sup],
                r[~sup],
                "rs",
                mfc="none",
                ms=4,
                label="FE: subcritical" if side == "hi" else None,
            )
    ticks = [t for t in (1.5, 2, 3, 5, 10, 20, 50, 100) if m.min() <= t <= m.max()]
    a.set_xticks(ticks, [f"{t:g}" for t in ticks])
    a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    a.set_title(rf"super/subcritical boundary, $\nu = {ds.attrs['nu']}$", fontsize=9)
    a.legend(fontsize=7, loc="upper left")
    return save_figure(fig, stem)
