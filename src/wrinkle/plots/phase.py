"""Figs 7, 8 and the 3-D phase diagram: observable patterns vs g_f from the explorations."""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from wrinkle.io import open_dataset
from wrinkle.phase import PHASES
from wrinkle.plots import label_points, new_figure, save, style

MU = r"$\mu_\mathrm{f}/\mu_\mathrm{s}"
ANALYTIC_HATCH = "///"
#: the colour of a branch of an exploration by its role (its phase where it has one)
ROLE_COLOURS = {
    "flat": style.PHASE_COLOURS["flat"],
    "observable": style.BLACK,
    "crease-pathway": style.PHASE_COLOURS["crease"],
}
OTHER_BRANCH = "0.6"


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
    """Colour the phases of cases ``sel`` (indices) in the (x, g_f) plane; returns the phases
    drawn and whether an analytic (hatched) case is among them."""
    x = ds[xvar].values[sel]
    order = np.argsort(x)
    sel, x = np.asarray(sel)[order], x[order]
    e = _edges(x, log)
    used, analytic = set(), False
    for k, i in enumerate(sel):
        hatch = ANALYTIC_HATCH if str(ds.source.values[i]) == "analytic" else None
        analytic |= hatch is not None
        for j in range(ds.sizes["interval"]):
            ph = str(ds.phase.values[i, j])
            if not ph:
                continue
            a, b = float(ds.g_from.values[i, j]), min(float(ds.g_to.values[i, j]), g_max)
            colour = style.phase_colour(ph)
            ax.fill_between(
                [e[k], e[k + 1]],
                a,
                b,
                facecolor=colour,
                edgecolor="0.2" if hatch else colour,  # the hatch's colour
                lw=0,
                hatch=hatch,
            )
            used.add(ph)
        _points(ax, ds, i, x[k])
    if log:
        ax.set_xscale("log")
    ax.set_xlim(e[0] if log else max(e[0], 0.0), e[-1])
    ax.set_ylim(0, g_max)
    ax.set_ylabel(r"$g_\mathrm{f}$")
    ax.grid(False)
    return used, analytic


#: the colour of a bifurcation point whose bar exceeds the target or whose branch the
#: exploration's two members do not decide alike (an uncertain end of its phases)
UNCERTAIN = "tab:red"


def uncertain(ds, i):
    """Per observable point of case ``i``: its bar exceeds the target (``bar_target``) or is
    missing, or the two members' verdict on its branch is ``unresolved`` (all False for a case
    without bars)."""
    if "bif_error_bar" not in ds or not bool(ds.has_bars.values[i]):
        return np.zeros(ds.sizes["point"], dtype=bool)
    bar, verdict = ds.bif_error_bar.values[i], ds.bif_verdict.values[i]
    target = float(ds.attrs.get("bar_target", 1e-3))
    return ~(bar <= target) | (verdict == "unresolved")


def _points(ax, ds, i, x):
    """Case ``i``'s observable bifurcation points at abscissa ``x``: open circles with their
    error bars (``bif_error_bar``), the uncertain ones (:func:`uncertain`) filled red."""
    g = ds.bif_g_f.values[i]
    ok = np.isfinite(g)
    if "bif_error_bar" in ds:
        e = ds.bif_error_bar.values[i] * g
        has = ok & np.isfinite(e)
        ax.errorbar(
            np.full(has.sum(), x), g[has], yerr=e[has], fmt="none", ecolor="k", lw=0.6, capsize=1.5
        )
    bad = uncertain(ds, i) & ok
    ax.plot(np.full((ok & ~bad).sum(), x), g[ok & ~bad], "ko", mfc="w", ms=3)
    ax.plot(np.full(bad.sum(), x), g[bad], "o", color=UNCERTAIN, mec="k", mew=0.5, ms=3.5)


