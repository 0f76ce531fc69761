"""The names of the post-critical patterns, and how a state is named: one home for the
vocabulary the path code, the searches, the phase diagrams and the verification share.

A pattern whose period is ``n`` wavelengths of the first wrinkle is ``PERIOD_NAMES[n]``
(``sinusoidal``, ``period-doubling``, ...); a state found off the observable path is named by
the building blocks between its dents (:func:`dents_of_profile`, :func:`block_name`:
``period-tripling`` for equal blocks of 3, ``blocks 4+3`` for adjacent blocks of 4 and 3);
two states at one growth are the same pattern, its mirror image or different
(:func:`same_pattern`). A verdict the discretisation does not decide is :data:`UNRESOLVED`;
one that hangs on which of two near-tied children of a point is followed is :data:`TIED`,
and the observable path beyond it :data:`TIED_PATTERN` (:class:`Tie`,
:func:`mark_tied`, :func:`tied_labels`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from wrinkle.path.bilayer import BilayerProblem

#: name of a pattern whose period is n wavelengths of the first wrinkle (eigenmodes, search finds)
PERIOD_NAMES = {
    1: "sinusoidal",
    2: "period-doubling",
    3: "period-tripling",
    4: "period-quadrupling",
    5: "period-quintupling",
    6: "period-sextupling",
    7: "period-septupling",
    8: "period-octupling",
}

#: a verdict that the discretisation does not decide (rows, refinement families, ties)
UNRESOLVED = "unresolved"
#: a verdict that hangs on which of two near-tied children of a point is followed
#: (:meth:`Tie.decide`): reached, but not decided by the discretisation
TIED = "tied"
#: the observable-path pattern beyond a point whose verdict is :data:`TIED`
TIED_PATTERN = "unresolved: tied children"


#: two stable children that lose stability closer than this (relative) are tied in a single
#: exploration, which has no error estimate of its own: the one gap measured over degrees
#: moved by 7e-3 (mu_f/mu_s = 5: 7.8e-3 at p = 4, 8.5e-4 at p = 5, level 3) and B3 itself by
#: 4e-3 .. 1.6e-2 from p = 3 to p = 4 at the decisive points. The refinement families decide
#: their members' ties against their own error estimate instead (:mod:`wrinkle.path.convergence`)
TIE_RTOL = 1e-2


@dataclass
class Tie:
    """Two stable children of the observable point ``origin`` (mode ``origin_mode``, at
    ``g_f``): the exploration keeps the one that loses stability first (at
    ``kept_loses_at``), the other loses it at ``other_loses_at`` (None: never, within the
    span); ``gap`` is ``(other - kept) / kept`` (None unless both are finite). At their losses
    of stability each child meets a fate (``kept``, ``other``:
    :meth:`wrinkle.path.explore.BifurcationRecord.fate`, a dict ``{g_f, kind, mode, waves,
    outcome}``, the other's with ``states`` where those were followed); ``decides`` is the
    observable point the kept child meets, ``choice`` the tie's verdict (:meth:`decide`)
    against ``tolerance``, ``same_mode`` whether both fates are alike (:func:`same_fate`).
    A refinement family re-decides its members' ties against its own error estimate, keeping
    the member's verdict in ``choice_in_member``. The JSON summaries carry :meth:`to_dict`;
    readers take :meth:`from_dict` (:func:`ties_of`)."""

    origin: str
    origin_mode: str | None = None
    g_f: float | None = None
    kept_loses_at: float | None = None
    other_loses_at: float | None = None
    gap: float | None = None
    tolerance: float | None = TIE_RTOL
    kept: dict | None = None
    other: dict | None = None
    decides: str | None = None
    choice: str | None = None
    other_runtime_s: float | None = None
    same_mode: bool | None = None
    choice_in_member: str | None = None

    #: keys written only where set
    OPTIONAL = ("other_runtime_s", "same_mode", "choice_in_member")

    def decide(self, rtol=TIE_RTOL) -> str:
        """``resolved`` (the kept child loses stability first by more than ``rtol``, or the
        other never does), ``agrees`` (tied, but both children meet the same outcome and,
        where that is a stable branch, the same point, :func:`same_fate`: the phase after it
        is the same; two jumps at points of different modes agree, with ``same_mode``
        False), ``unresolved`` (tied and the phases after differ) or ``not probed`` (the
        exploration ended at the kept child's next point)."""
        if self.kept_loses_at is not None and self.other_loses_at is None:
            return "resolved"
        if self.gap is not None and self.gap > rtol:
            return "resolved"
        kept, other = self.kept, self.other
        if kept is None or other is None or "not probed" in (kept["outcome"], other["outcome"]):
            return "not probed"
        self.same_mode = same_fate(kept, other)
        if kept["outcome"] == other["outcome"] and (
            kept["outcome"] != "stable branch" or self.same_mode
        ):
            return "agrees"
        return UNRESOLVED

    def to_dict(self) -> dict:
        d = asdict(self)
        for k in self.OPTIONAL:
            if d[k] is None:
                del d[k]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> Tie:
        known = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in known})


