"""Fig 9: multistability at mu_f/mu_s = 10, r_g = 2.5, L = 5, 6, 7 L_crw: the observable path,
the stable states the imperfection-homotopy search finds off it (with their stable stretches),
and their surfaces at the search growth g*. Given the p family's studies (``states``:
``wrinkle search-states``; ``ties``: ``wrinkle convergence --tie-states``), a third row draws
each state's stable range on the converged discretisation, both ends with their error bars,
beside the search mesh's range."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from wrinkle.io import open_dataset
from wrinkle.path.bars import BAR_TARGET
from wrinkle.plots import label_points, save, style


def _path_panel(a, ds):
    br, g, amp, neg = (ds[v].values for v in ("branch", "g_f", "amplitude", "negative_eigenvalues"))
    roles = ds.branch_role.values
    for bid in np.unique(br):
        role = str(roles[bid])
        if role == "flat":
            continue
        s = br == bid
        col = style.BLACK if role == "observable" else "0.6"
        a.plot(g[s], amp[s], "-", color=col, lw=0.6)
        st = s & (neg == 0)
        a.plot(np.where(st, g, np.nan), np.where(st, amp, np.nan), "-", color=col, lw=1.8)
    labels = []
    for j in range(ds.sizes.get("bifurcation", 0)):
        sel = br == int(ds.bif_branch.values[j])
        if sel.any():
            i = np.argmin(np.abs(g[sel] - float(ds.bif_g_f.values[j])))
            a.plot(ds.bif_g_f.values[j], amp[sel][i], "o", mfc="w", mec="k", ms=3.5)
            labels.append((float(ds.bif_g_f.values[j]), amp[sel][i], str(ds.bif_label.values[j])))
    label_points(a, labels, fontsize=6.5)
    if ds.sizes.get("stretch_point", 0):
        k, gs, a_s = (ds[v].values for v in ("stretch_find", "stretch_g_f", "stretch_amplitude"))
        for f in np.unique(k):
            s = k == f
            a.plot(gs[s], a_s[s], "-", color=METHOD_COLOUR[_method(ds, int(f))], lw=2.0)
    a.axvline(float(ds.attrs["g_star"]), color="k", ls=":", lw=0.8)


#: which searches found a stable state: not phase colours (the states are not phases)
METHOD_COLOUR = {"homotopy": style.BLUE, "deflation": "#CC79A7", "both": "#009E73"}
METHOD_NAME = {"homotopy": "homotopy", "deflation": "deflation", "both": "both"}


def _method(ds, j):
    """``"homotopy"``, ``"deflation"`` or ``"both"``: which searches found state ``j``."""
    if "find_method" not in ds:
        return "homotopy"
    also = str(ds.find_also_found_by.values[j]) if "find_also_found_by" in ds else ""
    return "both" if also else str(ds.find_method.values[j])


def _method_label(ds, j):
    return {"homotopy": "H", "deflation": "D", "both": "H+D"}[_method(ds, j)]


def _at_width(files, w):
    """The dataset among ``files`` whose ``width_over_lcrw`` is ``w`` (None if none)."""
    for f in files:
        ds = open_dataset(f)
        if np.isclose(float(ds.attrs["width_over_lcrw"]), w):
            return ds
    return None


def _range(a, y, lo, hi, lo_bar, hi_bar, colour, label, finest=(np.nan, np.nan)):
    """A stable range ``[lo, hi]`` at height ``y``, each end with its absolute error bar;
    where an end is not extrapolated (NaN), the finest member's range ``finest``, dashed."""
    if np.isfinite(lo) and np.isfinite(hi):
        a.plot([lo, hi], [y, y], "-", color=colour, lw=3.0, solid_capstyle="butt")
    elif np.isfinite(finest).all():
        a.plot(finest, [y, y], "--", color=colour, lw=1.2)
    for x, e in ((lo, lo_bar), (hi, hi_bar)):
        if np.isfinite(x):
            a.errorbar(
                x,
                y,
                xerr=e if np.isfinite(e) else None,
                fmt="|",
                color="k",
                ms=6,
                capsize=2,
                lw=0.8,
            )
    a.text(1.0, y, f" {label}", transform=a.get_yaxis_transform(), fontsize=6, va="center")


