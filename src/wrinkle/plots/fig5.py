"""Fig 5: g_f vs kh_f for mu_f/mu_s = 2.5 and several r_g (local minima marked)."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure


def plot(curve_ncs, stem):
    fig, ax = new_figure(width=4.6, height=3.4)
    a = ax[0, 0]
    for p in curve_ncs:
        ds = open_dataset(p)
        (line,) = a.plot(ds.kh, ds.g_f, label=rf"$g_s/g_f = {ds.attrs['growth_ratio']:g}$")
        if np.isfinite(float(ds.g_f_local)):
            a.plot(float(ds.kh_local), float(ds.g_f_local), "o", color=line.get_color(), ms=4)
        a.plot(0.0, float(ds.g_f_biot), "s", color=line.get_color(), ms=4, clip_on=False)
    a.set(xlabel=r"$kh_f$", ylabel=r"$g_f$", xlim=(0, None))
    a.set_title(
        rf"$\mu_f/\mu_s = {ds.attrs['mu_ratio']:g}$ (circle: local min, square: Biot)", fontsize=8
    )
    a.legend(fontsize=7)
    return save_figure(fig, stem)