def phase_legend(fig, used, analytic, ncol=5, loc="outside lower center", target=None):
    """One legend of the phases ``used`` (in the order of :data:`wrinkle.phase.PHASES`), the
    bifurcation points (with ``target``, the bar target: those within it and the uncertain
    ones, :func:`uncertain`) and, where drawn, the analytic cases' hatching."""
    handles = [Patch(color=style.phase_colour(p), label=p) for p in PHASES if p in used]
    within = "bifurcation point" if target is None else f"bifurcation point, bar <= {target:g}"
    handles += [Line2D([], [], ls="", marker="o", color="k", mfc="w", ms=3, label=within)]
    if target is not None:
        handles.append(
            Line2D(
                [],
                [],
                ls="",
                marker="o",
                color=UNCERTAIN,
                mec="k",
                mew=0.5,
                ms=3.5,
                label=f"uncertain: bar > {target:g} or the two members differ",
            )
        )
    if analytic:
        handles.append(
            Patch(
                facecolor="w",
                edgecolor="k",
                hatch=ANALYTIC_HATCH,
                lw=0.5,
                label="analytic (above the Biot threshold)",
            )
        )
    return fig.legend(handles=handles, loc=loc, ncol=ncol)


def branch_legend(fig, roles, loc="outside lower center"):
    """The legend of :func:`equilibrium_paths`: the colour of each branch role drawn (of
    ``roles``), stable solid, unstable dashed, the bifurcation points."""
    names = {
        "flat": "flat state",
        "observable": "observable path",
        "crease-pathway": "crease pathway",
    }
    handles = [Line2D([], [], color=ROLE_COLOURS[r], label=names[r]) for r in names if r in roles]
    if roles - set(names):
        handles.append(Line2D([], [], color=OTHER_BRANCH, label="other branches"))
    handles += [
        Line2D([], [], color="k", ls="-", label="stable"),
        Line2D([], [], color="k", ls="--", label="unstable"),
        Line2D([], [], ls="", marker="o", color="k", mfc="w", ms=4, label="bifurcation point"),
    ]
    return fig.legend(handles=handles, loc=loc, ncol=4)


def equilibrium_paths(ax, path_nc, title):
    """Amplitude vs g_f of every branch of one exploration; stable solid, unstable dashed,
    bifurcation points as hollow circles. Returns the branch roles drawn."""
    ds = open_dataset(path_nc)
    b, g, a, n = (
        ds.branch.values,
        ds.g_f.values,
        ds.amplitude.values,
        ds.negative_eigenvalues.values,
    )
    roles = ds.branch_role.values
    drawn = set()
    for bid in np.unique(b):
        s = b == bid
        role = str(roles[bid])
        drawn.add(role)
        col = ROLE_COLOURS.get(role, OTHER_BRANCH)
        gs, as_, st = g[s], a[s], n[s] == 0
        for mask, ls in ((st, "-"), (~st, "--")):
            y = np.where(mask, as_, np.nan)
            ax.plot(gs, y, ls, color=col, lw=1.0 if role != "probe" else 0.6)
    labels = []
    for k in range(ds.sizes["bifurcation"]):
        bg = float(ds.bif_g_f.values[k])
        sel = b == int(ds.bif_branch.values[k])
        i = np.argmin(np.abs(g[sel] - bg))
        ax.plot(bg, a[sel][i], "o", mfc="w", mec="k", ms=4)
        labels.append((bg, a[sel][i], str(ds.bif_label.values[k])))
    label_points(ax, labels)
    ax.set_xlabel(r"$g_\mathrm{f}$")
    ax.set_ylabel(r"amplitude $/h_\mathrm{f}$")
    ax.set_title(title)
    return drawn


def eigenmodes(ax, path_nc):
    ds = open_dataset(path_nc)
    x = ds.surface_X1.values / float(ds.attrs["length"])
    for k in range(ds.sizes["bifurcation"]):
        ax.plot(x, ds.bif_eigenmode.values[k] - 2.6 * k, "k-", lw=0.8)
        ax.text(
            0.0,
            1.15 - 2.6 * k,
            f"{ds.bif_label.values[k]}: {ds.bif_mode.values[k]}",
            fontsize=7,
            va="bottom",
        )
    ax.set_ylim(-2.6 * (ds.sizes["bifurcation"] - 1) - 1.2, 1.9)
    ax.set_yticks([])
    ax.grid(False)
    ax.set_xlabel(r"$X_1/L$")


