r"""Pseudo-arclength continuation with inertia-based detection, pinpointing and switching.

Step: predictor ``(u, p) + ds t``; corrector Newton on ``R(u, p) = 0`` and the arclength
condition ``t_u.(u - u_pred) + t_p (p - p_pred) = 0``, solved by block elimination with one
factorisation of ``J`` per iteration (two solves: ``J a = -R``, ``J b = R_p``). The step
length adapts to the Newton count and to the angle between consecutive tangents; failed
steps are halved and retried.

Events: the number of negative eigenvalues of ``J`` (inertia of the symmetric factorisation)
is recorded at every accepted point, so several eigenvalues crossing in one step are not
missed. A change is a *limit point* if ``dp/ds`` changes sign, else a *bifurcation point*.
Pinpointing bisects on the inertia along the step, then converges by secant on
``s(l) = -1/(c^T J^{-1} c)`` (``c`` the approximate null vector) along the arclength to
``|dp| <= pin_tol |p|``. Branch switching predicts along the null vector ``phi`` (orthogonal
to the old tangent) and corrects with the constraint ``phi.(u - u*) = eps``; at a double or
near-double point the candidates ``phi1, phi2, (phi1 +- phi2)/sqrt 2`` (both signs) are tried
and duplicates (same point up to the sign of the amplitude) are dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wrinkle.path.problem import Problem, factorise


@dataclass
class Params:
    """Continuation settings (defaults suit O(1)-scaled problems)."""

    ds: float = 0.02  # initial step
    ds_min: float = 1e-7
    ds_max: float = 0.2
    newton_tol: float = 1e-10  # |R| relative to max(1, |R_p|)
    newton_maxit: int = 12
    newton_target: int = 4  # iterations for a neutral step-size update
    max_angle: float = 0.3  # rad between consecutive tangents
    max_steps: int = 400
    p_min: float = -np.inf
    p_max: float = np.inf
    pin_tol: float = 1e-10  # relative |dp| of pinpointed events
    detect: bool = True
    stop_at_instability: bool = False  # end the branch once a stable branch turns unstable


@dataclass
class Point:
    u: np.ndarray
    p: float
    negative: int  # negative eigenvalues of J
    tangent: np.ndarray = field(repr=False)

    @property
    def stable(self):
        return self.negative == 0


@dataclass
class Event:
    kind: str  # "bifurcation" | "limit"
    p: float
    u: np.ndarray = field(repr=False)
    negative_before: int
    negative_after: int
    null_vectors: list = field(repr=False, default_factory=list)
    index: int = 0  # accepted-point index after which it lies
    old_tangent: np.ndarray | None = field(repr=False, default=None)


@dataclass
class Branch:
    points: list
    events: list
    stop: str  # why the continuation ended

    @property
    def p(self):
        return np.array([pt.p for pt in self.points])


def _norm(u, p):
    return math.sqrt(float(u @ u) + p * p)


def tangent(problem: Problem, u, p, prev=None, fac=None):
    """Unit tangent ``(t_u, t_p)`` of the branch at ``(u, p)``, oriented like ``prev``."""
    fac = fac or factorise(problem.jacobian(u, p))
    b = fac.solve(problem.dp(u, p))
    tu, tp = -b, 1.0
    n = _norm(tu, tp)
    t = np.append(tu, tp) / n
    if prev is not None and t @ prev < 0:
        t = -t
    return t, fac


def correct(problem: Problem, u, p, t, prm: Params, anchor=None, fac0=None):
    """Corrector (see :func:`_correct`); a singular or failed factorisation (e.g. after an
    element inverted during the iteration) rejects the step instead of aborting."""
    from wrinkle.fe.linalg import FactorisationError

    try:
        return _correct(problem, u, p, t, prm, anchor, fac0)
    except (FactorisationError, FloatingPointError, np.linalg.LinAlgError):
        return None


def _correct(problem: Problem, u, p, t, prm: Params, anchor=None, fac0=None):
    """Newton on ``R = 0`` and the arclength condition through ``anchor = (u_pred, p_pred)``
    with normal ``t``. Returns ``(u, p, iterations, factorisation)`` or ``None``.

    With ``fac0`` (the factorisation at the previous point) the first iterations are chord
    (modified Newton) iterations reusing it, so a step costs one new factorisation, at the
    converged point, where it also gives the inertia and the tangent; if the chord
    iterations stall, fresh factorisations take over."""
    up, pp = (u.copy(), p) if anchor is None else anchor
    tu, tp = t[:-1], t[-1]
    u, p = u.copy(), float(p)
    chord = fac0 is not None
    fac = fac0
    prev = np.inf
    for it in range(prm.newton_maxit + (6 if chord else 0)):
        R = problem.residual(u, p)
        if not np.all(np.isfinite(R)):  # e.g. an element inverted: reject, never factorise NaN
            return None
        Rp = problem.dp(u, p)
        N = float(tu @ (u - up) + tp * (p - pp))
        scale = max(1.0, float(np.linalg.norm(Rp)))
        nr = float(np.linalg.norm(R))
        if nr <= prm.newton_tol * scale and abs(N) <= 1e-12:
            return u, p, it, factorise(problem.jacobian(u, p))
        if chord and (it >= 6 or nr > 0.5 * prev):
            chord = False  # slow contraction: switch to full Newton
        prev = nr
        if not chord:
            fac = factorise(problem.jacobian(u, p))
        a = fac.solve(-R)
        b = fac.solve(Rp)
        den = tp - tu @ b
        if den == 0 or not np.isfinite(den):
            return None
        dp = (-N - tu @ a) / den
        u = u + a - dp * b
        p = p + dp
        if not (np.all(np.isfinite(u)) and np.isfinite(p)):
            return None
    return None


def _step(problem, pt: Point, ds, prm, fac0=None):
    up = pt.u + ds * pt.tangent[:-1]
    pp = pt.p + ds * pt.tangent[-1]
    out = correct(problem, up, pp, pt.tangent, prm, anchor=(up, pp), fac0=fac0)
    if out is None:
        return None
    u, p, it, fac = out
    t, _ = tangent(problem, u, p, pt.tangent, fac)
    return Point(u=u, p=p, negative=fac.negative, tangent=t), it, fac


def _sigma(problem, u, p, c):
    fac = factorise(problem.jacobian(u, p))
    if fac.singular:
        return 0.0, c, fac.negative
    v = fac.solve(c)
    return -1.0 / float(c @ v), v, fac.negative


def _at(problem, a: Point, ds, prm):
    """Equilibrium at arclength ``ds`` from ``a`` (predictor along a's tangent)."""
    up = a.u + ds * a.tangent[:-1]
    pp = a.p + ds * a.tangent[-1]
    out = correct(problem, up, pp, a.tangent, prm, anchor=(up, pp))
    if out is None:
        raise RuntimeError("corrector failed while pinpointing")
    return out[0], out[1], out[3].negative


def pinpoint(problem, a: Point, b: Point, ds, prm: Params):
    """Locate the inertia change between accepted points ``a`` and ``b`` (arclength ``ds``)."""
    lo, hi = 0.0, ds
    n_lo = a.negative
    for _ in range(60):  # bisection on the inertia
        if abs(hi - lo) * (abs(a.tangent[-1]) + 1e-3) <= 1e-4 * max(1.0, abs(a.p)):
            break
        mid = 0.5 * (lo + hi)
        _, _, n = _at(problem, a, mid, prm)
        if n == n_lo:
            lo = mid
        else:
            hi = mid
    # approximate null vector at the bracket, then secant on sigma(l) to the root
    u, p, _ = _at(problem, a, 0.5 * (lo + hi), prm)
    c = factorise(problem.jacobian(u, p)).nulls(1, u.size)[:, 0]
    l0, l1 = lo, hi
    u0, p0, _ = _at(problem, a, l0, prm)
    u1, p1, _ = _at(problem, a, l1, prm)
    s0 = _sigma(problem, u0, p0, c)[0]
    s1 = _sigma(problem, u1, p1, c)[0]
    u2, p2 = (u0, p0) if abs(s0) < abs(s1) else (u1, p1)
    for _ in range(40):
        if s1 == 0.0 or s0 == 0.0:
            break
        if s1 == s0:
            break
        l2 = l1 - s1 * (l1 - l0) / (s1 - s0)
        u2, p2, _ = _at(problem, a, l2, prm)
        s2, v, _ = _sigma(problem, u2, p2, c)
        l0, s0, p0, l1, s1 = l1, s1, p1, l2, s2
        done = abs(p2 - p0) <= prm.pin_tol * max(1.0, abs(p2))
        p1 = p2
        if done:
            break
    u, p = u2, p2
    # null space: as many vectors as eigenvalues crossed
    k = max(1, abs(b.negative - a.negative))
    fac = factorise(problem.jacobian(u, p))
    X = fac.nulls(k, u.size)
    vecs = [X[:, j] / np.linalg.norm(X[:, j]) for j in range(k)]
    kind = "limit" if a.tangent[-1] * b.tangent[-1] < 0 else "bifurcation"
    return Event(
        kind=kind,
        p=float(p),
        u=u,
        negative_before=a.negative,
        negative_after=b.negative,
        null_vectors=vecs,
        old_tangent=a.tangent,
    )


def continuation(
    problem: Problem, u0, p0, prm: Params | None = None, direction=1.0, t0=None, progress=None
):
    """Follow the branch through ``(u0, p0)`` (corrected first) in ``direction`` of ``p``."""
    prm = prm or Params()
    if t0 is not None:  # a converged point with a known direction (e.g. after switching):
        # re-correcting at fixed p could fall back onto another branch at the same p
        u, p = np.asarray(u0, float), float(p0)
        fac = factorise(problem.jacobian(u, p))
        t = t0 / np.linalg.norm(t0)
    else:
        out = correct(problem, np.asarray(u0, float), p0, np.append(np.zeros(len(u0)), 1.0), prm)
        if out is None:
            raise RuntimeError("no equilibrium at the starting point")
        u, p, _, fac = out
        t, _ = tangent(problem, u, p, fac=fac)
        if t[-1] * direction < 0:
            t = -t
    pts = [Point(u=u, p=p, negative=fac.negative, tangent=t)]
    last_fac = fac
    events = []
    ds = prm.ds
    stop = "step budget"
    for _ in range(prm.max_steps):
        msg = problem.check(pts[-1].u, pts[-1].p)
        if msg:
            stop = msg
            break
        res = _step(problem, pts[-1], ds, prm, last_fac)
        if (
            res is None
            or math.acos(min(1.0, max(-1.0, res[0].tangent @ pts[-1].tangent))) > prm.max_angle
        ):
            ds *= 0.5
            if ds < prm.ds_min:
                stop = "step size underflow"
                break
            continue
        new, it, last_fac = res
        if prm.detect and new.negative != pts[-1].negative:
            events.append(pinpoint(problem, pts[-1], new, ds, prm))
            events[-1].index = len(pts) - 1
        pts.append(new)
        if (
            prm.stop_at_instability
            and events
            and events[-1].negative_before == 0
            and events[-1].negative_after > 0
        ):
            stop = "stability lost"
            break
        if progress is not None:
            progress(len(pts) - 1, new)
        if not (prm.p_min <= new.p <= prm.p_max):
            stop = "parameter limit"
            break
        ds = min(
            prm.ds_max,
            ds * (1.5 if it < prm.newton_target else 0.7 if it > prm.newton_target + 2 else 1.0),
        )
    return Branch(points=pts, events=events, stop=stop)


def switch(
    problem: Problem,
    ev: Event,
    prm: Params | None = None,
    eps=None,
    max_steps=50,
    progress=None,
    first_only=False,
):
    """Branches emanating from a bifurcation event: a list of :class:`Branch` (one per
    distinct direction ``+-phi``), each continued for ``max_steps``."""
    prm = prm or Params()
    eps = eps or 10 * prm.ds
    cands = list(ev.null_vectors)
    if ev.old_tangent is not None and np.linalg.norm(ev.old_tangent[:-1]) > 1e-12:
        # predictor orthogonal to the old branch's tangent
        tu = ev.old_tangent[:-1] / np.linalg.norm(ev.old_tangent[:-1])
        cands = [c - (c @ tu) * tu for c in cands]
        cands = [c / np.linalg.norm(c) for c in cands]
    if len(cands) >= 2:
        p1, p2 = cands[0], cands[1]
        cands += [(p1 + p2) / math.sqrt(2), (p1 - p2) / math.sqrt(2)]
    out = []
    for phi in cands:
        for sgn in (1.0, -1.0):
            t = np.append(sgn * phi, 0.0)
            up = ev.u + sgn * eps * phi
            res = correct(problem, up, ev.p, t, prm, anchor=(up, ev.p))
            if res is None:
                continue
            u, p, _, fac = res
            # a branch is new if its amplitude along phi is not a known one (up to sign)
            dup = any(
                np.linalg.norm(b.points[0].u - u) < 1e-6 * max(1, np.linalg.norm(u)) for b in out
            )
            if dup:
                continue
            tt, _ = tangent(problem, u, p, fac=fac)
            if tt[:-1] @ (u - ev.u) < 0:
                tt = -tt
            sub = Params(**{**prm.__dict__, "max_steps": max_steps})
            br = continuation(problem, u, p, sub, t0=tt, progress=progress)
            out.append(br)
            if first_only:
                return out
    return out