def _value(states, end):
    """The checked value of a stable stretch's end: ``g_f_value`` (extrapolated, or for the
    production and its bar member the production's), the extrapolated one in older studies."""
    v = f"{end}_g_f_value"
    return states[v].values if v in states else states[f"{end}_g_f_extrapolated"].values


def _ranges_panel(a, ds, states, ties):
    """Per state: the search's stable range (grey) and the study's (``states``: the p
    family's extrapolated one, or the production's with its bar member's difference as the
    bar; blue where the two finest members find it stable and both bars are within
    :data:`~wrinkle.path.bars.BAR_TARGET`, else red; both ends +- bar; dashed: no value, the
    finest member's range); the ties' states (black) onset to range end."""
    y = 0
    if ties is not None:
        for i in range(ties.sizes.get("other_child", 0)):
            lo, hi = (float(ties[f"{v}_g_f_extrapolated"][i]) for v in ("onset", "range_end"))
            bars = (
                float(ties.onset_error_bar[i]) * abs(lo),
                float(ties.range_end_error_bar[i]) * abs(hi),
            )
            name = str(ties.onset_mode.values[i, -1])
            _range(a, y, lo, hi, *bars, "k", f"{name} ({ties.other_child.values[i]})")
            y -= 1
    if states is not None:
        for j in range(states.sizes.get("state", 0)):
            lo, hi = (float(_value(states, end)[j]) for end in ("from", "to"))
            bars = (
                float(states.from_error_bar[j]) * abs(lo),
                float(states.to_error_bar[j]) * abs(hi),
            )
            s_lo, s_hi = float(states.search_g_f_from[j]), float(states.search_g_f_to[j])
            a.plot([s_lo, s_hi], [y + 0.25] * 2, "-", color="0.65", lw=1.0)
            verdict = str(states.verdict.values[j])
            worst = max(float(states.from_error_bar[j]), float(states.to_error_bar[j]))
            sure = verdict == "stable" and worst <= BAR_TARGET  # NaN: not sure
            colour = style.BLUE if sure else style.PHASE_COLOURS["crease"]
            finest = (float(states.g_f_from[j, -1]), float(states.g_f_to[j, -1]))
            bar = f", bar {worst:.0e}" if np.isfinite(worst) else ""
            label = f"{states.pattern.values[j]} [{verdict}{bar}]"
            _range(a, y, lo, hi, *bars, colour, label, finest)
            y -= 1
    a.axvline(float(ds.attrs["g_star"]), color="k", ls=":", lw=0.8)
    a.set_yticks([])
    a.set_xlabel(r"$g_\mathrm{f}$")
    pair = states is not None and states.sizes.get("member", 0) == 2
    a.set_title(
        (
            f"{states.member.values[-1]} $\\pm$ |{states.member.values[-1]} - "
            f"{states.member.values[0]}|;\n"
            if pair
            else "stable ranges, $p = 3, 4, 5$ extrapolated ($\\pm$ bar);\n"
        )
        + "grey: search; black: ties' states",
        fontsize=7,
    )


