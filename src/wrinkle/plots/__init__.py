"""Figures: one module per figure; each reads netCDF files and never recomputes science."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402


def new_figure(ncols=1, nrows=1, width=4.2, height=3.2, **kw):
    """A figure with a consistent style (constrained layout)."""
    plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.3})
    return plt.subplots(
        nrows,
        ncols,
        figsize=(width * ncols, height * nrows),
        layout="constrained",
        squeeze=False,
        **kw,
    )


def panel_letters(axes):
    """``(a)``, ``(b)``, ... in the upper left corner of each axes, row by row."""
    for k, a in enumerate(axes.ravel() if hasattr(axes, "ravel") else axes):
        a.text(
            0.02,
            0.97,
            f"({chr(ord('a') + k)})",
            transform=a.transAxes,
            va="top",
            fontsize=8,
            fontweight="bold",
        )
