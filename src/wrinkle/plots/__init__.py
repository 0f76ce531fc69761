"""Figures: one module per figure; each reads netCDF files and never recomputes science.

Every figure is drawn in the house style of :mod:`wrinkle.plots.style` (page sizes, fonts,
one colour per phase) and saved by :func:`save`, which checks it."""

from __future__ import annotations

import sys
import weakref

import matplotlib
import numpy as np

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from wrinkle.plots import style  # noqa: E402

plt.rcParams.update(style.RC)

#: raise :class:`HouseStyleError` instead of printing the problems (the figure tests set it)
STRICT = False


class HouseStyleError(ValueError):
    """A figure that breaks the house style (:func:`wrinkle.plots.style.problems`)."""


def new_figure(ncols=1, nrows=1, width=style.PAGE, height=None, **kw):
    """A figure ``width`` inches wide (the page, or :data:`~wrinkle.plots.style.COLUMN`),
    ``height`` inches high (default: panels 0.8 as high as wide), constrained layout, its axes
    as a 2-D array."""
    height = height or 0.8 * width / ncols * nrows
    return plt.subplots(
        nrows, ncols, figsize=(width, height), layout="constrained", squeeze=False, **kw
    )


def panel_letters(axes):
    """``(a)``, ``(b)``, ... in each axes' title line, row by row: before its title where it
    has one, else above its upper left corner."""
    for k, a in enumerate(axes.ravel() if hasattr(axes, "ravel") else axes):
        letter = f"({chr(ord('a') + k)})"
        if a.get_title():
            a.set_title(f"{letter} {a.get_title()}")
        else:
            a.set_title(letter, loc="left")


#: labels waiting for the final layout, per figure (placed by :func:`save`)
_PENDING: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def label_points(ax, points, fontsize=7):
    """Label ``[(x, y, text)]`` beside each point once the figure's layout is final (when
    :func:`save` draws it), at the first of eight places around the point where the label
    overlaps no earlier label and stays inside the axes."""
    root = ax.figure
    while root.figure is not root:  # a subfigure's figure is its parent's
        root = root.figure
    _PENDING.setdefault(root, []).append((ax, list(points), fontsize))


def _place_labels(ax, points, fontsize):
    offsets = [(-4, 4), (4, -4), (4, 4), (-4, -4), (-10, 0), (10, 0), (0, 8), (0, -8)]
    align = {-1: "right", 0: "center", 1: "left"}
    fig = ax.figure
    fig.canvas.draw()  # the final layout's transforms
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    placed = []
    for x, y, text in sorted(points):
        for dx, dy in offsets:
            ann = ax.annotate(
                text,
                (x, y),
                xytext=(dx, dy),
                textcoords="offset points",
                ha=align[int(np.sign(dx))],
                va="bottom" if dy > 0 else "top" if dy < 0 else "center",
                fontsize=fontsize,
            )
            box = ann.get_window_extent(renderer)
            fits = (
                box.x0 >= inside.x0
                and box.x1 <= inside.x1
                and box.y0 >= inside.y0
                and box.y1 <= inside.y1
            )
            if fits and not any(style.overlap(box, p) for p in placed):
                break
            ann.remove()
        else:  # nowhere free: the first place, which the house-style check reports
            dx, dy = offsets[0]
            ann = ax.annotate(
                text,
                (x, y),
                xytext=(dx, dy),
                textcoords="offset points",
                ha="right",
                va="bottom",
                fontsize=fontsize,
            )
            box = ann.get_window_extent(renderer)
        placed.append(box)


def save(fig, stem):
    """Check ``fig`` against the house style, save it as ``stem.pdf`` and ``stem.png`` and
    close it. The problems are printed (a user's parameters can crowd a figure; the figure is
    still written) unless :data:`STRICT`, where they raise before anything is written."""
    from wrinkle.io import save_figure

    style.tidy_log_axes(fig)
    for ax, points, fontsize in _PENDING.pop(fig, []):
        _place_labels(ax, points, fontsize)
    found = style.problems(fig)
    if found and STRICT:
        plt.close(fig)
        raise HouseStyleError(f"{stem}: " + "; ".join(found))
    for p in found:
        print(f"house style: {stem}: {p}", file=sys.stderr)
    out = save_figure(fig, stem)
    plt.close(fig)
    return out
