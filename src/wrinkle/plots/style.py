"""The house style of every figure, and its check.

Sizes are a journal's: a figure is at most :data:`PAGE` wide (a two-column page, 175 mm) or
:data:`COLUMN` (one column, 85 mm), and no text is smaller than :data:`MIN_FONT` pt at that
size. Phases have one colour each in every figure (:data:`PHASE_COLOURS`, from the Okabe-Ito
palette, safe for the common colour-vision deficiencies). Symbols are typeset as mathtext.

:func:`problems` renders a figure and lists what breaks the style: a figure wider than the
page, text below the minimum size, two texts (or a text and a legend) that overlap, a label
of an axes that reaches outside it, a symbol
written as raw text (``mu_f``, ``L_crw``) outside ``$...$``. :func:`wrinkle.plots.save` prints
them; the figure tests (``tests/test_figures.py``) require none.
"""

from __future__ import annotations

import math
import re

import matplotlib
import matplotlib.legend
import matplotlib.text
import matplotlib.ticker

PAGE = 6.9  # in: a two-column page
COLUMN = 3.35  # in: one column
MIN_FONT = 6.0  # pt

RC = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "legend.fontsize": 6.5,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.0,
    "lines.markersize": 4,
    "hatch.linewidth": 0.6,
    "savefig.dpi": 200,
}

#: Okabe-Ito colours, one per phase (and the greys of the non-phases), in every figure
PHASE_COLOURS = {
    "flat": "#56B4E9",  # sky blue
    "sinusoidal": "#009E73",  # bluish green
    "period doubling": "#F0E442",  # yellow
    "period quadrupling": "#E69F00",  # orange
    "anti-symmetric": "#CC79A7",  # reddish purple
    "crease": "#D55E00",  # vermillion
    "jump": "#DDDDDD",
    "unresolved": "#888888",
}
#: the two Okabe-Ito colours no phase uses: methods, families, anything that is not a phase
BLUE, BLACK = "#0072B2", "#000000"
#: a cycle of colours for curves that are not phases (one per parameter point)
CYCLE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")

RC["axes.prop_cycle"] = matplotlib.cycler(color=CYCLE)


def phase_colour(phase: str) -> str:
    """The colour of a phase (a name of :data:`wrinkle.phase.PHASES`); other names black."""
    return PHASE_COLOURS.get(phase, BLACK)


def tidy_log_axes(fig):
    """Every 2-D log axis of ``fig`` without crowded labels: one spanning less than three
    decades gets plain-number ticks (1, 2, 3, 5 times a power of ten, thinned to at most
    six), a wider one decade ticks; neither labels its minor ticks."""
    for ax in fig.axes:
        if hasattr(ax, "get_zlim"):  # 3-D axes keep their own ticks
            continue
        for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
            lo, hi = sorted(axis.get_view_interval())
            if scale != "log" or not (0 < lo < hi):
                continue
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            if hi / lo >= 1e3:
                axis.set_major_locator(matplotlib.ticker.LogLocator(numticks=7))
                continue
            k = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
            for mantissas in ((1, 2, 3, 5), (1, 2, 5), (1, 3), (1,)):
                ticks = [m * 10.0**e for e in k for m in mantissas]
                ticks = [t for t in ticks if lo <= t * (1 + 1e-9) and t <= hi * (1 + 1e-9)]
                if len(ticks) <= 6:
                    break
            axis.set_ticks(ticks)
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_view_interval(lo, hi, ignore=True)


# a symbol of the paper written as raw text (outside $...$)
_RAW_SYMBOL = re.compile(r"\b(mu_[fs]|L_crw|g_[fs]|r_g|h_f|eps_[a-z]+|g_star)\b|\bg\*")
_MATH = re.compile(r"(?<!\\)\$.*?(?<!\\)\$")


def raw_symbols(text: str) -> list[str]:
    """The paper's symbols in ``text`` written outside mathtext."""
    return [m.group(0) for m in _RAW_SYMBOL.finditer(_MATH.sub("", text))]


def _drawn_texts(fig):
    """Render ``fig`` and return ``[(text, bbox)]`` of every text actually drawn (tick labels
    out of view are not drawn and not returned)."""
    drawn = []
    original = matplotlib.text.Text.draw

    def draw(self, renderer):
        original(self, renderer)
        if self.get_visible() and self.get_text().strip():
            drawn.append((self, self.get_window_extent(renderer)))

    matplotlib.text.Text.draw = draw
    try:
        fig.canvas.draw()
    finally:
        matplotlib.text.Text.draw = original
    return drawn


def _legend_of(text, legends):
    return next((lg for lg in legends if text in lg.get_texts() or text is lg.get_title()), None)


def overlap(a, b, pad=0.5):
    """Whether two display boxes overlap by more than ``pad`` pixels each way."""
    return min(a.x1, b.x1) - max(a.x0, b.x0) > pad and min(a.y1, b.y1) - max(a.y0, b.y0) > pad


def _name(t):
    s = t.get_text().replace("\n", " ")
    return repr(s if len(s) <= 40 else s[:37] + "...")


def problems(fig) -> list[str]:
    """What in ``fig`` breaks the house style (empty: nothing)."""
    out = []
    drawn = _drawn_texts(fig)
    renderer = fig.canvas.get_renderer()
    width = fig.get_tightbbox(renderer).width
    if width > PAGE + 0.1:
        out.append(f"{width:.2f} in wide, wider than the page ({PAGE} in)")
    legends = [lg for lg in fig.findobj(matplotlib.legend.Legend) if lg.get_visible()]
    for t, _ in drawn:
        if t.get_fontsize() < MIN_FONT - 1e-9:
            out.append(f"{_name(t)} at {t.get_fontsize():g} pt, below {MIN_FONT:g} pt")
        raw = raw_symbols(t.get_text())
        if raw:
            out.append(f"{_name(t)} writes {', '.join(raw)} as raw text, not mathtext")
    for i, (t, bt) in enumerate(drawn):
        for u, bu in drawn[i + 1 :]:
            if overlap(bt, bu):
                out.append(f"{_name(t)} overlaps {_name(u)}")
        host = t.axes
        if host is not None and t in host.texts and not hasattr(host, "get_zlim"):
            box = host.get_window_extent(renderer)
            if bt.x0 < box.x0 - 1 or bt.x1 > box.x1 + 1 or bt.y0 < box.y0 - 1 or bt.y1 > box.y1 + 1:
                out.append(f"{_name(t)} reaches outside its axes")
        own = _legend_of(t, legends)
        for lg in legends:
            if lg is not own and overlap(bt, lg.get_window_extent(renderer)):
                out.append(f"{_name(t)} overlaps a legend")
    return out
