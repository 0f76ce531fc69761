"""Fig 6 (analytic): the c1 = 0 curve (solid) and the Biot threshold (dashed)."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save, style


def plot(boundary_nc, stem, fe_nc=None):
    ds = open_dataset(boundary_nc)
    fig, ax = new_figure(width=style.COLUMN, height=4.3)
    a = ax[0, 0]
    m = ds.mu_ratio.values
    rc, rb = ds.growth_ratio_c1.values, ds.growth_ratio_biot.values
    a.plot(m, rc, "k-", label=r"$c_1 = 0$ (sinusoidal mode, local minimum)")
    a.plot(m, rb, "k--", label="Biot threshold")
    top = np.nanmax(np.concatenate([rc, rb])) * 1.1
    low = np.fmin(rc, rb)
    a.fill_between(
        m,
        0,
        low,
        color=style.PHASE_COLOURS["sinusoidal"],
        alpha=0.2,
        lw=0,
        label="stable wrinkling",
    )
    a.fill_between(
        m,
        rc,
        rb,
        where=rc < rb,
        color=style.PHASE_COLOURS["jump"],
        alpha=1.0,
        lw=0,
        label="subcritical wrinkling (a jump)",
    )
    a.fill_between(
        m,
        rb,
        top,
        color=style.PHASE_COLOURS["crease"],
        alpha=0.15,
        lw=0,
        label="Biot mode critical",
    )
    if "transition_mu_ratio" in ds:
        tm, tr = float(ds.transition_mu_ratio), float(ds.transition_growth_ratio)
        a.plot(
            tm,
            tr,
            "ko",
            mfc="w",
            ms=5,
            label=rf"curves meet: $\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {tm:.3f}$",
        )
    a.set(
        xscale="log",
        xlabel=r"$\mu_\mathrm{f}/\mu_\mathrm{s}$",
        ylabel=r"$r_\mathrm{g} = g_\mathrm{s}/g_\mathrm{f}$",
        ylim=(0, top),
        xlim=(m.min(), m.max()),
    )
    if fe_nc:
        fe = open_dataset(fe_nc)
        for side in ("lo", "hi"):
            sup = fe[f"supercritical_{side}"].values.astype(bool)
            r = fe[f"growth_ratio_{side}"].values
            mm = fe.mu_ratio.values
            a.plot(
                mm[sup],
                r[sup],
                "s",
                color=style.BLUE,
                label="FE: supercritical" if side == "lo" else None,
            )
            a.plot(
                mm[~sup],
                r[~sup],
                "s",
                color=style.BLACK,
                mfc="none",
                label="FE: subcritical" if side == "hi" else None,
            )
    a.set_title(rf"super/subcritical boundary, $\nu = {ds.attrs['nu']}$")
    fig.legend(loc="outside lower center", ncol=1)
    return save(fig, stem)