#: how the shape of a search's state past a turn begins
#: (:func:`wrinkle.path.search.past_turns`): it has no dent layout
PAST_TURN = "past the turn"


def ties_of(summary: dict) -> list[Tie]:
    """The ties of a run's JSON summary (its ``ties``, empty where it has none)."""
    return [Tie.from_dict(t) for t in summary.get("ties") or []]


def first_decided(labels, ties, choice):
    """Index in ``labels`` (observable points, in order) of the first point a tie
    (:class:`Tie`) with this ``choice`` decides, or None."""
    at = [t.decides for t in ties if t.choice == choice]
    return min((labels.index(a) for a in at if a in labels), default=None)


def tied_labels(labels, ties):
    """The observable points (``labels``, in order) whose verdict is :data:`TIED`: the point
    the first unresolved tie decides and every later one (they lie on the kept child's path,
    which is what the tie leaves undecided)."""
    first = first_decided(labels, ties, UNRESOLVED)
    return set() if first is None else set(labels[first:])


def same_fate(a, b):
    """Two fates (:meth:`wrinkle.path.explore.BifurcationRecord.fate`) alike: kind, mode,
    waves and outcome."""
    waves = a["waves"] == b["waves"] or (
        a["waves"] is not None and b["waves"] is not None and abs(a["waves"] - b["waves"]) < 1e-9
    )
    return waves and all(a[k] == b[k] for k in ("kind", "mode", "outcome"))


def mark_tied(observable, ties, g_end=None):
    """The observable path ``[(g_from, g_to, pattern)]`` with everything beyond the point an
    unresolved tie (:class:`Tie`) decides merged into one interval of pattern
    :data:`TIED_PATTERN` up to ``g_end`` (default: the path's end): which child's path the
    system follows there is not decided."""
    at = [t.kept["g_f"] for t in ties if t.choice == UNRESOLVED and t.kept]
    at = [g for g in at if g is not None]
    if not at or not observable:
        return observable
    g = min(at)
    keep = [o for o in observable if o[0] < g]
    top = max([o[1] for o in observable] + ([g_end] if g_end is not None else []))
    return keep + [(g, top, TIED_PATTERN)]


def dent_pattern(n_waves, block, offset):
    """Dent positions (units of the wavelength) on ``[0, n_waves]``: ``offset + block i``.

    >>> dent_pattern(6, 3, 1.5), dent_pattern(6, 4, 0.0), dent_pattern(7, 7, 3.5)
    ([1.5, 4.5], [0.0, 4.0], [3.5])
    """
    pos, x = [], float(offset)
    while x <= n_waves + 1e-9:
        pos.append(x)
        x += block
    return pos


def dent_patterns(n_waves, blocks, offsets=(0.5,), layouts=()):
    """The search family: for every block length ``n`` (and ``n = n_waves``: one dent per
    model, the paper's ``N``-tupling at ``L = N L_crw``), dents every ``n`` wavelengths from
    ``offset n`` (``0.5``: half a block from the end, the dent centred in its block; ``0``:
    at the end). Both placements continue the pattern across the sliding end ``X1 = 0``.
    ``layouts``: further dent positions, e.g. ``[0, 4, 7]`` at ``L = 7 L_crw`` (adjacent
    blocks of 4 and 3), returned with block ``None``.

    >>> dent_patterns(7, (7,), layouts=([0, 4, 7],))
    [(7, [3.5]), (None, [0.0, 4.0, 7.0])]
    """
    out = []
    nw = int(round(n_waves)) if abs(n_waves - round(n_waves)) < 1e-9 else None
    for n in sorted(set(blocks) | ({nw} if nw else set())):
        if n > n_waves + 1e-9:  # a block longer than the model
            continue
        for off in (f * n for f in offsets):
            pos = dent_pattern(n_waves, n, off)
            if pos and (n, pos) not in out:
                out.append((n, pos))
    for lay in layouts:
        pos = sorted(float(x) for x in lay)
        if not pos or pos[0] < -1e-9 or pos[-1] > n_waves + 1e-9:
            raise ValueError(f"dent layout {list(lay)} is not inside [0, {n_waves:g}] wavelengths")
        if all(p != pos for _, p in out):
            out.append((None, pos))
    return out


