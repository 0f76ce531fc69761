"""Bloch figure: the stability boundary g_f(q) of the infinite bilayer's periodic wrinkle over
q/k in (0, 1/2], one curve per (mu_f/mu_s, r_g), with the Bloch numbers that the paper's widths
L = n L_crw (sliding ends) admit marked on it (q/k = m/(2n))."""

from __future__ import annotations

import json

import numpy as np

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure

WIDTHS = (4, 5, 6, 7)  # L / L_crw of the paper's models
MARKERS = {4: "s", 5: "^", 6: "D", 7: "v"}


def plot(bloch_ncs, stem):
    fig, ax = new_figure(width=5.2, height=3.8)
    a = ax[0, 0]
    for p in bloch_ncs:
        ds = open_dataset(p)
        info = json.loads(ds.attrs["bloch"])
        g_cr = info["g_f_cr"]
        qk = ds.q_over_k.values
        bg = ds.boundary_g_f.values / g_cr
        label = rf"$\mu_f/\mu_s = {info['mu_ratio']:g}$, $r_g = {info['growth_ratio']:g}$"
        (line,) = a.plot(qk, bg, "-", label=label)
        a.plot(0.5, info["period_doubling_g_f"] / g_cr, "o", color=line.get_color(), ms=5)
        for n in WIDTHS:
            qn = np.arange(1, n + 1) / (2.0 * n)
            a.plot(qn, np.interp(qn, qk, bg), MARKERS[n], mfc="none", color=line.get_color(), ms=4)
    for n in WIDTHS:
        a.plot([], [], MARKERS[n], mfc="none", color="k", ms=4, label=rf"$L = {n} L_{{crw}}$")
    a.set(
        xlabel=r"Bloch number $q/k$", ylabel=r"$g_f / g_{f,cr}$ at loss of stability", xlim=(0, 0.5)
    )
    a.set_title(
        "infinite bilayer: first loss of stability of the wrinkle against "
        r"$e^{iqX_1}$ (filled: B2)",
        fontsize=8,
    )
    a.legend(fontsize=6, ncol=2)
    return save_figure(fig, stem)
