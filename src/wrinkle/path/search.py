"""Searches for stable states off the natural loading path: imperfection homotopy, deflation.

Imperfection: a small dead surface traction ``t2(X1) = -delta mu_s psi(X1)`` that presses dents
into the free surface, ``psi`` a sum of Gaussian bumps (width a quarter wavelength) at the dent
positions of a building-block pattern (:func:`dent_pattern`: dents every ``n`` wavelengths,
on or half a block off the ends). It plays the part of the paper's geometric imperfection
(Sec. 5.3: "localizing dents at positions where creases form"); like it, it couples to the
wrinkle at first order (a growth modulation of the film would not: in-plane growth couples to
the deflection only through the wrinkle's own curvature). For each pattern the search

1. loads the imperfect bilayer from flat (well below the first bifurcation point) to the target
   growth ``g*`` along its natural path, without branch switching: the nudging experiment;
2. removes the imperfection at fixed ``g*``: continuation in ``delta`` from ``delta0`` to 0
   (``delta`` turning back before 0 means the pattern exists only with the imperfection);
3. at ``delta = 0`` (the perfect bilayer) takes the inertia of the tangent stiffness and
   compares the state with those already known (the observable path's, earlier finds and
   their mirror images, by the deflection from the flat state);
4. follows every new stable state in ``g_f`` both ways (perfect bilayer) to the ends of its
   stable stretch (:func:`wrinkle.path.follow.stable_stretch`; an unstable one from the
   stable point nearest it on its branch): pinpointed losses of stability, or turns of the
   branch in ``g_f``, past which lies another state (:func:`past_turns`).

A new stable state is an equilibrium of the perfect system (residual 1e-10), stable by the
inertia and different from the observable path's state at the same growth: the natural loading
path does not reach it. Whether the imperfect loading lands on it (step 1 then 2 return it) is
the nudging result.

The second search, :func:`deflation_search`, needs no imperfection and no dent layout: deflated
Newton from the observable state's soft-mode perturbations, the known states made repellent;
its states are classified as in step 3-4, and :func:`cross_check` marks those both found.
"""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.continuation.engine import Params, continuation, solve_at
from wrinkle.continuation.problem import Problem
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import surface_amplitude
from wrinkle.path.follow import (
    Steps,
    beyond_turn,
    nearest_stable,
    stable_stretch,
    stretch_past_turn,
)
from wrinkle.path.patterns import (
    PAST_TURN,
    block_name,
    correlation,
    dent_patterns,
    dents,
    same_pattern,
    shape_label,
    surface_deflection,
)

logger = logging.getLogger(__name__)


def dent_load(prob: BilayerProblem, dents_at, width=0.25):
    """Nodal force vector (unknown space, units mu_s h_f) of the traction ``t2 = -psi(X1)``,
    ``psi = sum_j exp(-((X1 - x_j) / (width wavelength))^2)``, lumped on the surface nodes
    with trapezoidal weights: a unit imperfection pressing dents at ``x_j`` (wavelengths)."""
    m = prob.model
    top = m.top_nodes()
    X1 = m.X[top, 0]
    lam = m.wavelength
    psi = np.zeros_like(X1)
    for d in dents_at:
        psi += np.exp(-(((X1 - d * lam) / (width * lam)) ** 2))
    wts = np.zeros_like(X1)
    dx = np.diff(X1)
    wts[:-1] += 0.5 * dx
    wts[1:] += 0.5 * dx
    F = np.zeros(m.ndof)
    dof = m.node_dof[top, 1]
    ok = dof >= 0
    F[dof[ok]] = -(psi * wts)[ok]
    return F