def surface_deflection(prob: BilayerProblem, x, g):
    m = prob.model
    return m.surface_profile(prob.to_u(x) - m.flat_state(g))


def same_pattern(prob: BilayerProblem, x, y, g, tol=1e-4):
    """``"identical"``, ``"mirror"`` or ``None``: two states at the same growth compared by
    their deviation from the flat state (the flat state's norm would hide any wrinkle)."""
    flat = prob.to_x(prob.model.flat_state(g))
    a, b = x - flat, y - flat
    scale = tol * max(math.sqrt(prob.inner(a, a)), math.sqrt(prob.inner(b, b)), 1e-300)
    if math.sqrt(prob.inner(a - b, a - b)) < scale:
        return "identical"
    mb = prob.mirror(y) - flat
    if math.sqrt(prob.inner(a - mb, a - mb)) < scale:
        return "mirror"
    return None


def correlation(a, b):
    a, b = a - a.mean(), b - b.mean()
    return float(a @ b / math.sqrt((a @ a) * (b @ b) or 1.0))


def dents(prob: BilayerProblem, x, g, wavelength):
    """:func:`dents_of_profile` of a state's surface deflection."""
    X1, w = surface_deflection(prob, x, g)
    return dents_of_profile(X1, w, prob.model.length, wavelength)


def dents_of_profile(X1, w, length, wavelength):
    """Positions (units of the wrinkle wavelength) of the dents of a surface deflection
    ``w(X1)`` on ``[0, length]``, and the lengths of the building blocks between them.

    Troughs are the local minima of ``w``; a dent is a trough deeper than the midpoint between
    the shallowest and the deepest trough (every trough if they are within 5 % of the
    amplitude: a uniform wrinkle). Blocks: the spacings of consecutive dents and, at a sliding
    end, twice the distance to the end (the dent of the mirror image).

    >>> X1 = np.linspace(0, 6, 601); w = np.cos(2 * np.pi * X1)
    >>> dents_of_profile(X1, w - 0.5 * np.exp(-((X1 - 3.5) / 0.3) ** 2), 6, 1)[1]
    [7.0, 5.0]
    """
    X1, w = np.asarray(X1), np.asarray(w)
    idx = list(np.flatnonzero((w[1:-1] < w[:-2]) & (w[1:-1] <= w[2:])) + 1)
    mean = w.mean()  # an end is a trough only below the mean (sliding end: zero slope)
    if w[0] < w[1] and w[0] < mean:
        idx.insert(0, 0)
    if w[-1] < w[-2] and w[-1] < mean:
        idx.append(len(w) - 1)
    if not idx:
        return [], []
    t = w[idx]
    amp = 0.5 * (w.max() - w.min()) or 1.0
    if t.max() - t.min() < 0.05 * amp:
        pos = X1[idx] / wavelength
    else:
        pos = X1[[i for i in idx if w[i] < 0.5 * (t.max() + t.min())]] / wavelength
    Lw = length / wavelength
    blocks = list(np.diff(pos))
    if pos[0] > 1e-6 * Lw:
        blocks.insert(0, 2 * pos[0])
    if Lw - pos[-1] > 1e-6 * Lw:
        blocks.append(2 * (Lw - pos[-1]))
    return [float(p) for p in pos], [float(b) for b in blocks]


def block_name(blocks):
    """The pattern of a state from its building blocks (:func:`dents_of_profile`), in the
    names of :func:`~wrinkle.path.explore.mode_name`: ``"period-tripling"`` for equal blocks of
    3 wavelengths, ``"blocks 4+3"`` for adjacent blocks of 4 and 3. Blocks are rounded to the
    nearest half wavelength (a dent located on the mesh's surface nodes is off by a node
    spacing): a mirror-symmetric state with dents at 0, 3.5, 7 has ``"blocks 3.5"``, not 4+3.

    >>> block_name([3.04, 2.96, 3.0]), block_name([3.52, 3.48]), block_name([4.1, 2.9])
    ('period-tripling', 'blocks 3.5', 'blocks 4+3')
    """
    if not blocks:
        return "none"
    r = sorted({round(2 * b) / 2 for b in blocks if round(2 * b) > 0}, reverse=True)
    if len(r) == 1 and r[0] == int(r[0]):
        n = int(r[0])
        return PERIOD_NAMES.get(n, f"period-{n}-tupling")
    return "blocks " + "+".join(f"{v:g}" for v in r)


def shape_label(block, pos):
    at = ", ".join(f"{p:g}" for p in pos)
    return f"dents at {at}" if block is None else f"dents every {block:g} at {at}"
