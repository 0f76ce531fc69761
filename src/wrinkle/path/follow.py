"""Following a branch in ``g_f``: the step settings of every follow of the path stage
(:class:`Steps`, one policy over the exploration's growth span) and the one way a stable
stretch is followed to its ends (:func:`follow_stable_stretch`, both ways:
:func:`stable_stretch`), used by the exploration (the states a tie's other child meets), the
multistability search (its states' stable ranges; past a turn, :func:`beyond_turn`, another
state) and the state families (a search's state on another discretisation).

A stretch is followed in chunks of :data:`CHUNK_STEPS` continuation steps up to
:data:`FOLLOW_STEPS`, with ``stop_at_instability``; it ends

- ``"limit"`` / ``"bifurcation"``: an eigenvalue of the tangent stiffness turns negative
  there (inertia), the point pinpointed by the continuation engine;
- ``"turn"``: the branch turns back in ``g_f`` while staying stable. That is a branch born at
  a supercritical pitchfork of another state, followed through the pitchfork onto its mirror
  image, where ``g_f(s)`` has a minimum (no eigenvalue crosses zero). The vertex of the
  parabola through the three points around the turn locates it (:func:`_refined_turn`). By
  symmetry ``g_f(s)`` is even in ``s`` about the pitchfork, so the vertex is off by O(ds^4).
  Followed on, the branch would trace the mirror image's stretch as well: the chunks stop
  there. A turn can also join two different stable sheets of one branch: at Fig 9's
  L = 6 L_crw (level 4) a state stable over 0.154955-0.154981 turns at 0.154955 onto the
  stable period-sextupling, stable to 0.1604. Either way the stretch of the state followed
  ends at the turn, and the sheet beyond is another state (the search classifies it:
  :func:`wrinkle.path.search.past_turns`);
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


@dataclass(frozen=True)
class Steps:
    """The step settings of the path stage's follows in ``g_f`` over the growth span
    ``[g_start, g_end]`` (width ``w``): the exploration's branches and every follow of a
    stable stretch (the exploration's, the state families') take their
    :class:`~wrinkle.continuation.engine.Params` from here; the search's continuations and
    the refinement of a turn (:func:`_refined_turn`) are set where they are. ``ds_factor``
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
    lost (None at a turn or without an end) and the ``branch`` followed."""

    g_f: float | None
    kind: str
    resolution: float
    event: object = None
    branch: Branch = field(default=None, repr=False)


@dataclass
class StableStretch:
    """A stable stretch followed both ways (:func:`stable_stretch`): its ``low`` and ``high``
    ends and its stable ``points`` in order of ``g_f``."""

    low: StretchEnd
    high: StretchEnd
    points: list = field(repr=False)

    @property
    def g_from(self) -> float:
        """The low end, else the lowest stable point reached."""
        return self.low.g_f if self.low.g_f is not None else float(self.points[0].p)

    @property
    def g_to(self) -> float:
        return self.high.g_f if self.high.g_f is not None else float(self.points[-1].p)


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
        and _turn(prob, out.points, vertex=False) is None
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
    pts = sorted(_stable_part(prob, low) + _stable_part(prob, high)[1:], key=lambda q: q.p)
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


def beyond_turn(prob, end: StretchEnd):
    """The stable point farthest past the turn that ends a followed stretch (``end``, kind
    ``"turn"``) that the follow reached, along the contiguous stable points after the turn's
    extreme point and before the next turn (the chunk that met the turn ran on; a sheet can be
    one step long); None where there is none (or the end is no turn). The sheet it lies on is
    another state: the followed state's mirror image, or another state of its branch. (A
    turn not followed here, as the one a sheet past a turn starts at, has no branch: None.)"""
    if end.kind != "turn" or end.branch is None:
        return None
    pts = end.branch.points
    j = _turn(prob, pts, vertex=False)
    nxt = _turn(prob, pts[j:], vertex=False)  # the next extreme point, from j on
    past = None
    for q in pts[j + 1 : len(pts) if nxt is None else j + nxt]:
        if not q.stable:
            break
        past = q
    return past


def stretch_past_turn(prob, g_turn, resolution, q, steps: Steps) -> StableStretch:
    """The stable stretch of the sheet past a turn at ``g_turn`` (vertex, with its standard
    error ``resolution``): from the turn, an end of it, through ``q`` (:func:`beyond_turn`),
    followed on the way the follow went there (``q``'s tangent) to its other end. Not
    followed back: a sheet as short as one step (at Fig 9's L = 6, 3e-5 of g_f) would be
    stepped over, and the follow would run on through the turn without seeing it."""
    far = follow_stable_stretch(prob, q.u, q.p, steps, t0=q.tangent)
    near = StretchEnd(float(g_turn), "turn", resolution)
    pts = sorted(_stable_part(prob, far), key=lambda p: p.p)
    g_far = far.g_f if far.g_f is not None else float(far.branch.points[-1].p)
    low, high = (near, far) if g_far >= g_turn else (far, near)
    return StableStretch(low, high, pts)


def stretch_end(prob, br) -> StretchEnd:
    """Where the stable stretch of ``br`` (followed from a stable point with
    ``stop_at_instability``) ends: a turn before the first loss of stability (the vertex
    refined, :func:`_refined_turn`), else that loss (pinpointed), else the branch's stop
    reason with ``g_f`` None."""
    ev = next((e for e in br.events if e.destabilising), None)
    stable = br.points if ev is None else br.points[: ev.index + 1]
    turn = _turn(prob, stable)
    if turn is not None and (ev is None or turn[0] < ev.index):
        vertex, resolution = _refined_turn(prob, stable, *turn)
        return StretchEnd(vertex, "turn", resolution, None, br)
    if ev is not None:
        return StretchEnd(float(ev.p), ev.kind, math.nan, ev, br)
    return StretchEnd(None, br.stop, math.nan, None, br)


def _stable_part(prob, end: StretchEnd):
    """The followed branch's stable points up to the end: at a turn, up to its vertex (the
    extreme point ``j`` where it lies before the vertex of the parabola ``g_f(s)`` through
    ``j - 1, j, j + 1``), not onto the mirror side."""
    pts = end.branch.points
    if end.kind == "turn":
        j = _turn(prob, pts, vertex=False)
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


def _turn(prob, pts, vertex=True):
    """The first turn of ``g_f`` along the points (index ``j`` of the extreme point) and the
    vertex of the parabola ``g_f(s)`` through points ``j - 1, j, j + 1``; None if none
    (``vertex`` False: ``j`` alone)."""
    p = np.array([q.p for q in pts])
    d = np.diff(p)
    j = next((i for i in range(1, len(d)) if d[i - 1] * d[i] < 0), None)
    if j is None or not vertex:
        return j
    s = _arclength(prob, pts[j - 1 : j + 2])
    a, b, c = np.polyfit(s, p[j - 1 : j + 2], 2)
    return j, float(c - b * b / (4 * a)) if a != 0 else float(p[j])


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
    if len(pp) < 5 or _turn(prob, br.points) is None:
        return vertex, math.nan
    v, err = _vertex(ss, pp)
    return (v, err) if math.isfinite(v) else (vertex, math.nan)