class Imperfect(Problem):
    """The bilayer under a dead surface load ``delta F`` in ``(x, g_f)`` (``parameter="g"``)
    or in ``(x, delta)`` at fixed ``g_f`` (``parameter="delta"``):
    ``R(x) = R_perfect(x, g_f) - delta F``; the tangent is the perfect one."""

    def __init__(self, prob: BilayerProblem, F, delta=0.0, g=None, parameter="g"):
        self.prob, self.F, self.delta, self.g = prob, F, float(delta), g
        self.parameter = parameter
        self.weights = prob.weights
        self.model = prob.model

    def _args(self, p):
        return (p, self.delta) if self.parameter == "g" else (self.g, p)

    def residual(self, x, p):
        g, d = self._args(p)
        return self.prob.residual(x, g) - d * self.F

    def jacobian(self, x, p):
        return self.prob.jacobian(x, self._args(p)[0])

    def factorise(self, J):
        return self.prob.factorise(J)

    def dp(self, x, p):
        return self.prob.dp(x, p) if self.parameter == "g" else -self.F

    def check(self, x, p):
        return self.prob.check(x, self._args(p)[0])

    def residual_floor(self, x, p):
        return self.prob.residual_floor(x, self._args(p)[0])

    def to_u(self, x):
        return self.prob.to_u(x)

    def to_x(self, u):
        return self.prob.to_x(u)


@dataclass
class Turn:
    """A turn of a state's branch in ``g_f`` that ends its stable stretch: the vertex ``g_f``,
    its standard error ``resolution``, and ``past``, the stable point farthest past it that
    the follow reached (:func:`wrinkle.path.follow.beyond_turn`): another state's."""

    g_f: float
    resolution: float
    past: object = field(repr=False)


@dataclass
class Found:
    shape: str  # e.g. "dents every 3 at 1.5, 4.5", see shape_label
    g: float
    x: np.ndarray = field(repr=False)
    negative: int = 0
    new: bool = False
    same_as: str = ""
    corr_natural: float = 0.0  # correlation of the deflection with the observable state's
    corr_loaded: float = 0.0  # imperfect loading result vs the perfect state (nudging)
    delta_fold: float | None = None  # the homotopy folded here (no perfect state)
    dents: list = field(default_factory=list)
    blocks: list = field(default_factory=list)
    g_from: float = math.nan
    g_to: float = math.nan
    ends: tuple = ("", "")
    stretch: list = field(default_factory=list, repr=False)  # (g, amplitude) of the stretch
    surface: tuple = field(default=(None, None), repr=False)  # deformed surface x, y
    runtime_s: float = 0.0
    dents_imposed: list = field(default_factory=list)  # the imperfection's dents
    loaded_stable: bool = False  # the imperfect loading path stable throughout
    stable_elsewhere: bool = False  # unstable at g*, stable on a stretch of its branch
    stable_pattern: str = ""  # pattern on the stable stretch (new states only)
    method: str = "homotopy"  # what found it: "homotopy" (imperfection) or "deflation"
    also_found_by: str = ""  # the other method, where it found the same state too
    factorisations: int = 0  # of the deflated search that found it
    stretch_states: list = field(default_factory=list, repr=False)  # (g, x) on the stretch
    turns: list = field(default_factory=list, repr=False)  # Turn: where the stretch turns

    @property
    def name(self):
        return block_name(self.blocks)

    def summary(self) -> str:
        """One log line's worth: inertia, new or known, pattern, dents, stable range."""
        return (
            f"neg {self.negative}, {'new' if self.new else 'same as ' + self.same_as}, "
            f"{self.name} (dents {np.round(self.dents, 2).tolist()}), stable "
            f"{self.g_from:.5f}-{self.g_to:.5f}"
        )


def load_imperfect(prob: BilayerProblem, F, delta, g_start, g_goal, max_steps=300):
    """The natural path of the bilayer under the load imperfection ``delta F`` from flat at
    ``g_start`` to ``g_goal`` (no branch switching): ``(state at exactly g_goal or None,
    branch)``; the branch's points carry the inertia (stability along the loading)."""
    imp = Imperfect(prob, F, delta)
    span = g_goal - g_start
    prm = Params(
        ds=0.02 * span,
        ds_max=0.04 * span,
        ds_min=1e-12,
        p_max=g_goal,
        max_steps=max_steps,
        detect=False,
    )
    x0 = prob.to_x(prob.model.flat_state(g_start))
    try:
        br = continuation(imp, x0, g_start, prm)
    except RuntimeError:  # no equilibrium found from the flat state at g_start
        return None, None
    if br.points[-1].p < g_goal or len(br.points) < 2:
        return None, br
    a, b = br.points[-2], br.points[-1]
    x_pred = a.u + (b.u - a.u) * ((g_goal - a.p) / (b.p - a.p))
    out = solve_at(imp, x_pred, g_goal)
    return (None if out is None else out[0]), br


