"""The figures of ``wrinkle plot``: which function of :mod:`wrinkle.plots` draws each, with
the inputs it takes, and the one dispatch from a figure's name to it (its module imported on
demand: a figure pulls in only its own plotting code)."""

from __future__ import annotations

from importlib import import_module

#: figure name -> (module in wrinkle.plots, function, what it takes beyond (inputs, stem)):
#: ``one`` a single input file, ``fe`` the FE point files, ``fe1`` the first FE file or None,
#: ``modes`` fig7's mode file, ``fig9`` the search states and the ties' families
_DRAW = {
    "fig3": ("fig3", "plot", ("one", "fe")),
    "fig4": ("fig4", "plot", ("fe",)),
    "fig5": ("fig5", "plot", ()),
    "fig6": ("fig6", "plot", ("one", "fe1")),
    "fig7": ("phase", "plot_fig7", ("modes",)),
    "fig8": ("phase", "plot_fig8", ("first",)),
    "fig9": ("fig9", "plot", ("fig9",)),
    "phase3d": ("phase", "plot_phase3d", ()),
    "bloch": ("bloch", "plot", ()),
    "accuracy-critical": ("accuracy", "plot", ("one",)),
    "accuracy-c1": ("accuracy_c1", "plot", ("one",)),
    "accuracy-fe": ("accuracy_fe", "plot", ("one",)),
    "accuracy-path": ("accuracy_path", "plot", ("one",)),
    "discretisation": ("discretisation", "plot", ("one",)),
}

#: the figures ``wrinkle plot`` draws, in its help's order
FIGURES = tuple(_DRAW)


def draw(figure, inputs, stem, fe=(), modes=None, states=(), ties=()):
    """Draw ``figure`` from ``inputs`` to ``stem`` (.pdf and .png); returns the files. A
    figure that takes one input file refuses more (SystemExit, one line)."""
    module, name, takes = _DRAW[figure]
    plot = getattr(import_module(f"wrinkle.plots.{module}"), name)
    if "one" in takes and len(inputs) != 1:
        raise SystemExit(f"wrinkle plot: error: {figure} takes exactly one input file")
    first = inputs[0]
    if figure == "fig7":
        return plot(first, stem, inputs[1:], modes)
    if "one" in takes or "first" in takes:
        extra = [fe] if "fe" in takes else [fe[0] if fe else None] if "fe1" in takes else []
        return plot(first, stem, *extra)
    if "fig9" in takes:
        return plot(inputs, stem, states, ties)
    return plot(inputs, stem, *([fe] if "fe" in takes else []))
