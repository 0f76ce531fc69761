"""Fig 4: eps_f^cr, eps_s^cr and 1/Lbar vs r_g for several mu_f/mu_s (exact)."""

from __future__ import annotations

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure, panel_letters


def plot(growth_ncs, stem, fe_ncs=()):
    dss = [open_dataset(p) for p in growth_ncs]
    fes = [open_dataset(p) for p in fe_ncs]
    fig, ax = new_figure(ncols=3, nrows=len(dss), width=3.0, height=2.4)
    for row, ds in zip(ax, dss, strict=True):
        r = ds.growth_ratio
        thr = float(ds.biot_threshold)
        for a, name, lab in zip(
            row,
            ("eps_f_cr", "eps_s_cr", "inv_Lbar"),
            (r"$\varepsilon_f^{cr}$", r"$\varepsilon_s^{cr}$", r"$1/\bar L_{cr}$"),
            strict=True,
        ):
            a.plot(r, ds[name], "k.-", ms=3, label="exact (Stroh)")
            pts = [f for f in fes if f.attrs["mu_ratio"] == ds.attrs["mu_ratio"]]
            if pts:
                rg = [f.attrs["growth_ratio"] for f in pts]
                if name == "inv_Lbar":
                    ref = float(ds.L_crw_over_hf_rg0)
                    val = [ref / float(f.L_crw_over_hf) for f in pts]
                else:
                    val = [float(f[name]) for f in pts]
                a.plot(rg, val, "gs", mfc="none", ms=4, label="FE (width minimisation)")
            if thr == thr:
                a.axvline(thr, color="r", ls=":", lw=0.8, label="Biot threshold")
            a.set(xlabel=r"$g_s/g_f$", ylabel=lab)
        row[0].set_title(
            rf"$\mu_f/\mu_s = {ds.attrs['mu_ratio']:g}$, Biot at $r_g$ = {thr:.4g}",
            fontsize=8,
            loc="left",
        )
    ax[0, 0].legend(fontsize=6, loc="best")
    panel_letters(ax)
    return save_figure(fig, stem)
