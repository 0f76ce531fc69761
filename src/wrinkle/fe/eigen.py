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

The root is found by :func:`bracket_root` so that it cannot fail on rounding:

1. secant steps from the exact finite-model reference (:mod:`wrinkle.analytic.finite_depth`)
   until two evaluations bracket a sign change of ``s`` across which the number of negative
   eigenvalues of ``K`` grows (Sylvester inertia: an eigenvalue crosses zero inside, so the
   sign change is a root and not a pole of ``s``);
2. the Illinois variant of regula falsi inside the bracket (superlinear, never leaves it), with
   a bisection whenever two steps have not halved the bracket;
3. a stopping rule from the arithmetic: the computed ``s`` carries a rounding noise
   ``delta_s = s^2 eps |v|^T |K| |v|`` (a perturbation ``|dK| <= eps |K|`` of the assembled
   tangent moves ``c^T v`` by ``v^T dK v``; the measured scatter is 0.1-0.7 of it), so ``g`` is
   resolved to ``delta_g = delta_s / |ds/dg|``, with the slope taken from a bracket whose ends
   lie well outside the noise; the search stops once the bracket is narrower than
   ``2 delta_g`` (or 8 ulp of ``g``), or an evaluation lies inside the noise band (and not near
   a pole of ``s``, where the band widens as ``s^2``). The returned ``noise`` is that
   ``delta_g``: two machines (MKL code paths, SuperLU) agree to about it.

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
    (``delta_s / |ds/dg|``), ``bracket``: the final ``(g_lo, g_hi)`` across which ``s``
    changes sign and the inertia grows, ``evaluations``: factorisations used."""

    g: float
    v: np.ndarray = field(repr=False)
    noise: float
    bracket: tuple
    evaluations: int


def _crossing(a: BorderedValue, b: BorderedValue):
    """Whether ``a``, ``b`` (``a.g < b.g``) bracket a root: ``s`` rises through zero (at a root
    ``s ~ -lambda_n / (c.phi_n)^2`` and ``lambda_n`` falls with growth; at a pole of ``s`` it
    falls) and at least one eigenvalue crosses zero between them."""
    return a.s <= 0 <= b.s and a.s < b.s and b.negative > a.negative


def _root_found(n, g_guess, a, b, g, v, noise_g, evaluations):
    if b.negative <= a.negative:
        raise EigenError(
            f"n = {n} mode near g_f = {g_guess:.10g}: the sign change of the bordered function "
            f"in [{a.g:.15g}, {b.g:.15g}] has no eigenvalue crossing (a pole, not a root)"
        )
    return FlatRoot(float(g), v, float(noise_g), (a.g, b.g), evaluations)


def _false_position(a_g, fa, b_g, fb):
    """Root of the chord through ``(a_g, fa)``, ``(b_g, fb)`` (the midpoint if it is flat)."""
    return (a_g * fb - b_g * fa) / (fb - fa) if fb != fa else 0.5 * (a_g + b_g)


SEARCH_WINDOW = (0.9, 1.5)  # the FE root is sought in [0.9, 1.5] x the exact finite model's


def _find_bracket(model, c, n, g_guess, maxit, max_rel_step, window):
    """Phase 1: secant steps from ``g_guess`` (bounded by ``max_rel_step`` and ``window``)
    until two neighbouring evaluations are a :func:`_crossing`. Returns ``(a, b, evaluations)``."""
    g_min, g_max = window[0] * g_guess, window[1] * g_guess
    seen = [_bordered(model, g_guess, c), _bordered(model, g_guess * (1 + 1e-4), c)]
    x0, x1 = seen
    step_out = 0  # step-outs from points inside the noise band so far (each doubles h)
    for _ in range(maxit):
        pts = sorted(seen, key=lambda e: e.g)
        pairs = [(a, b) for a, b in zip(pts[:-1], pts[1:], strict=True) if _crossing(a, b)]
        if pairs:
            a, b = min(pairs, key=lambda ab: ab[1].g - ab[0].g)
            return a, b, len(seen)
        step = x1.g - _false_position(x0.g, x0.s, x1.g, x1.s) if x1.s != x0.s else 1e-4 * x1.g
        step = max(-max_rel_step * abs(x1.g), min(max_rel_step * abs(x1.g), step))
        if abs(x1.s) <= x1.noise or abs(step) <= 4 * EPS * abs(x1.g):
            # on the root within the noise without a bracket yet: step out by the noise in g
            slope = abs(x1.s - x0.s) / abs(x1.g - x0.g) if x1.g != x0.g else 0.0
            h = max(4 * x1.noise / slope if slope > 0 else 0.0, 1e-12 * abs(x1.g))
            h *= 2.0**step_out
            step_out += 1
            seen += [_bordered(model, x1.g - h, c), _bordered(model, x1.g + h, c)]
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
    mesh cannot resolve has no root there, and that is an error, not a far-away root."""
    c = _cos_pattern(model, n)
    a, b, evaluations = _find_bracket(model, c, n, g_guess, maxit, max_rel_step, window)
    # Phase 2. ds/dg from the first bracket (its ends lie well outside the noise band in
    # practice), refreshed only from brackets whose ends still differ by far more than the noise
    slope = (b.s - a.s) / (b.g - a.g)
    fa, fb = a.s, b.s
    side = 0  # Illinois: -1 after a moved, +1 after b moved; an end kept twice is halved
    width0, stalled = b.g - a.g, 0
    for _ in range(maxit):
        noise_s = max(a.noise, b.noise)
        if b.s - a.s > 20 * noise_s:
            slope = (b.s - a.s) / (b.g - a.g)
        noise_g = noise_s / slope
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
        evaluations += 1
        # inside the noise band (and not near a pole, where |s| blows up): done
        if abs(e.s) <= e.noise and abs(e.s) <= max(-a.s, b.s):
            return _root_found(n, g_guess, a, b, e.g, e.v, noise_g, evaluations)
        if e.s < 0 or (e.s == 0 and e.negative == a.negative):
            a, fa = e, e.s
            fb = 0.5 * fb if side == -1 else fb
            side = -1
        else:
            b, fb = e, e.s
            fa = 0.5 * fa if side == 1 else fa
            side = 1
    else:
        raise EigenError(
            f"n = {n} mode near g_f = {g_guess:.10g}: bracket [{a.g:.15g}, {b.g:.15g}] not "
            f"resolved in {maxit} steps (noise {a.noise:.3g}, {b.noise:.3g})"
        )
    near = a if abs(a.s) < abs(b.s) else b
    g = _false_position(a.g, a.s, b.g, b.s)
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


def fe_eigen(bilayer: Bilayer, length, depth, modes=5, level=None, wavelength=None):
    """CLI-level driver: model, first ``modes`` flat-path points, dofs and run time."""
    from wrinkle.analytic.critical import local_minimum
    from wrinkle.fe.mesh import DEFAULT_LEVEL

    t0 = time.perf_counter()
    if wavelength is None:
        loc = local_minimum(bilayer)
        wavelength = 2 * math.pi / loc.kh if loc is not None else length / 4
        wavelength = min(wavelength, length)
    model = BilayerModel(
        bilayer, length, depth, wavelength, DEFAULT_LEVEL if level is None else level
    )
    pts = flat_bifurcations(model, modes)
    return {
        "mu_ratio": bilayer.mu_ratio,
        "growth_ratio": bilayer.growth_ratio,
        "nu": bilayer.nu,
        "length": length,
        "depth": depth,
        "modes": [p.to_dict() for p in pts],
        "dofs": model.ndof,
        "elements": len(model.mesh.conn),
        "runtime_s": time.perf_counter() - t0,
    }
