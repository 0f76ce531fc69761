"""Bloch figure: (left) the stability boundary g_f(q) of the infinite bilayer's periodic
wrinkle over q/k in (0, 1/2], one curve per (mu_f/mu_s, r_g), with the Bloch numbers that the
paper's widths L = n L_crw (sliding ends) admit marked on it (q/k = m/(2n)); (right) B2's
refinement study: the error of each family member against the family's extrapolation, against
its run time."""

from __future__ import annotations

import json

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, save

WIDTHS = (4, 5, 6, 7)  # L / L_crw of the paper's models
MARKERS = {4: "s", 5: "^", 6: "D", 7: "v"}
FAMILY_STYLE = {"harmonics": "o-", "degree": "s--", "depth": "^:"}


def plot(bloch_ncs, stem):
    fig, ax = new_figure(ncols=2, height=3.4)
    a, b = ax[0, 0], ax[0, 1]
    for p in bloch_ncs:
        ds = open_dataset(p)
        info = json.loads(ds.attrs["bloch"])
        g_cr = info["g_f_cr"]
        label = (
            rf"$\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {info['mu_ratio']:g}$, "
            rf"$r_\mathrm{{g}} = {info['growth_ratio']:g}$"
        )
        colour = None
        if "q_over_k" in ds:
            qk = ds.q_over_k.values
            bg = ds.boundary_g_f.values / g_cr
            (line,) = a.plot(qk, bg, "-", label=label)
            colour = line.get_color()
            for n in WIDTHS:
                qn = np.arange(1, n + 1) / (2.0 * n)
                qn = qn[qn >= qk[0] - 1e-12]  # within the grid (no extrapolation)
                a.plot(qn, np.interp(qn, qk, bg), MARKERS[n], mfc="none", color=colour, ms=3.5)
        (dot,) = a.plot(0.5, info["period_doubling_g_f"] / g_cr, "o", color=colour, ms=5)
        colour = dot.get_color()
        b2 = info["period_doubling_g_f"]
        for j, fam in enumerate(ds.family.values):
            err = np.abs(ds.family_g_f.values[j] - ds.family_extrapolated.values[j]) / b2
            b.loglog(
                ds.family_runtime.values[j],
                np.maximum(err, 1e-12),
                FAMILY_STYLE.get(str(fam), "x-"),
                color=colour,
                ms=3.5,
                label=f"{fam}" if p == bloch_ncs[0] else None,
            )
    for n in WIDTHS:
        a.plot([], [], MARKERS[n], mfc="none", color="k", label=rf"$L = {n} L_\mathrm{{crw}}$")
    a.plot([], [], "ko", label="B2 ($q/k = 1/2$)")
    a.set(
        xlabel=r"Bloch number $q/k$",
        ylabel=r"$g_\mathrm{f} / g_\mathrm{f}^\mathrm{cr}$ at loss of stability",
        xlim=(0, 0.5),
    )
    a.set_yscale("log")
    a.set_title(r"first loss of stability against $e^{iqX_1}$")
    fig.legend(*a.get_legend_handles_labels(), loc="outside lower left", ncol=2)
    b.axhline(1e-4, color="0.5", lw=0.8, label="the $10^{-4}$ target")
    b.set(
        xlabel="run time of the member (s)",
        ylabel=r"$|g_\mathrm{f}^\mathrm{B2} - $ extrapolated$| / g_\mathrm{f}^\mathrm{B2}$",
    )
    b.set_title("B2: refinement families")
    b.legend(loc="upper right")
    return save(fig, stem)
