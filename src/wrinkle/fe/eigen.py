"""Bifurcation points of the flat (homogeneous) path of the FE model.

On the flat path the tangent ``K(g_f)`` is assembled at the exact homogeneous state. A
bifurcation point is a ``g_f`` where ``K`` is singular. Each one is a root of the bordered
system's last unknown::

    [ K(g)  c ] [v]   [0]
    [ c^T   0 ] [s] = [1]          s(g) = 0  <=>  K(g) v = 0 with c^T v = 1,

where ``c`` picks the top-surface deflection weighted by ``cos(n pi X1/L)``; eliminating
``v`` gives ``s(g) = -1/(c^T K^-1 c)``, analytic through the root (``s ~ -lambda_n / (c.phi_n)^2``
for the eigenvalue ``lambda_n`` of the mode ``n``), from one symmetric factorisation of ``K``
per evaluation, which also gives the inertia.

The root is found by :func:`bracket_root` so that it cannot fail on rounding. Near the root
the computed sign of ``s`` is random within its noise (and differs between CPUs, thread
counts and solvers), so the inertia, not the sign, decides the bracket:

1. secant steps from the exact finite-model reference (:mod:`wrinkle.analytic.finite_depth`)
   until the evaluations hold a proven bracket (:func:`_proven_bracket`): two evaluations
   across which the number of negative eigenvalues of ``K`` grows (Sylvester inertia: an
   eigenvalue crosses zero between them; taken around the band where rounding flips the
   count), with ``s <= 0`` on the lower side and ``s >= 0`` on the upper side somewhere
   (``s`` rises through zero there: this mode's root, not another mode's crossing or a pole
   of ``s``). Where the secant would refine inside the noise band without such a bracket, it
   steps out by the band's width, doubling each time (within ``max_rel_step`` and the search
   window);
2. inside the bracket, each evaluation replaces the end whose inertia it shares, so the
   bracket stays proven whatever the sign of ``s``; the Illinois variant of regula falsi
   places the points (superlinear where ``s`` is clean), bisection whenever two steps have not
   halved the bracket (it always reaches the noise width);
3. a stopping rule from the arithmetic: the computed ``s`` carries a rounding noise of order
   ``delta_s = s^2 eps |v|^T |K| |v|`` (a perturbation ``|dK| <= eps |K|`` of the assembled
   tangent moves ``c^T v`` by ``v^T dK v``; the measured scatter is 0.3-0.9 of it at mesh
   level 3 and up to 2.9 at level 2, where assembly and pivoting add to it), so ``g`` is
   resolved to ``delta_g = delta_s / |ds/dg|``, with the slope taken from a chord whose ends
   differ by at least 100 noise estimates (:func:`_slope`; evaluated farther out where the
   search's own evaluations give none, :func:`_widen_for_slope`); the search stops once the bracket
   is narrower than ``2 delta_g`` (or 8 ulp of ``g``), or an evaluation lies inside the noise
   band (and not near a pole of ``s``, where the band widens as ``s^2``). The returned
   ``noise`` is that ``delta_g``: two machines (MKL code paths, SuperLU) agree to a few of it.

The count of negative pivots between and around the located points then proves that none was
missed (:func:`flat_bifurcations`). The mode is named from the surface profile of ``v``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.analytic.finite_depth import flat_path_spectrum
from wrinkle.bilayer import Bilayer
from wrinkle.fe.element import DEFAULT_DEGREE
from wrinkle.fe.linalg import factorise
from wrinkle.fe.model import BilayerModel
from wrinkle.prestate import nominal_strain
from wrinkle.rounding import EPS, quadratic_form_level


class EigenError(RuntimeError):
    pass


@dataclass
class FlatMode:
    g_f: float
    eps_f: float
    eps_s: float
    waves: float  # n/2: number of waves over the width (half-integers allowed)
    g_ref: float  # exact finite-model value for the same n
    profile: np.ndarray = field(repr=False)  # top-surface u2 of the eigenvector (max |.| = 1)

    def to_dict(self):
        return {
            "g_f": self.g_f,
            "eps_f": self.eps_f,
            "eps_s": self.eps_s,
            "waves": self.waves,
            "g_ref": self.g_ref,
        }


def _cos_pattern(model: BilayerModel, n):
    top = model.top_nodes()
    x = model.X[top, 0]
    c = np.zeros(model.ndof)
    c[model.node_dof[top, 1]] = np.cos(n * math.pi * x / model.length)
    return c / np.linalg.norm(c)


def name_waves(model: BilayerModel, u, m_max=None):
    """Number of waves of a surface profile: the dominant ``cos(m pi X1/L)``, ``waves = m/2``."""
    x, w = model.surface_profile(u)
    if m_max is None:
        m_max = max(4, (len(x) - 1) // 2)
    basis = np.cos(np.outer(x, np.arange(m_max + 1)) * math.pi / model.length)
    coef, *_ = np.linalg.lstsq(basis, w, rcond=None)
    return 0.5 * int(np.argmax(np.abs(coef)))


@dataclass
class BorderedValue:
    """One evaluation of the bordered function at ``g``: ``s``, its rounding noise, the
    number of negative eigenvalues of ``K`` and ``v = K^-1 c``."""

    g: float
    s: float
    noise: float
    negative: int
    v: np.ndarray = field(repr=False)


def _bordered(model, g, c) -> BorderedValue:
    """``s(g) = -1/(c^T K^-1 c)`` from one symmetric factorisation of ``K`` (see the module
    docstring for the noise estimate ``s^2 eps |v|^T |K| |v|``)."""
    K = model.tangent(model.flat_state(g), g)
    f = factorise(K)
    v = f.solve(c)
    s = -1.0 / (c @ v)
    noise = s * s * quadratic_form_level(K, v)
    return BorderedValue(float(g), float(s), float(noise), int(f.negative), v)


@dataclass
class FlatRoot:
    """A located flat-path bifurcation point: ``g`` and its null vector ``v`` (``c^T v``
    normalised away by the bordering), ``noise``: the resolution of ``g`` in this arithmetic
    (``delta_s / |ds/dg|``), ``bracket``: the final ``(g_lo, g_hi)`` across which the
    inertia grows (the computed ``s`` at its ends may have either sign within the noise),
    ``evaluations``: factorisations used."""

    g: float
    v: np.ndarray = field(repr=False)
    noise: float
    bracket: tuple
    evaluations: int


#: an evaluation between a bracket's sign evidence (``s`` of either sign) is rounding noise
#: while ``|s|`` exceeds the evidence's by at most this many of the evidence's noise estimates
#: (the measured scatter is 0.3-2.9 of the estimate); beyond, ``s`` has a pole there and the
#: bracket is refused
STRAY_NOISE = 1e3


@dataclass
class _Bracket:
    """A proven bracket of the root: ``a``, ``b`` (``a.g < b.g``) the nearest evaluations on
    either side of an inertia step (``b.negative > a.negative``: an eigenvalue crosses zero
    between them); ``p``, ``q`` the nearest with ``p.s <= 0 <= q.s``, ``p.s < q.s`` and the
    inertia of ``a`` and of ``b`` (the sign evidence that the crossing is this mode's root:
    ``s`` rises through zero there)."""

    a: BorderedValue
    b: BorderedValue
    p: BorderedValue
    q: BorderedValue


def _proven_bracket(seen) -> _Bracket | None:
    """The narrowest :class:`_Bracket` among the evaluations ``seen``, or ``None``.

    The inertia decides where the root lies. For each count ``k``, the evaluations with at
    most ``k`` negative eigenvalues lie below a crossing and those with more above it; near
    the crossing the factorisation's rounding can flip the count back and forth (the
    eigenvalue is known to its noise too), so the bracket is taken around that whole band:
    ``a`` the last evaluation with at most ``k`` below the first one with more, ``b`` the
    first with more above the last one with at most ``k``. The crossing is this mode's root
    when ``s`` rises through zero across it: some evaluation at or below ``a`` (with at most
    ``k``) has ``s <= 0`` and some at or above ``b`` (with more) ``s >= 0``. The evaluations
    between those two are rounding noise near the root (a search on the computed signs alone
    would end on a sign change of the noise); where one of them exceeds the evidence by far
    more than its noise (:data:`STRAY_NOISE`), ``s`` has a pole there, and the crossing is
    not taken."""
    pts = sorted(seen, key=lambda e: e.g)
    best = None
    for k in sorted({e.negative for e in pts})[:-1]:
        upper_g = [e.g for e in pts if e.negative > k]
        lower_g = [e.g for e in pts if e.negative <= k]
        first_up, last_low = min(upper_g), max(lower_g)
        below = [e for e in pts if e.negative <= k and e.g < first_up]
        above = [e for e in pts if e.negative > k and e.g > last_low]
        if not below or not above:
            continue
        a, b = below[-1], above[0]
        p = next((e for e in reversed(below) if e.s <= 0), None)
        q = next((e for e in above if e.s >= 0), None)
        if p is None or q is None or not q.s > p.s:
            continue
        # a stray's |s| measured against the evidence's noise, not its own: near a pole the
        # estimate grows as s^2 and would admit any |s|
        limit = max(abs(p.s), abs(q.s)) + STRAY_NOISE * max(p.noise, q.noise)
        if any(abs(e.s) > limit for e in pts if p.g < e.g < q.g):
            continue
        if best is None or b.g - a.g < best.b.g - best.a.g:
            best = _Bracket(a, b, p, q)
    return best


#: a slope ``ds/dg`` is taken from two evaluations whose ``s`` differ by at least this many
#: noise estimates: a scatter of ``k`` estimates then moves it by at most ``2 k / 100``
SLOPE_SPREAD = 100.0


def _chord(lower, upper):
    """``ds/dg`` of the narrowest pair ``lo`` in ``lower``, ``hi`` in ``upper`` (``lo.g <
    hi.g``) whose ``s`` differ by :data:`SLOPE_SPREAD` noise estimates, or ``None``."""
    best = None
    for lo in lower:
        for hi in upper:
            if hi.g > lo.g and hi.s - lo.s > SLOPE_SPREAD * max(lo.noise, hi.noise):
                if best is None or hi.g - lo.g < best[1].g - best[0].g:
                    best = (lo, hi)
    return None if best is None else (best[1].s - best[0].s) / (best[1].g - best[0].g)


def _reliable_slope(seen):
    """``ds/dg`` near the latest evaluations before a bracket exists: :func:`_chord` within
    the inertia of the latest one (no crossing between)."""
    run = [e for e in seen if e.negative == seen[-1].negative]
    return _chord(run, run)


def _slope(seen, br: _Bracket, fallback=None):
    """``ds/dg`` near the root: :func:`_chord` of an evaluation with the inertia of ``br.a``
    at or below it and one with that of ``br.b`` at or above it (no other crossing between);
    where no pair spans enough noise yet, ``fallback`` (``None`` without one)."""
    lower = [e for e in seen if e.g <= br.a.g and e.negative == br.a.negative]
    upper = [e for e in seen if e.g >= br.b.g and e.negative == br.b.negative]
    slope = _chord(lower, upper)
    return fallback if slope is None else slope


def _widen_for_slope(model, c, seen, br: _Bracket, window, tries=12):
    """Evaluate outward from the bracket (its width doubling on each side, inside ``window``)
    until a chord spans :data:`SLOPE_SPREAD` noise estimates (:func:`_slope`): where the
    search reached the root from within the noise band, the bracket's own evaluations give no
    slope free of the noise. Returns the slope; :class:`EigenError` if none is found."""
    w = max(br.b.g - br.a.g, 4 * EPS * abs(br.b.g))
    for _ in range(tries):
        slope = _slope(seen, br)
        if slope is not None:
            return slope
        lo, hi = max(br.a.g - w, window[0]), min(br.b.g + w, window[1])
        for g in (lo, hi):
            e = _bordered(model, g, c)
            seen.append(e)
        w *= 2
    slope = _slope(seen, br)
    if slope is None:
        raise EigenError(
            f"flat-path root in [{br.a.g:.15g}, {br.b.g:.15g}]: no slope of the bordered "
            f"function above its noise within {tries} widenings (noise {br.a.noise:.3g})"
        )
    return slope


def _root_found(n, g_guess, a, b, g, v, noise_g, evaluations):
    if b.negative <= a.negative:  # the invariant of the search: a guard, not a branch
        raise EigenError(
            f"n = {n} mode near g_f = {g_guess:.10g}: the bracket [{a.g:.15g}, {b.g:.15g}] "
            f"has no eigenvalue crossing (inertia {a.negative}, {b.negative})"
        )
    return FlatRoot(float(g), v, float(noise_g), (a.g, b.g), evaluations)


def _false_position(a_g, fa, b_g, fb):
    """Root of the chord through ``(a_g, fa)``, ``(b_g, fb)`` (the midpoint if it is flat)."""
    return (a_g * fb - b_g * fa) / (fb - fa) if fb != fa else 0.5 * (a_g + b_g)


SEARCH_WINDOW = (0.9, 1.5)  # the FE root is sought in [0.9, 1.5] x the exact finite model's


def _find_bracket(model, c, n, g_guess, maxit, max_rel_step, window):
    """Phase 1: secant steps from ``g_guess`` (bounded by ``max_rel_step`` and ``window``)
    until the evaluations hold a :func:`_proven_bracket`. Returns ``(bracket, evaluations)``,
    the evaluations a list of :class:`BorderedValue`."""
    g_min, g_max = window[0] * g_guess, window[1] * g_guess
    seen = [_bordered(model, g_guess, c), _bordered(model, g_guess * (1 + 1e-4), c)]
    x0, x1 = seen
    step_out = 0  # step-outs from points inside the noise band so far (each doubles h)
    for _ in range(maxit):
        found = _proven_bracket(seen)
        if found is not None:
            return found, seen
        step = x1.g - _false_position(x0.g, x0.s, x1.g, x1.s) if x1.s != x0.s else 1e-4 * x1.g
        step = max(-max_rel_step * abs(x1.g), min(max_rel_step * abs(x1.g), step))
        # the width in g of the noise band: from a chord that spans many noise estimates
        slope = _reliable_slope(seen)
        if slope is None:
            slope = abs(x1.s - x0.s) / abs(x1.g - x0.g) if x1.g != x0.g else 0.0
        band = 4 * x1.noise / slope if slope > 0 else 0.0
        near = min(abs(e.g - (x1.g - step)) for e in seen)
        if abs(x1.s) <= x1.noise or abs(step) <= 4 * EPS * abs(x1.g) or near <= band:
            # on the root within the noise without a bracket yet (the secant would refine the
            # noise): step out around the first such point by the noise in g, doubling each
            # time, at most max_rel_step and inside the window
            if step_out == 0:
                centre = x1.g
            h = max(band, 1e-12 * abs(centre)) * 2.0**step_out
            h = min(h, max_rel_step * abs(centre))
            step_out += 1
            lo, hi = max(centre - h, g_min), min(centre + h, g_max)
            seen += [_bordered(model, lo, c), _bordered(model, hi, c)]
            x0, x1 = seen[-2], seen[-1]
            continue
        g_next = x1.g - step
        if not g_min <= g_next <= g_max:
            if min(x0.g, x1.g) <= g_min or max(x0.g, x1.g) >= g_max:
                break  # the window's edge was evaluated already: no root inside
            g_next = min(max(g_next, g_min), g_max)
        x0, x1 = x1, _bordered(model, g_next, c)
        seen.append(x1)
    raise EigenError(
        f"no FE root of the n = {n} mode within [{window[0]:g}, {window[1]:g}] x the exact "
        f"finite-model g_f = {g_guess:.10g}: the bordered function rose through zero "
        f"nowhere an eigenvalue crosses zero ({len(seen)} evaluations, g_f in "
        f"[{min(e.g for e in seen):.10g}, {max(e.g for e in seen):.10g}]); a mode the mesh "
        f"does not resolve (mesh level {model.level}, width {model.length:.6g} h_f)?"
    )


def bracket_root(
    model: BilayerModel, n, g_guess, maxit=80, max_rel_step=0.05, window=SEARCH_WINDOW
) -> FlatRoot:
    """FE bifurcation growth near ``g_guess`` of the mode with ``n`` half-waves (module
    docstring: secant to a proven bracket, Illinois inside it, stop at the noise).

    The secant stays within ``window`` x ``g_guess``: the FE value lies above the exact
    finite-model value (a stiffer discretisation) by 1e-5..1e-2 on the meshes used; a mode the
    mesh cannot resolve has no root there, and that is an error, not a far-away root.

    Inside the bracket each evaluation replaces the end whose inertia it shares: the bracket
    stays proven whatever the computed sign of ``s`` (which is random within the noise near
    the root); ``s`` only places the next point (Illinois), and bisection takes over whenever
    that stalls, so the search always reaches the noise width."""
    c = _cos_pattern(model, n)
    found, seen = _find_bracket(model, c, n, g_guess, maxit, max_rel_step, window)
    a, b = found.a, found.b
    # Phase 2
    slope = _slope(seen, found)
    if slope is None:
        g_window = (window[0] * g_guess, window[1] * g_guess)
        slope = _widen_for_slope(model, c, seen, found, g_window)
    evaluations = len(seen)
    fa, fb = a.s, b.s
    side = 0  # Illinois: -1 after a moved, +1 after b moved; an end kept twice is halved
    width0, stalled = b.g - a.g, 0
    for _ in range(maxit):
        noise_g = max(a.noise, b.noise) / slope
        width = b.g - a.g
        if width <= max(2.0 * noise_g, 8 * EPS * abs(b.g)):
            break
        # bisection whenever regula falsi has not halved the bracket in two steps
        stalled = stalled + 1 if width > 0.5 * width0 else 0
        if stalled == 0:
            width0 = width
        x = _false_position(a.g, fa, b.g, fb)
        if stalled >= 2 or not a.g < x < b.g:
            x, stalled, width0 = 0.5 * (a.g + b.g), 0, width
        e = _bordered(model, x, c)
        seen.append(e)
        evaluations += 1
        # inside the noise band (and not near a pole, where the band widens as s^2): done,
        # once the bracket holds one crossing (with two, a pole of s lies between them)
        inside = (
            abs(e.s) <= e.noise
            and abs(e.s) <= max(abs(a.s), abs(b.s))
            and b.negative - a.negative == 1
        )
        if e.negative <= a.negative or (e.negative < b.negative and e.s < 0):
            # (a second crossing inside: either half is proven; the side of the pole between
            # the two crossings that e lies on, by its sign, keeps one of them)
            a, fa = e, e.s
            fb = 0.5 * fb if side == -1 else fb
            side = -1
        else:
            b, fb = e, e.s
            fa = 0.5 * fa if side == 1 else fa
            side = 1
        slope = _slope(seen, _Bracket(a, b, found.p, found.q), slope)
        if inside:
            return _root_found(n, g_guess, a, b, e.g, e.v, noise_g, evaluations)
    else:
        raise EigenError(
            f"n = {n} mode near g_f = {g_guess:.10g}: bracket [{a.g:.15g}, {b.g:.15g}] not "
            f"resolved in {maxit} steps (noise {a.noise:.3g}, {b.noise:.3g})"
        )
    near = a if abs(a.s) < abs(b.s) else b
    g = _false_position(a.g, a.s, b.g, b.s)
    if not a.g <= g <= b.g:  # the ends' signs are noise: the bracket's middle
        g = 0.5 * (a.g + b.g)
    return _root_found(n, g_guess, a, b, g, near.v, noise_g, evaluations)


def locate(model: BilayerModel, n, g_guess):
    """``(g, v)``: the FE bifurcation growth near ``g_guess`` of the mode with ``n`` half-waves
    and its null vector (:func:`bracket_root`)."""
    r = bracket_root(model, n, g_guess)
    return r.g, r.v


def inertia(model: BilayerModel, g):
    """Number of negative eigenvalues of the flat-path tangent at ``g``."""
    return factorise(model.tangent(model.flat_state(g), g)).negative


def flat_bifurcations(model: BilayerModel, count=5, check=True):
    """The first ``count`` bifurcation points of the flat path, sorted by ``g_f``."""
    ref = flat_path_spectrum(
        model.length,
        model.depth,
        model.bilayer,
        count=count + 3,
    )
    modes = []
    for g_ref, n in ref:
        g, v = locate(model, n, g_ref)
        x, w = model.surface_profile(v)
        modes.append(
            FlatMode(
                g_f=float(g),
                eps_f=float(nominal_strain(g)),
                eps_s=float(nominal_strain(model.growth_ratio * g)),
                waves=name_waves(model, v),
                g_ref=float(g_ref),
                profile=w / np.abs(w).max(),
            )
        )
    modes.sort(key=lambda m: m.g_f)
    modes = modes[:count]
    if check:
        gs = [m.g_f for m in modes]
        probes = [gs[0] * (1 - 1e-3)] + [
            0.5 * (a + b) for a, b in zip(gs[:-1], gs[1:], strict=True)
        ]
        for k, gp in enumerate(probes):
            neg = inertia(model, gp)
            if neg != k:
                raise EigenError(
                    f"inertia check failed: {neg} negative eigenvalues at g_f = {gp:.8g}, "
                    f"expected {k}: a bifurcation point was missed or duplicated"
                )
    return modes


def fe_eigen(bilayer: Bilayer, length, depth, modes=5, level=None, wavelength=None, degree=None):
    """CLI-level driver: model (mesh ``level``, element ``degree``; None: the defaults), its
    first ``modes`` flat-path points, the discretisation, dofs and run time."""
    from wrinkle.analytic.critical import local_minimum
    from wrinkle.fe.mesh import DEFAULT_LEVEL

    t0 = time.perf_counter()
    if wavelength is None:
        loc = local_minimum(bilayer)
        wavelength = 2 * math.pi / loc.kh if loc is not None else length / 4
        wavelength = min(wavelength, length)
    model = BilayerModel(
        bilayer,
        length,
        depth,
        wavelength,
        DEFAULT_LEVEL if level is None else level,
        degree=degree or DEFAULT_DEGREE,
    )
    pts = flat_bifurcations(model, modes)
    return {
        "mu_ratio": bilayer.mu_ratio,
        "growth_ratio": bilayer.growth_ratio,
        "nu": bilayer.nu,
        "length": length,
        "depth": depth,
        "modes": [p.to_dict() for p in pts],
        **model.identity,
        "dofs": model.ndof,
        "elements": len(model.mesh.conn),
        "runtime_s": time.perf_counter() - t0,
    }
