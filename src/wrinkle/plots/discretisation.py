"""The discretisation study (:mod:`wrinkle.path.discretisation`): the error of every
post-critical quantity against the exploration's run time, one curve per refinement family
(its members coarse to fine), one panel per kind of quantity; the target and the reference's
bars drawn as lines."""

from __future__ import annotations

import numpy as np

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, panel_letters, save

#: the panels: a title and the test of a quantity's name
PANELS = (
    ("B1", lambda q: q == "B1"),
    ("B2, B3, ...", lambda q: q.startswith("B") and " " not in q and q != "B1"),
    ("folds, Fig 9's states", lambda q: " " in q),
)


def _largest(a, axis):
    """``nanmax`` along ``axis``, nan where every value is (without numpy's warning)."""
    finite = np.isfinite(a)
    top = np.max(np.where(finite, a, -np.inf), axis=axis)
    return np.where(finite.any(axis=axis), top, np.nan)


def plot(study_nc, stem, target=1e-3):
    ds = open_dataset(study_nc)
    fig, ax = new_figure(ncols=len(PANELS), height=2.8)
    names = [str(q) for q in ds.quantity.values]
    fams = list(dict.fromkeys(str(f) for f in ds.family.values))
    # one marker and colour per family in every panel
    marks = {fam: ("os^vDP"[n % 6] + "-", f"C{n % 10}") for n, fam in enumerate(fams)}
    for a, (title, wanted) in zip(ax[0], PANELS, strict=True):
        a.set(xlabel="exploration run time [s]", title=title)
        ks = [k for k, q in enumerate(names) if wanted(q)]
        if not ks:
            a.text(0.5, 0.5, "none at these points", ha="center", transform=a.transAxes)
            continue
        for fam in fams:
            js = [j for j, f in enumerate(ds.family.values) if str(f) == fam]
            # per member its largest run time and its largest error over the panel's
            # quantities and the points (an error of exactly 0 has no place on the axis)
            x = _largest(ds.runtime.values[:, js], 0)
            y = _largest(np.abs(ds.rel_error.values[:, js][:, :, ks]).transpose(1, 0, 2), (1, 2))
            ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
            if ok.any():
                a.loglog(x[ok], y[ok], marks[fam][0], color=marks[fam][1], ms=3)
        a.axhline(target, color="k", lw=0.8, ls="--")
        bar = float(_largest(ds.reference_error_bar.values[:, ks].ravel(), 0))
        if np.isfinite(bar) and bar > 0:
            a.axhline(bar, color="0.5", lw=0.8, ls=":")
    first = ax[0][0]
    first.set_ylabel(r"largest $|g - g_\mathrm{ref}|/g_\mathrm{ref}$ over the points")
    for fam in fams:
        first.plot([], [], marks[fam][0], color=marks[fam][1], ms=3, label=fam)
    first.plot([], [], "k--", lw=0.8, label="target")
    first.plot([], [], ":", color="0.5", lw=0.8, label=f"{ds.attrs['reference']}: largest bar")
    first.legend()
    panel_letters(ax)
    return save(fig, stem)