def plot_fig7(phase_nc, stem, path_ncs, mode_nc=None):
    """(a) phase diagram over mu_f/mu_s, (b) equilibrium paths of ``path_ncs``, (c) the
    eigenmodes at the bifurcation points of ``mode_nc`` (the paper: mu_f/mu_s = 10)."""
    import matplotlib.pyplot as plt

    ds = open_dataset(phase_nc)
    n = max(1, len(path_ncs))
    fig = plt.figure(figsize=(style.PAGE, 6.6), layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=(1.15, 1.0))
    ax = top.subplot_mosaic([["a", "a", "c"]])
    sel = [i for i in range(ds.sizes["case"]) if np.isclose(float(ds.growth_ratio[i]), 1.0)]
    g_max = float(np.nanmax(ds.bif_g_f.values)) * 1.25
    used, analytic = phase_panel(ax["a"], ds, sel, "mu_ratio", True, g_max)
    ax["a"].set_xlabel(MU + "$")
    ax["a"].set_title(
        r"(a) uniform growth, $L = 4L_\mathrm{crw}$, depth $30L_\mathrm{crw}$", loc="left"
    )
    phase_legend(top, used, analytic, ncol=4, target=_target(ds))
    if mode_nc is not None:
        eigenmodes(ax["c"], mode_nc)
        mu = float(open_dataset(mode_nc).attrs["mu_ratio"])
        ax["c"].set_title(rf"(c) eigenmodes, {MU} = {mu:g}$", loc="left")
    else:
        ax["c"].set_axis_off()
    paths = bottom.subplots(1, n, squeeze=False)[0]
    roles = set()
    for k, f in enumerate(path_ncs):
        mu = float(open_dataset(f).attrs["mu_ratio"])
        roles |= equilibrium_paths(paths[k], f, rf"(b-{k + 1}) {MU} = {mu:g}$")
    branch_legend(bottom, roles)
    return save(fig, stem)


def plot_fig8(phase_nc, stem):
    """Phase diagrams over r_g for each stiffness ratio with a stored Biot kink; the kink
    dashed (FE below it, analytic above it, hatched)."""
    ds = open_dataset(phase_nc)
    mu_ratios = [float(m) for m in ds.kink_mu_ratio.values]
    kinks = [float(k) for k in ds.kink_growth_ratio.values]
    fig, ax = new_figure(ncols=len(mu_ratios), height=3.3)
    used, analytic = set(), False
    for k, (mu, kink) in enumerate(zip(mu_ratios, kinks, strict=True)):
        a = ax[0, k]
        sel = [i for i in range(ds.sizes["case"]) if np.isclose(float(ds.mu_ratio[i]), mu)]
        g = np.concatenate([ds.g_to.values[sel].ravel(), ds.bif_g_f.values[sel].ravel()])
        fe = [i for i in sel if str(ds.source.values[i]) == "FE"]
        g_max = 1.25 * float(np.nanmax(ds.bif_g_f.values[fe])) if fe else float(np.nanmax(g))
        u, an = phase_panel(a, ds, sel, "growth_ratio", False, g_max)
        used, analytic = used | u, analytic or an
        a.axvline(kink, color="k", ls="--", lw=0.8)
        a.annotate(
            f"Biot kink\n{kink:.4g}",
            (kink, 0.04 * g_max),
            xytext=(-4, 0),
            textcoords="offset points",
            ha="right",
            va="bottom",
            fontsize=6.5,
            bbox={"boxstyle": "square,pad=0.15", "fc": "w", "ec": "none", "alpha": 0.85},
        )
        a.set_xlabel(r"$r_\mathrm{g} = g_\mathrm{s}/g_\mathrm{f}$")
        a.set_title(f"({chr(ord('a') + k)}) {MU} = {mu:g}$", loc="left")
    phase_legend(fig, used, analytic, ncol=3, target=_target(ds))
    return save(fig, stem)


def _target(ds):
    """The bar target of a phase dataset whose cases carry bars, else None."""
    if "has_bars" not in ds or not bool(ds.has_bars.values.any()):
        return None
    return float(ds.attrs.get("bar_target", 1e-3))