def _surfaces_panel(b, ds):
    """The surfaces at the search growth g*: the observable state, then each new state the
    searches found (coloured by method where stable, grey where not), each labelled above
    its trace with its pattern, its method and its stable range. Returns the methods whose
    stable states are drawn."""
    methods = set()
    x, y = ds.natural_surface_x.values, ds.natural_surface_y.values
    step, off = 4.4, 0.0
    b.plot(x, y - y.max(), "k-", lw=0.9)
    b.text(x.min(), 0.35, "observable", fontsize=6.5, va="bottom")
    for j in range(ds.sizes.get("find", 0)):
        if not bool(ds.find_new.values[j]) or not np.isfinite(ds.find_surface_y.values[j]).all():
            continue
        stable = bool(str(ds.find_stable_pattern.values[j]))
        if not stable and _method(ds, j) == "deflation":
            continue  # (the deflated searches' unstable states would crowd the panel)
        off -= step
        x, y = ds.find_surface_x.values[j], ds.find_surface_y.values[j]
        colour = METHOD_COLOUR[_method(ds, j)] if stable else "0.55"
        if stable:
            methods.add(_method(ds, j))
        b.plot(x, y - y.max() + off, "-", color=colour, lw=1.0 if stable else 0.6)
        found = str(ds.find_pattern.values[j])
        txt = f"{found} [{_method_label(ds, j)}]"
        if stable:
            kept = str(ds.find_stable_pattern.values[j])
            g0, g1 = float(ds.find_g_from.values[j]), float(ds.find_g_to.values[j])
            also = "" if kept == found else f" as {kept}"
            txt += f"\nstable{also} {g0:.4f}\N{EN DASH}{g1:.4f}"
        else:
            txt += f", {int(ds.find_negative.values[j])} neg."
        b.text(x.min(), off + 0.3, txt, fontsize=6, va="bottom", linespacing=1.0)
    b.set_ylim(off - 2.3, 1.9)
    b.set_yticks([])
    b.grid(False)
    b.set_xlabel(r"$x/h_\mathrm{f}$")
    b.set_title(rf"surfaces at $g^* = {float(ds.attrs['g_star']):.4f}$", fontsize=7)
    return methods


def _legend(fig, methods):
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color=style.BLACK, lw=1.8, label="observable path, stable"),
        Line2D([], [], color=style.BLACK, lw=0.6, label="unstable"),
        Line2D([], [], color="0.6", lw=1.0, label="other branches"),
        Line2D([], [], color="k", ls=":", lw=0.8, label="search growth $g^*$"),
    ]
    handles += [
        Line2D([], [], color=c, lw=2.0, label=f"stable off the path, found by {METHOD_NAME[m]}")
        for m, c in METHOD_COLOUR.items()
        if m in methods
    ]
    handles.append(Line2D([], [], color="0.55", lw=0.6, label="unstable state found"))
    fig.legend(handles=handles, loc="outside lower center", ncol=3)


def plot(ncs, stem, states=(), ties=()):
    n = len(ncs)
    rows = 3 if (states or ties) else 2
    fig, ax = plt.subplots(
        rows,
        n,
        figsize=(style.PAGE, 2.4 + 2.9 * (rows - 1) + 0.7),
        layout="constrained",
        squeeze=False,
        height_ratios=(1.0,) + (1.45,) * (rows - 1),
    )
    methods = set()
    for k, f in enumerate(ncs):
        ds = open_dataset(f)
        a = ax[0, k]
        _path_panel(a, ds)
        L = float(ds.attrs["length"]) / float(ds.attrs["L_crw"])
        a.set_title(rf"({'abc'[k % 3]}) $L = {L:.0f}\,L_\mathrm{{crw}}$", loc="left")
        a.set_xlabel(r"$g_\mathrm{f}$")
        a.set_ylabel(r"amplitude $/h_\mathrm{f}$" if k == 0 else "")
        methods |= _surfaces_panel(ax[1, k], ds)
        if rows == 3:
            _ranges_panel(ax[2, k], ds, _at_width(states, L), _at_width(ties, L))
    fig.suptitle(
        rf"$\mu_\mathrm{{f}}/\mu_\mathrm{{s}} = {float(ds.attrs['mu_ratio']):g}$, "
        rf"$r_\mathrm{{g}} = {float(ds.attrs['growth_ratio']):g}$; "
        "[H] homotopy, [D] deflation, [H+D] both",
        fontsize=8,
    )
    _legend(fig, methods)
    return save(fig, stem)