def remove_imperfection(prob, F, delta0, g, x):
    """Continuation in ``delta`` from ``delta0`` to 0 at fixed ``g``: ``(x at delta = 0, None)``
    or ``(None, smallest delta reached)`` if ``delta`` turns back first (a fold: no perfect
    state on this sheet)."""
    hom = Imperfect(prob, F, g=g, parameter="delta")
    # the engine's tolerance is relative to |dR/dp|: here |F| ~ 1, far below |dR/dg|, and
    # 1e-10 |F| sits at the residual's round-off floor; keep the loading path's absolute one
    tol = (
        1e-10 * max(1.0, float(np.linalg.norm(prob.dp(x, g)))) / max(1.0, float(np.linalg.norm(F)))
    )
    prm = Params(
        ds=0.1 * delta0,
        ds_max=0.25 * delta0,
        ds_min=1e-9 * delta0,
        p_min=0.0,
        max_steps=80,
        detect=False,
        newton_tol=tol,
    )
    try:
        br = continuation(hom, x, delta0, prm, direction=-1.0)
    except RuntimeError:  # Newton at (g, delta0) did not converge to the homotopy's tolerance
        return None, math.nan
    ps = br.p
    back = np.flatnonzero(np.diff(ps) > 0)
    if back.size:
        return None, float(ps[: back[0] + 1].min())
    if ps[-1] > 0.0 or len(br.points) < 2:
        return None, float(ps.min())
    # the last point went past delta = 0: interpolate to 0 and correct there
    a, b = br.points[-2], br.points[-1]
    x_pred = a.u + (b.u - a.u) * (a.p / (a.p - b.p))
    out = solve_at(hom, x_pred, 0.0, newton_tol=tol)
    return (None, float(ps.min())) if out is None else (out[0], None)


