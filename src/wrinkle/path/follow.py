"""Following a branch in ``g_f``: the step settings of every follow of the path stage
(:class:`Steps`, one policy over the exploration's growth span) and the one way a stable
stretch is followed to its ends (:func:`follow_stable_stretch`, both ways:
:func:`stable_stretch`), used by the exploration (the states a tie's other child meets), the
multistability search (every new state it finds) and the state families (a search's state on
another discretisation).

A stretch is followed in chunks of :data:`CHUNK_STEPS` continuation steps up to
:data:`FOLLOW_STEPS`, with ``stop_at_instability``; it ends

- ``"limit"`` / ``"bifurcation"``: an eigenvalue of the tangent stiffness turns negative
  there (inertia), the point pinpointed by the continuation engine;
- ``"turn"``: the branch turns back in ``g_f`` while staying stable onto its own mirror image
  (:func:`_mirror_turn`). That is a branch born at a supercritical pitchfork of another state,
  followed through the pitchfork, where ``g_f(s)`` has a minimum (no eigenvalue crosses zero).
  The vertex of the parabola through the three points around the turn locates it
  (:func:`_refined_turn`). By symmetry ``g_f(s)`` is even in ``s`` about the pitchfork, so the
  vertex is off by O(ds^4). Followed on, the branch would trace the mirror image's stretch as
  well: the chunks stop there.
- A turn that is not onto the mirror image joins two stable sheets of one state, and the
  follow crosses it: the stretch is both sheets, from the lowest to the highest ``g_f`` they
  reach, and the crossed turn's vertex (refined) is an end where it is the lowest or highest
  (:attr:`StableStretch.lowest`). At Fig 9's L = 6 L_crw (level 4) a mirror-symmetric state
  stable over 0.154955-0.154981 turns at 0.154955, symmetric, onto the stable
  period-sextupling, stable to 0.1604: one stretch, 0.154955-0.1604.

The mirror test at the extreme point ``j`` of a turn. Through a pitchfork at arclength ``s*``
the branch's state at ``2 s* - s`` is the mirror image ``M x(s)`` of its state at ``s``: the
state at the pitchfork is symmetric and the branch's unit tangent there antisymmetric
(``M t = -t``), so ``|x_j - M x_j| = 2 |s_j - s*| + O(|s_j - s*|^3)``, within twice the chord
``s_{j+1} - s_{j-1}`` (:data:`MIRROR_CHORDS`), and ``t_j`` nearer antisymmetric than symmetric
(``|t_j + M t_j| < |t_j - M t_j|``, its ``u`` part). A state of another sheet is a pattern's
amplitude away from its image, and a fold of a symmetric branch (the L = 6 turn) has a
symmetric tangent. A problem without a mirror stops at every turn.
- else where the follow stopped (the span's limit, the step budget, a failed step): no end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wrinkle.continuation.engine import Branch, Params, continuation

#: the ends a stretch can have that locate a point (not "parameter limit" / "step budget")
KINDS = ("limit", "bifurcation", "turn")

#: steps each way along an unstable state's branch in search of a stable point
SEEK_STEPS = 30
#: steps each way along the stable stretch (the continuation stops at its loss of stability),
#: taken in chunks of CHUNK_STEPS (:func:`follow_stable_stretch`)
FOLLOW_STEPS = 150
CHUNK_STEPS = 15
#: a turn is onto the mirror image where the extreme point is within this many chords
#: ``s_{j+1} - s_{j-1}`` of its own mirror image (:func:`_mirror_turn`)
MIRROR_CHORDS = 2.0


@dataclass(frozen=True)
class Steps:
    """The step settings of the path stage's follows in ``g_f`` over the growth span
    ``[g_start, g_end]`` (width ``w``): the exploration's branches and every follow of a
    stable stretch (the exploration's, the search's, the state families') take their
    :class:`~wrinkle.continuation.engine.Params` from here; the search's continuations of its
    imperfect problems and the refinement of a turn (:func:`_refined_turn`) are set where
    they are. ``ds_factor``
    scales every step size (the path accuracy study varies it), ``amp_step`` is the first
    step off a bifurcation point in surface amplitude / ``h_f``,
    ``max_steps`` the exploration's budget per branch. On a wrinkled branch the arclength is
    dominated by ``g_f``, so steps are set as fractions of ``w``."""

    g_start: float
    g_end: float
    ds_factor: float = 1.0
    amp_step: float = 0.02
    max_steps: int = 150

    @property
    def width(self) -> float:
        return self.g_end - self.g_start

    def flat(self) -> Params:
        """The flat path from ``g_start``: steps of 2 % of ``w`` up to 5 %, to its first loss
        of stability (B1)."""
        f = self.ds_factor
        return Params(
            ds=0.02 * self.width * f,
            ds_max=0.05 * self.width * f,
            p_min=0.0,
            p_max=self.g_end,
            max_steps=self.max_steps,
            stop_at_instability=True,
        )

    def branch(self, per_amplitude, observable) -> Params:
        """A child of a bifurcation point: a first step of surface amplitude ``amp_step``
        (``per_amplitude``: the surface amplitude of a unit step along the null vector),
        growing to the flat path's 5 % of ``w``; on the observable path to its loss of
        stability, on the crease pathway to its next bifurcation point."""
        f = self.ds_factor
        return Params(
            ds=self.amp_step / per_amplitude * f,
            ds_max=0.05 * self.width * f,
            ds_min=1e-12,
            p_min=0.0,
            p_max=self.g_end,
            max_steps=self.max_steps,
            stop_at_instability=observable,
            stop_at_bifurcation=not observable,
        )

    def stretch(self) -> Params:
        """One chunk of a stable stretch: the stretches can be 1e-3 of ``w`` wide, so the
        first step (2e-4 of ``w``) is well inside one; at most 1 % of ``w``."""
        return self._along(CHUNK_STEPS, stop_at_instability=True)

    def seek(self) -> Params:
        """Along an unstable state's branch in search of a stable point: each point's inertia
        is known without pinpointing its changes."""
        return self._along(SEEK_STEPS, stop_at_instability=False, detect=False)

    def _along(self, max_steps, **kw) -> Params:
        w = self.width * self.ds_factor
        return Params(
            ds=2e-4 * w,
            ds_max=0.01 * w,
            ds_min=1e-12,
            p_min=self.g_start,
            p_max=self.g_end,
            max_steps=max_steps,
            **kw,
        )


@dataclass
class StretchEnd:
    """Where a stable stretch followed one way ends: ``g_f`` (None where the follow stopped
    first), ``kind`` (one of :data:`KINDS`, else the follow's stop reason), ``resolution``
    (a turn's standard error; ``nan`` for a pinpointed end), the ``event`` where stability is
    lost (None at a turn or without an end), the ``branch`` followed and the turns onto
    another sheet it ``crossed`` before the end (each a ``"turn"`` :class:`StretchEnd`)."""

    g_f: float | None
    kind: str
    resolution: float
    event: object = None
    branch: Branch = field(default=None, repr=False)
    crossed: list = field(default_factory=list, repr=False)


@dataclass
class StableStretch:
    """A stable stretch followed both ways (:func:`stable_stretch`): the ends of the follow
    towards lower (``low``) and higher (``high``) ``g_f`` and its stable ``points`` along the
    branch, from ``low``'s end to ``high``'s (in order of ``g_f`` unless a turn onto another
    sheet was crossed)."""

    low: StretchEnd
    high: StretchEnd
    points: list = field(repr=False)

    def _candidates(self):
        """Every end that can bound the stretch in ``g_f`` with its growth: the two follows'
        ends (where one stopped first, its last stable point's) and the crossed turns."""
        out = []
        for end, last in ((self.low, self.points[0]), (self.high, self.points[-1])):
            out.append((end.g_f if end.g_f is not None else float(last.p), end))
            out += [(t.g_f, t) for t in end.crossed]
        return out

    @property
    def lowest(self) -> StretchEnd:
        """The end at the stretch's lowest ``g_f``: ``low`` unless a crossed turn lies lower
        (or the other follow ends lower, beyond a crossed turn)."""
        return min(self._candidates(), key=lambda c: c[0])[1]

    @property
    def highest(self) -> StretchEnd:
        return max(self._candidates(), key=lambda c: c[0])[1]

    @property
    def g_from(self) -> float:
        """The lowest end, else (the follow stopped first) the lowest stable point reached."""
        return min(c[0] for c in self._candidates())

    @property
    def g_to(self) -> float:
        return max(c[0] for c in self._candidates())


def follow_stable_stretch(prob, x, g, steps: Steps, direction=1.0, t0=None) -> StretchEnd:
    """The stable stretch through the stable equilibrium ``(x, g)`` followed in
    ``direction`` of ``g_f`` (or along the unit tangent ``t0`` of a converged point), in
    chunks of :data:`CHUNK_STEPS` steps up to :data:`FOLLOW_STEPS`, up to the first chunk
    that reaches its end (:func:`stretch_end`)."""
    prm = steps.stretch()
    br = continuation(prob, x, g, prm, direction=direction, t0=t0)
    out = Branch(points=list(br.points), events=list(br.events), stop=br.stop)
    while (
        out.stop == "step budget"
        and len(out.points) <= FOLLOW_STEPS
        and _mirror_turn(prob, out.points) is None
    ):
        last = out.points[-1]
        br = continuation(prob, last.u, last.p, prm, t0=last.tangent)
        for ev in br.events:
            ev.index += len(out.points) - 1
        out.points += br.points[1:]
        out.events += br.events
        out.stop = br.stop
    return stretch_end(prob, out)


def stable_stretch(prob, x, g, steps: Steps) -> StableStretch:
    """The stable stretch through the stable equilibrium ``(x, g)``, followed both ways
    (:func:`follow_stable_stretch`)."""
    low = follow_stable_stretch(prob, x, g, steps, -1.0)
    high = follow_stable_stretch(prob, x, g, steps, 1.0)
    pts = _stable_part(prob, low)[::-1] + _stable_part(prob, high)[1:]
    return StableStretch(low, high, pts)


def nearest_stable(prob, x, g, steps: Steps):
    """The stable point nearest ``(x, g)`` along its branch (within :data:`SEEK_STEPS` each
    way, the nearer in ``g_f``), or None."""
    best = None
    for direction in (-1.0, 1.0):
        try:
            br = continuation(prob, x, g, steps.seek(), direction=direction)
        except RuntimeError:
            continue
        q = next((q for q in br.points if q.stable), None)
        if q is not None and (best is None or abs(q.p - g) < abs(best.p - g)):
            best = q
    return best


def stretch_end(prob, br) -> StretchEnd:
    """Where the stable stretch of ``br`` (followed from a stable point with
    ``stop_at_instability``) ends: a turn onto the mirror image before the first loss of
    stability (the vertex refined, :func:`_refined_turn`), else that loss (pinpointed), else
    the branch's stop reason with ``g_f`` None; the turns onto another sheet before the end
    ``crossed``, their vertices refined."""
    ev = next((e for e in br.events if e.destabilising), None)
    stable = br.points if ev is None else br.points[: ev.index + 1]
    j = _mirror_turn(prob, stable)
    crossed = []
    for i in _turns(stable):
        if j is not None and i >= j:
            break
        vertex, resolution = _refined_turn(prob, stable, i, _vertex_at(prob, stable, i))
        crossed.append(StretchEnd(vertex, "turn", resolution))
    if j is not None and (ev is None or j < ev.index):
        vertex, resolution = _refined_turn(prob, stable, j, _vertex_at(prob, stable, j))
        return StretchEnd(vertex, "turn", resolution, None, br, crossed)
    if ev is not None:
        return StretchEnd(float(ev.p), ev.kind, math.nan, ev, br, crossed)
    return StretchEnd(None, br.stop, math.nan, None, br, crossed)


def _stable_part(prob, end: StretchEnd):
    """The followed branch's stable points up to the end: at a turn, up to its vertex (the
    extreme point ``j`` where it lies before the vertex of the parabola ``g_f(s)`` through
    ``j - 1, j, j + 1``), not onto the mirror side."""
    pts = end.branch.points
    if end.kind == "turn":
        j = _mirror_turn(prob, pts)
        s = _arclength(prob, pts[j - 1 : j + 2])
        c2, c1, _ = np.polyfit(s, [q.p for q in pts[j - 1 : j + 2]], 2)
        before = c2 == 0 or s[1] <= -c1 / (2 * c2)
        pts = pts[: j + 1] if before else pts[:j]
    return [q for q in pts if q.stable]


def _arclength(prob, pts):
    s = [0.0]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        du = b.u - a.u
        s.append(s[-1] + math.sqrt(prob.inner(du, du) + (b.p - a.p) ** 2))
    return np.array(s)


def _turns(pts):
    """The indices ``j`` of the extreme points where ``g_f`` turns along the points."""
    d = np.diff([q.p for q in pts])
    return [i for i in range(1, len(d)) if d[i - 1] * d[i] < 0]


def _mirror_turn(prob, pts):
    """The first turn along the points onto the branch's own mirror image (index of its
    extreme point ``j``), or None: ``|x_j - M x_j| <= MIRROR_CHORDS (s_{j+1} - s_{j-1})`` and
    ``|t_j + M t_j| < |t_j - M t_j|`` in the problem's arclength norm (the module's mirror
    test). Without a mirror every turn is one."""
    for j in _turns(pts):
        if prob.mirror is None:
            return j
        x, t = np.asarray(pts[j].u), np.asarray(pts[j].tangent[:-1])
        chord = _arclength(prob, pts[j - 1 : j + 2])[-1]
        mt = prob.mirror(t)
        if _norm(prob, x - prob.mirror(x)) <= MIRROR_CHORDS * chord and _norm(prob, t + mt) < _norm(
            prob, t - mt
        ):
            return j
    return None


def _norm(prob, v):
    return math.sqrt(max(prob.inner(v, v), 0.0))


def _vertex_at(prob, pts, j):
    """The vertex of the parabola ``g_f(s)`` through points ``j - 1, j, j + 1``."""
    s = _arclength(prob, pts[j - 1 : j + 2])
    a, b, c = np.polyfit(s, [q.p for q in pts[j - 1 : j + 2]], 2)
    return float(c - b * b / (4 * a)) if a != 0 else float(pts[j].p)


def _vertex(s, g):
    """Vertex ``g_f`` of the least-squares parabola ``g_f(s)`` through the points and its
    standard error from the fit's covariance (``nan`` through three points, which fit
    exactly): ``v = c0 - c1^2 / (4 c2)``, ``dv = (c1^2 / (4 c2^2), -c1 / (2 c2), 1)``;
    ``(nan, nan)`` for a straight line (no vertex)."""
    if len(s) > 3:
        c, cov = np.polyfit(s, g, 2, cov=True)
    else:
        c, cov = np.polyfit(s, g, 2), None
    c2, c1, c0 = c
    if c2 == 0:
        return math.nan, math.nan
    v = c0 - c1 * c1 / (4 * c2)
    if cov is None:
        return float(v), math.nan
    dv = np.array([c1 * c1 / (4 * c2 * c2), -c1 / (2 * c2), 1.0])
    return float(v), float(math.sqrt(max(0.0, dv @ cov @ dv)))


def _refined_turn(prob, pts, j, vertex):
    """:func:`_turn`'s vertex again from steps of an eighth of the bracket
    ``[s_{j-1}, s_{j+1}]``: the least-squares parabola ``g_f(s)`` through them, with its
    standard error (:func:`_vertex`); ``(vertex, nan)`` where the refinement fails. A parabola
    through the first, long steps (up to 1 % of the span) is off by up to 1e-5 of g_f. Steps
    much shorter than an eighth do not help: at a pitchfork the tangent stiffness is nearly
    singular along the branch, so the corrector's residual tolerance leaves the points'
    growth uncertain there (1e-6 to 2e-5 of g_f in the test of tests/test_state_family.py,
    depending on the CPU's rounding), and more, shorter steps only sample that noise: the
    standard error says how far the vertex is resolved."""
    a = pts[j - 1]
    s = _arclength(prob, pts[j - 1 : j + 2])
    h = (s[2] - s[0]) / 8
    prm = Params(ds=h, ds_max=h, ds_min=1e-3 * h, detect=False, max_steps=10)
    try:
        br = continuation(prob, a.u, a.p, prm, t0=a.tangent)
    except RuntimeError:
        return vertex, math.nan
    pp = np.array([q.p for q in br.points])
    ss = _arclength(prob, br.points)
    if len(pp) < 5 or not _turns(br.points):
        return vertex, math.nan
    v, err = _vertex(ss, pp)
    return (v, err) if math.isfinite(v) else (vertex, math.nan)
