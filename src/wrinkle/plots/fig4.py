"""Fig 4: eps_f^cr, eps_s^cr and 1/Lbar vs r_g for several mu_f/mu_s (exact), with the FE
width minimisations and the Biot threshold."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import panel_letters, save, style

QUANTITIES = (
    ("eps_f_cr", r"$\varepsilon_\mathrm{f}^\mathrm{cr}$"),
    ("eps_s_cr", r"$\varepsilon_\mathrm{s}^\mathrm{cr}$"),
    ("inv_Lbar", r"$1/\bar L_\mathrm{cr}$"),
)


def plot(growth_ncs, stem, fe_ncs=()):
    dss = [open_dataset(p) for p in growth_ncs]
    fes = [open_dataset(p) for p in fe_ncs]
    fig = plt.figure(figsize=(style.PAGE, 2.0 * len(dss) + 0.4), layout="constrained")
    rows = fig.subfigures(len(dss), 1, squeeze=False)[:, 0]
    ax = np.array([sub.subplots(1, 3) for sub in rows])
    for sub, row, ds in zip(rows, ax, dss, strict=True):
        r = ds.growth_ratio
        thr = float(ds.biot_threshold)
        pts = [f for f in fes if f.attrs["mu_ratio"] == ds.attrs["mu_ratio"]]
        for a, (name, lab) in zip(row, QUANTITIES, strict=True):
            a.plot(r, ds[name], "k.-", ms=3, label="exact (Stroh)")
            if pts:
                rg = [f.attrs["growth_ratio"] for f in pts]
                if name == "inv_Lbar":
                    ref = float(ds.L_crw_over_hf_rg0)
                    val = [ref / float(f.L_crw_over_hf) for f in pts]
                else:
                    val = [float(f[name]) for f in pts]
                a.plot(rg, val, "s", color=style.BLUE, mfc="none", label="FE (width minimisation)")
            if thr == thr:
                a.axvline(thr, color=style.PHASE_COLOURS["crease"], ls=":", label="Biot threshold")
            a.set(xlabel=r"$r_\mathrm{g} = g_\mathrm{s}/g_\mathrm{f}$", ylabel=lab)
        sub.suptitle(
            rf"$\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {ds.attrs['mu_ratio']:g}$, "
            rf"Biot threshold $r_\mathrm{{g}} = {thr:.4g}$",
            fontsize=8,
        )
    handles, labels = ax[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3)
    panel_letters(ax)
    return save(fig, stem)