def grid_of(ds):
    """``(mu_ratios, growth_ratios, case)`` where the FE cases of a phase dataset fill the full
    product of at least 2 stiffness ratios and 2 growth ratios (``case[i, j]`` the case at
    ``mu_ratios[i]``, ``growth_ratios[j]``), else None."""
    fe = [i for i in range(ds.sizes["case"]) if str(ds.source.values[i]) == "FE"]
    at = {(float(ds.mu_ratio[i]), float(ds.growth_ratio[i])): i for i in fe}
    mus, rgs = sorted({m for m, _ in at}), sorted({r for _, r in at})
    if len(mus) < 2 or len(rgs) < 2 or len(at) != len(mus) * len(rgs):
        return None
    return np.array(mus), np.array(rgs), np.array([[at[m, r] for r in rgs] for m in mus])


def boundary_surfaces(ds, case):
    """The phase boundaries over a grid (:func:`grid_of`): for each ``k``, the growth ``g_f``
    at which the observable path leaves its ``k``-th phase (``nan`` where it ends earlier: the
    last interval of a case runs to the top of the diagram, not to a boundary) and the phase
    entered there; ``[(g[i, j], phase[i, j])]`` for every ``k`` with at least one boundary."""
    g_to, phase = ds.g_to.values, ds.phase.values
    surfaces = []
    for k in range(ds.sizes["interval"] - 1):
        g = np.full(case.shape, np.nan)
        entered = np.full(case.shape, "", dtype=object)
        for idx, c in np.ndenumerate(case):
            if str(phase[c, k + 1]):
                g[idx], entered[idx] = g_to[c, k], str(phase[c, k + 1])
        if np.isfinite(g).any():
            surfaces.append((g, entered))
    return surfaces


def _draw_surfaces(ax, ds, grid, used):
    """The boundary surfaces of a grid dataset (``grid``: :func:`grid_of`) on the 3-D axes
    (each quad coloured by the phase entered at its first corner); the phases drawn added to
    ``used``."""
    from matplotlib.colors import to_rgba

    mus, rgs, case = grid
    x, y = np.meshgrid(np.log10(mus), rgs, indexing="ij")
    for g, entered in boundary_surfaces(ds, case):
        colours = np.empty(g.shape + (4,))
        for idx, ph in np.ndenumerate(entered):
            colours[idx] = to_rgba(style.phase_colour(ph) if ph else "w", alpha=0.45 if ph else 0)
        used |= {ph for ph in entered.ravel() if ph}
        ax.plot_surface(
            x,
            y,
            np.ma.masked_invalid(g),
            facecolors=colours,
            shade=False,
            lw=0.3,
            edgecolor="0.35",
            rstride=1,
            cstride=1,
        )


def plot_phase3d(phase_ncs, stem):
    """The (mu_f/mu_s, r_g, g_f) phase diagram as stacked slices: every computed parameter
    point is a vertical bar coloured by the observed phase. Where a dataset's explorations
    fill a (mu_f/mu_s, r_g) grid (``path.grid``, phase/grid.nc), the diagram is that grid's:
    its points' bars and its phase boundaries as surfaces over it, each coloured by the phase
    entered (the lines of Figs 7-8, to r_g = 8, would squeeze the grid into a strip)."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(style.PAGE * 0.75, 4.6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    used = set()
    dsets = [open_dataset(f) for f in phase_ncs]
    grids = [(d, g) for d in dsets if (g := grid_of(d)) is not None]
    dsets = [d for d, _ in grids] or dsets
    g_max = 1.25 * max(float(np.nanmax(d.bif_g_f.values)) for d in dsets)
    for ds, grid in grids:
        _draw_surfaces(ax, ds, grid, used)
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
                [x, x], [y, y], [a, b], color=style.phase_colour(ph), lw=3.5, solid_capstyle="butt"
            )
            used.add(ph)
    ax.set_xlabel(r"$\log_{10}\,\mu_\mathrm{f}/\mu_\mathrm{s}$", labelpad=8)
    ax.set_ylabel(r"$r_\mathrm{g}$", labelpad=6)
    ax.set_zlabel(r"$g_\mathrm{f}$", labelpad=6)
    handles = [Patch(color=style.phase_colour(p), label=p) for p in PHASES if p in used]
    fig.legend(handles=handles, loc="outside right upper")
    ax.set_zlim(0, g_max)
    ax.view_init(elev=22, azim=-58)
    return save(fig, stem)
