"""Figs 7, 8 and the 3-D phase diagram: observable patterns vs g_f from the explorations."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset, save_figure
from wrinkle.phase import PHASES
from wrinkle.plots import new_figure

COLORS = {
    "flat": "tab:blue",
    "sinusoidal": "tab:purple",
    "period doubling": "tab:green",
    "period quadrupling": "tab:olive",
    "anti-symmetric": "tab:orange",
    "crease": "tab:red",
    "jump": "0.8",
    "unresolved": "0.45",
}


def _edges(x, log):
    """Cell edges around the sorted sample points ``x`` (geometric midpoints if ``log``)."""
    x = np.asarray(x, float)
    if x.size == 1:
        return np.array([x[0] * 0.9, x[0] * 1.1]) if log else np.array([x[0] - 0.5, x[0] + 0.5])
    mid = np.sqrt(x[1:] * x[:-1]) if log else 0.5 * (x[1:] + x[:-1])
    first = x[0] ** 2 / mid[0] if log else 2 * x[0] - mid[0]
    last = x[-1] ** 2 / mid[-1] if log else 2 * x[-1] - mid[-1]
    return np.concatenate([[first], mid, [last]])


def phase_panel(ax, ds, sel, xvar, log, g_max):
    """Colour the phases of cases ``sel`` (indices) in the (x, g_f) plane."""
    x = ds[xvar].values[sel]
    order = np.argsort(x)
    sel, x = np.asarray(sel)[order], x[order]
    e = _edges(x, log)
    used = set()
    for k, i in enumerate(sel):
        for j in range(ds.sizes["interval"]):
            ph = str(ds.phase.values[i, j])
            if not ph:
                continue
            a, b = float(ds.g_from.values[i, j]), min(float(ds.g_to.values[i, j]), g_max)
            hatch = "//" if str(ds.source.values[i]) == "analytic" else None
            ax.fill_between(
                [e[k], e[k + 1]],
                a,
                b,
                color=COLORS.get(ph, "k"),
                alpha=0.75,
                lw=0,
                hatch=hatch,
                label=None if ph in used else ph,
            )
            used.add(ph)
        g = ds.bif_g_f.values[i]
        g = g[np.isfinite(g)]
        ax.plot(np.full(g.size, x[k]), g, "ko", mfc="w", ms=3.5)
    if log:
        ax.set_xscale("log")
    ax.set_xlim(e[0] if log else max(e[0], 0.0), e[-1])
    ax.set_ylim(0, g_max)
    ax.set_ylabel(r"$g_\mathrm{f}$")
    handles, labels = ax.get_legend_handles_labels()
    keep = sorted(
        range(len(labels)), key=lambda i: PHASES.index(labels[i]) if labels[i] in PHASES else 99
    )
    ax.legend(
        [handles[i] for i in keep],
        [labels[i] for i in keep],
        fontsize=6,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.14),
        ncol=4,
        frameon=False,
    )


def equilibrium_paths(ax, path_nc, title):
    """Amplitude vs g_f of every branch of one exploration; stable solid, unstable dashed,
    bifurcation points as hollow circles."""
    ds = open_dataset(path_nc)
    b, g, a, n = (
        ds.branch.values,
        ds.g_f.values,
        ds.amplitude.values,
        ds.negative_eigenvalues.values,
    )
    roles = ds.branch_role.values
    for bid in np.unique(b):
        s = b == bid
        role = str(roles[bid])
        col = {"flat": "tab:blue", "observable": "k", "crease-pathway": "tab:red"}.get(role, "0.6")
        gs, as_, st = g[s], a[s], n[s] == 0
        for mask, ls in ((st, "-"), (~st, "--")):
            y = np.where(mask, as_, np.nan)
            ax.plot(gs, y, ls, color=col, lw=1.0 if role != "probe" else 0.6)
    for k in range(ds.sizes["bifurcation"]):
        bg = float(ds.bif_g_f.values[k])
        sel = b == int(ds.bif_branch.values[k])
        i = np.argmin(np.abs(g[sel] - bg))
        ax.plot(bg, a[sel][i], "o", mfc="w", mec="k", ms=4)
        ax.annotate(
            str(ds.bif_label.values[k]),
            (bg, a[sel][i]),
            fontsize=7,
            xytext=(3, 3),
            textcoords="offset points",
        )
    ax.set_xlabel(r"$g_\mathrm{f}$")
    ax.set_ylabel(r"amplitude $/h_\mathrm{f}$")
    ax.set_title(title, fontsize=8)


def eigenmodes(ax, path_nc):
    ds = open_dataset(path_nc)
    x = ds.surface_X1.values / float(ds.attrs["length"])
    for k in range(ds.sizes["bifurcation"]):
        ax.plot(x, ds.bif_eigenmode.values[k] - 2.2 * k, "k-", lw=0.8)
        ax.text(
            1.01,
            -2.2 * k,
            f"{ds.bif_label.values[k]}: {ds.bif_mode.values[k]}",
            fontsize=7,
            va="center",
        )
    ax.set_yticks([])
    ax.set_xlabel(r"$X_1/L$")
    ax.set_title("critical eigenmodes (surface deflection)", fontsize=8)


def plot_fig7(phase_nc, stem, path_ncs, mode_nc=None):
    """(a) phase diagram over mu_f/mu_s, (b) equilibrium paths of ``path_ncs``, (c) the
    eigenmodes at the bifurcation points of ``mode_nc`` (the paper: mu_f/mu_s = 10)."""
    import matplotlib.pyplot as plt

    ds = open_dataset(phase_nc)
    n = max(1, len(path_ncs))
    fig = plt.figure(figsize=(2.6 * max(n, 3), 6.4), layout="constrained")
    top = ["a"] * (max(n, 3) - 1) + ["c"]
    mosaic = [top, [f"b{k}" for k in range(n)] + ["."] * (max(n, 3) - n)]
    ax = fig.subplot_mosaic(mosaic)
    sel = [i for i in range(ds.sizes["case"]) if np.isclose(float(ds.growth_ratio[i]), 1.0)]
    g_max = float(np.nanmax(ds.bif_g_f.values)) * 1.25
    phase_panel(ax["a"], ds, sel, "mu_ratio", True, g_max)
    ax["a"].set_xlabel(r"$\mu_\mathrm{f}/\mu_\mathrm{s}$")
    ax["a"].set_title(
        r"(a) uniform growth, $L = 4L_\mathrm{crw}$, depth $30L_\mathrm{crw}$", fontsize=8
    )
    for k, f in enumerate(path_ncs):
        mu = float(open_dataset(f).attrs["mu_ratio"])
        equilibrium_paths(ax[f"b{k}"], f, f"(b-{k + 1}) mu_f/mu_s = {mu:g}")
    if mode_nc is not None:
        eigenmodes(ax["c"], mode_nc)
        mu = float(open_dataset(mode_nc).attrs["mu_ratio"])
        ax["c"].set_title(f"(c) eigenmodes, mu_f/mu_s = {mu:g}", fontsize=8)
    else:
        ax["c"].set_axis_off()
    return save_figure(fig, stem)


def plot_fig8(phase_nc, stem):
    """Phase diagrams over r_g for each stiffness ratio with a stored Biot kink; the kink
    dashed (FE below it, analytic above it, hatched)."""
    ds = open_dataset(phase_nc)
    mu_ratios = [float(m) for m in ds.kink_mu_ratio.values]
    kinks = [float(k) for k in ds.kink_growth_ratio.values]
    fig, ax = new_figure(ncols=len(mu_ratios), width=4.0, height=3.4)
    for k, (mu, kink) in enumerate(zip(mu_ratios, kinks, strict=True)):
        a = ax[0, k]
        sel = [i for i in range(ds.sizes["case"]) if np.isclose(float(ds.mu_ratio[i]), mu)]
        g = np.concatenate([ds.g_to.values[sel].ravel(), ds.bif_g_f.values[sel].ravel()])
        fe = [i for i in sel if str(ds.source.values[i]) == "FE"]
        g_max = 1.25 * float(np.nanmax(ds.bif_g_f.values[fe])) if fe else float(np.nanmax(g))
        phase_panel(a, ds, sel, "growth_ratio", False, g_max)
        a.axvline(kink, color="k", ls="--", lw=0.8)
        a.text(kink, 0.02 * g_max, f" Biot kink {kink:.4g}", fontsize=7, rotation=90, va="bottom")
        a.set_xlabel(r"$r_\mathrm{g} = g_\mathrm{s}/g_\mathrm{f}$")
        a.set_title(f"({chr(ord('a') + k)}) mu_f/mu_s = {mu:g}", fontsize=8)
    return save_figure(fig, stem)


def plot_phase3d(phase_ncs, stem):
    """The (mu_f/mu_s, r_g, g_f) phase diagram as stacked slices: every computed parameter
    point (of all ``phase_ncs``) is a vertical bar coloured by the observed phase."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.0, 5.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    used = set()
    dsets = [open_dataset(f) for f in phase_ncs]
    g_max = 1.25 * max(float(np.nanmax(d.bif_g_f.values)) for d in dsets)
    for ds, i in ((d, i) for d in dsets for i in range(d.sizes["case"])):
        x, y = np.log10(float(ds.mu_ratio[i])), float(ds.growth_ratio[i])
        for j in range(ds.sizes["interval"]):
            ph = str(ds.phase.values[i, j])
            if not ph:
                continue
            a, b = float(ds.g_from.values[i, j]), min(float(ds.g_to.values[i, j]), g_max)
            if a >= b:
                continue
            ax.plot(
                [x, x],
                [y, y],
                [a, b],
                color=COLORS.get(ph, "k"),
                lw=4,
                label=None if ph in used else ph,
                solid_capstyle="butt",
            )
            used.add(ph)
    ax.set_xlabel(r"$\log_{10}\,\mu_\mathrm{f}/\mu_\mathrm{s}$")
    ax.set_ylabel(r"$r_\mathrm{g}$")
    ax.set_zlabel(r"$g_\mathrm{f}$")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_zlim(0, g_max)
    ax.view_init(elev=22, azim=-58)
    return save_figure(fig, stem)