def classify(
    prob: BilayerProblem, f: Found, x0, known, g_range, on_path=None, w_nat=None, follow=None
):
    """Fill ``f`` from a state ``x0`` of the perfect bilayer at ``f.g``: its inertia, dents and
    pattern, the known state it equals (``known``: ``(label, x)``, a new state is appended),
    and for a new state its stable stretch in ``g_f`` within ``g_range`` (``follow(steps)``
    where given, else followed both ways from ``x0``) or, unstable at ``f.g``, the stretch
    where its branch restabilises (unless that is the observable path's, ``on_path(x, g)``);
    the deformed surface."""
    m = prob.model
    wl = m.wavelength
    g_star = f.g
    g_lo, g_hi = g_range
    f.x = x0
    f.negative = prob.factorise(prob.jacobian(x0, g_star)).negative
    w0 = surface_deflection(prob, x0, g_star)[1]
    f.corr_natural = correlation(w0, w_nat) if w_nat is not None else math.nan
    f.dents, f.blocks = dents(prob, x0, g_star, wl)
    for label, xk in known:
        rel = same_pattern(prob, x0, xk, g_star)
        if rel:
            f.same_as = label if rel == "identical" else f"mirror of {label}"
            break
    f.new = not f.same_as
    if f.new:
        known.append((f.shape, x0))
        steps = Steps(g_lo, g_hi)
        if f.negative == 0:
            st = follow(steps) if follow else stable_stretch(prob, x0, g_star, steps)
            f.stable_pattern = f.name
        else:  # unstable at g*: does its branch restabilise nearby?
            q = nearest_stable(prob, x0, g_star, steps)
            st = None if q is None else stable_stretch(prob, q.u, q.p, steps)
            mid = st.points[len(st.points) // 2] if st is not None and st.points else None
            if mid is not None and on_path is not None and on_path(mid.u, mid.p):
                f.same_as = "observable (where its branch is stable)"
                f.new, st = False, None
            if mid is not None and st is not None:
                f.stable_elsewhere = True
                f.stable_pattern = block_name(dents(prob, mid.u, mid.p, wl)[1])
        if st is not None and st.points:  # (the follow re-corrects its start: may be unstable)
            f.g_from, f.g_to = st.g_from, st.g_to
            f.ends = (st.low.kind, st.high.kind)
            f.stretch = [(p.p, surface_amplitude(prob, p.u, p.p)) for p in st.points]
            f.stretch_states = [(p.p, p.u) for p in st.points]
            f.turns = [
                Turn(e.g_f, e.resolution, q)
                for e in (st.low, st.high)
                if (q := beyond_turn(prob, e)) is not None
            ]
    U = m.full_displacement(prob.to_u(x0))
    top = m.top_nodes()
    f.surface = (m.X[top, 0] + U[top, 0], m.X[top, 1] + U[top, 1])
    return f


def past_turns(prob: BilayerProblem, finds, known_at, g_range, on_path=None):
    """The states past the turns that end the new finds' stable stretches. A stretch ends where
    its branch turns in ``g_f`` while stable (:mod:`wrinkle.path.follow`): the stable sheet
    beyond is another state, the find's own mirror image, a known state (past B1, the shifted
    wrinkle's branch turns onto the observable one) or a new state. Each is taken at the
    farthest stable point the follow reached past the turn (growth ``g``) and classified like
    any find (:func:`classify`: against ``known_at(g)``, the observable state first, and the
    finds of the same method continued to ``g`` along their stretches, with their mirror images;
    the other method's are for :func:`cross_check`); a new one's stretch starts at the turn and
    is followed on from that point to its other end
    (:func:`~wrinkle.path.follow.stretch_past_turn`). One level: a turn of such a state is an
    end of its stretch only. Returns the new :class:`Found` (the method of the find whose turn
    it lies past, shape ``"past the turn at g_f = ... of <its shape>"``, no dents imposed)."""
    out = []
    for f in [f for f in finds if f.new and f.turns]:
        for turn in f.turns:
            q = turn.past
            g = float(q.p)
            known = list(known_at(g))
            for h in [h for h in [*finds, *out] if h.method == f.method]:
                y = state_at(prob, h, g)
                # the find itself only as its mirror image: near its turn, Newton at fixed g
                # from its own stretch can land on the sheet past it
                if y is not None and (h is not f or same_pattern(prob, q.u, y, g) == "mirror"):
                    known.append((h.shape, y))
            w_nat = surface_deflection(prob, known[0][1], g)[1] if known else None
            c = Found(shape=f"{PAST_TURN} at g_f = {turn.g_f:.6f} of {f.shape}", g=g, x=q.u)
            c.method = f.method

            def past(steps, turn=turn):
                return stretch_past_turn(prob, turn.g_f, turn.resolution, turn.past, steps)

            out.append(classify(prob, c, q.u, known, g_range, on_path, w_nat, past))
    return out


def imperfection_search(
    prob: BilayerProblem,
    g_star,
    g_load,
    known,
    blocks=(3, 4, 5, 6, 7),
    delta=0.01,
    g_range=None,
    log=sys.stderr,
    on_path=None,
    layouts=(),
    only=None,
):
    """Run the search at target growth ``g_star`` over :func:`dent_patterns` of ``blocks``
    (``only``: the patterns of these indices into that list, in its order),
    loading from ``g_load``. ``known``: ``(label, x)`` states of the perfect bilayer at
    ``g_star`` (the observable path's first); ``g_range``: growth limits of the stable
    stretches; ``on_path(x, g)``: whether a state at another growth is the observable
    path's (a state unstable at ``g*`` whose branch is stable elsewhere may be it).
    ``layouts``: further dent positions (:func:`dent_patterns`). Returns ``[Found]``."""
    m = prob.model
    wl = m.wavelength
    n_waves = m.length / wl
    g_lo, g_hi = g_range or (g_load, 2 * g_star)
    known = list(known)
    x_nat = known[0][1] if known else None
    w_nat = surface_deflection(prob, x_nat, g_star)[1] if x_nat is not None else None
    finds = []
    patterns = dent_patterns(n_waves, blocks, layouts=layouts)
    for block, pos in [patterns[k] for k in (range(len(patterns)) if only is None else only)]:
        shape = shape_label(block, pos)
        t0 = time.perf_counter()
        F = dent_load(prob, pos)
        x_imp, br = load_imperfect(prob, F, delta, g_load, g_star)
        if x_imp is None:
            if log:
                logger.info(f"{shape}: the imperfect loading did not reach g* = {g_star:.5f}")
            continue
        x0, fold = remove_imperfection(prob, F, delta, g_star, x_imp)
        f = Found(shape=shape, g=g_star, x=x_imp if x0 is None else x0, delta_fold=fold)
        f.dents_imposed = list(pos)
        f.loaded_stable = bool(all(p.stable for p in br.points))
        if x0 is None:
            f.runtime_s = time.perf_counter() - t0
            finds.append(f)
            if log:
                logger.info(f"{shape}: no perfect state (homotopy ends at delta {fold:.3g})")
            continue
        f.corr_loaded = correlation(
            surface_deflection(prob, x_imp, g_star)[1], surface_deflection(prob, x0, g_star)[1]
        )
        classify(prob, f, x0, known, (g_lo, g_hi), on_path, w_nat)
        f.runtime_s = time.perf_counter() - t0
        finds.append(f)
        if log:
            logger.info(
                f"{shape}: loading {'stable' if f.loaded_stable else 'unstable'}; perfect "
                f"state {f.summary()}, corr natural {f.corr_natural:.3f}, {f.runtime_s:.0f} s"
            )
    return finds


def deflation_search(
    prob: BilayerProblem,
    g_values,
    known_at,
    g_range,
    on_path=None,
    modes=4,
    amplitudes=(0.5, 1.0),
    shifts=(1.0, 5.0),
    maxit=100,
    max_new=3,
    log=True,
    stats=None,
    group=(0, 1),
):
    """Stable states off the observable path by deflated Newton
    (:func:`~wrinkle.continuation.deflation.deflated_newton`), with no imperfection and no
    dent layout. At each growth ``g`` of ``g_values`` the known states ``known_at(g)``
    (``[(label, x)]``, the observable state ``x_o`` first) and their mirror images are
    deflated, as are the states found so far (at ``g``, or continued to ``g`` along their
    stable stretch); deflated searches start from ``x_o +- a v_j``, ``v_j`` the ``modes``
    softest eigenvectors of the tangent at ``x_o`` (unit arclength), for every ``a`` of
    ``amplitudes`` times ``w = |x_o - x_flat|`` (the wrinkle's size) and every deflation
    shift ``sigma`` of ``shifts`` times ``w^-2`` (the repulsion's reach about the wrinkle's
    own size); each search is repeated from its seed until it fails (at most ``max_new`` new
    states per seed). Which seed converges where is erratic (deflated Newton wanders; the
    seeds that fail are the most), so the union over the seeds is the result, and its cost
    is the number of searches. A Newton step is at most ``a``, a search abandoned once it is
    ``3 w`` from its seed (it has left the wrinkled states). ``group = (k, n)`` runs the
    ``k``-th of ``n`` groups of the seeds only (dealt round robin, in the order above), so
    that ``n`` jobs share one search: each deflates its own finds only, and a state two
    groups find is one state found twice (:func:`wrinkle.path.multistability.merge` marks
    the later "same as" the earlier). Every state found is classified
    like a homotopy's (:func:`classify`: inertia, dents, pattern, its stable stretch in
    ``g_f`` within ``g_range`` by arclength continuation both ways). Returns ``[Found]``
    with ``method = "deflation"`` and the seed in ``shape``; ``stats`` (a dict), if given,
    receives the cost: ``searches`` (deflated Newton runs), ``factorisations`` and ``ends``
    (how many searches stopped for each reason)."""
    from wrinkle.continuation.deflation import Deflation, deflated_newton

    k_group, n_groups = group
    if not (isinstance(n_groups, int) and n_groups >= 1 and 0 <= k_group < n_groups):
        raise ValueError(f"group: {group!r} is not (k, n) with 0 <= k < n")
    m = prob.model
    finds: list[Found] = []
    searches: list[int] = []  # factorisations per deflated Newton
    reasons: dict = {}  # why each deflated Newton stopped
    for g in g_values:
        known = list(known_at(g))
        if not known:
            if log:
                logger.info(f"deflation at g_f = {g:.5f}: no observable state there")
            continue
        x_o = known[0][1]
        flat = prob.to_x(m.flat_state(g))
        w = math.sqrt(max(prob.inner(x_o - flat, x_o - flat), 0.0))
        if not w > 0:
            raise ValueError(
                f"deflation at g_f = {g:.5f}: the observable state is flat there (the seeds and "
                "the deflation's scales are taken from its wrinkle)"
            )
        defl = Deflation(prob, power=2.0, images=lambda v: (v, prob.mirror(v)))
        for _, xk in known:
            defl.add(xk)
        for f in finds:  # earlier finds, continued to g along their stable stretch
            y = state_at(prob, f, g)
            if y is not None:
                known.append((f.shape, y))
                defl.add(y)
        w_nat = surface_deflection(prob, x_o, g)[1]
        fac = prob.factorise(prob.jacobian(x_o, g))
        V = np.asarray(fac.nulls(modes, len(x_o)))
        seeds = [
            (c, s_, j, sign)
            for c in shifts
            for s_ in amplitudes
            for j in range(V.shape[1])
            for sign in (1, -1)
        ][k_group::n_groups]
        for c, s_, j, sign in seeds:
            defl.shift = c * w**-2
            v = V[:, j] / math.sqrt(max(prob.inner(V[:, j], V[:, j]), 1e-300))
            a = s_ * w
            seed = x_o + sign * a * v
            for _ in range(max_new):
                t0 = time.perf_counter()
                res = deflated_newton(
                    prob,
                    seed,
                    g,
                    defl,
                    tol=1e-10,
                    maxit=maxit,
                    max_step=a,
                    max_distance=3 * w,
                )
                searches.append(res.factorisations)
                reasons[res.reason] = reasons.get(res.reason, 0) + 1
                if not res.converged:
                    break
                defl.add(res.u)
                f = Found(
                    shape=f"deflation, g_f = {g:.5f}, from the observable state "
                    f"{'+' if sign > 0 else '-'} {s_:g} w mode {j}, shift {c:g}",
                    g=g,
                    x=res.u,
                    method="deflation",
                    factorisations=res.factorisations,
                )
                classify(prob, f, res.u, known, g_range, on_path, w_nat)
                f.runtime_s = time.perf_counter() - t0
                finds.append(f)
                if log:
                    logger.info(
                        f"{f.shape}: {f.summary()}, {res.iterations} iterations, "
                        f"{f.runtime_s:.0f} s"
                    )
        if log:
            logger.info(
                f"deflation at g_f = {g:.5f}: {len(seeds)} seeds, {len(searches)} searches, "
                f"{sum(searches)} factorisations so far"
            )
    if stats is not None:
        stats.update(searches=len(searches), factorisations=int(sum(searches)), ends=reasons)
    return finds


def state_at(prob: BilayerProblem, f: Found, g, tol=1e-9):
    """``f``'s state at growth ``g``: itself at its own growth, else its stable stretch's
    nearest state corrected to ``g`` (None outside the stretch, or if Newton fails)."""
    if abs(f.g - g) <= tol * max(1.0, abs(g)):
        return f.x
    if not f.stretch_states or not (f.g_from - tol <= g <= f.g_to + tol):
        return None
    return corrected_nearest(prob, f.stretch_states, g)


def corrected_nearest(prob: BilayerProblem, states, g):
    """The equilibrium at growth ``g`` by Newton at fixed ``g`` from the nearest in ``g`` of
    ``states`` (``[(g_k, x_k)]``; ``x_k`` itself at ``g_k = g``), None if Newton fails."""
    gn, xn = min(states, key=lambda s: abs(s[0] - g))
    if gn == g:
        return xn
    y = solve_at(prob, xn, g)
    return None if y is None else y[0]


def cross_check(prob: BilayerProblem, finds):
    """Mark the new states that both methods found (``also_found_by`` on both): a deflation
    find equal (or mirror) to a homotopy find at its growth (the homotopy state at ``g*``, or
    continued along its stable stretch), or, for a find unstable there whose branch
    restabilises, the middle of its stable stretch equal to a homotopy state continued to
    that growth: the same stable state, reached from another point of its branch."""
    hom = [f for f in finds if f.method == "homotopy" and f.new]
    for f in finds:
        if f.method != "deflation" or not f.new:
            continue
        probes = [(f.g, f.x)]
        if f.stable_elsewhere and f.stretch_states:
            probes.append(f.stretch_states[len(f.stretch_states) // 2])
        for h in hom:
            if any(
                (y := state_at(prob, h, g)) is not None
                and same_pattern(prob, x, y, g, 1e-3) is not None
                for g, x in probes
            ):
                f.also_found_by, h.also_found_by = "homotopy", "deflation"
                break
