"""Fig 5: g_f vs kh_f for mu_f/mu_s = 2.5 and several r_g (local minima marked)."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save, style


def plot(curve_ncs, stem):
    fig, ax = new_figure(width=style.COLUMN, height=2.8)
    a = ax[0, 0]
    for p in curve_ncs:
        ds = open_dataset(p)
        (line,) = a.plot(ds.kh, ds.g_f, label=rf"$r_\mathrm{{g}} = {ds.attrs['growth_ratio']:g}$")
        if np.isfinite(float(ds.g_f_local)):
            a.plot(float(ds.kh_local), float(ds.g_f_local), "o", color=line.get_color())
        a.plot(0.0, float(ds.g_f_biot), "s", color=line.get_color(), clip_on=False)
    a.plot([], [], "ko", label="local minimum")
    a.plot([], [], "ks", label=r"Biot mode ($kh_\mathrm{f} \to 0$)")
    a.set(xlabel=r"$kh_\mathrm{f}$", ylabel=r"$g_\mathrm{f}$", xlim=(0, None))
    a.set_title(rf"$\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {ds.attrs['mu_ratio']:g}$")
    a.legend()
    return save(fig, stem)
