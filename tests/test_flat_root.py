"""The flat-path root finder (wrinkle.fe.eigen.bracket_root) and the width minimiser's stencil
(wrinkle.fe.width.stencil_minimiser): stopping rules tied to the arithmetic, not to a fixed
tolerance."""

import math
import os

import numpy as np
import pytest

import wrinkle.fe.eigen as eigen
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.bilayer import Bilayer
from wrinkle.fe.eigen import EigenError, bracket_root
from wrinkle.fe.model import BilayerModel
from wrinkle.fe.width import stencil_minimiser

NU = 0.49
# the width at which the fixed-1e-11 secant failed on an AVX-512 machine (issue 14)
HARD = (50.0, 20.0, 20.208961551305773)


def _hard_model(level=3):
    mu, rg, L = HARD
    return BilayerModel(Bilayer(mu, rg, NU), L, 30 * L, L, level), modal_growths(
        2, L, 30 * L, Bilayer(mu, rg, NU)
    )[0]


def test_root_is_bracketed_by_an_inertia_step_and_resolved_to_its_noise():
    model, g_ref = _hard_model()
    r = bracket_root(model, 2, g_ref)
    lo, hi = r.bracket
    assert lo <= r.g <= hi
    assert eigen.inertia(model, lo) + 1 == eigen.inertia(model, hi)
    # the resolution is what the arithmetic gives near the Biot threshold: 3.1e-10 relative
    # (measured scatter of s: 1e-10 relative in g)
    assert 1e-10 < r.noise / r.g < 1e-9
    # resolved: either the bracket is down to the noise, or s at the root is inside its noise
    at_root = eigen._bordered(model, r.g, eigen._cos_pattern(model, 2))
    narrow = hi - lo <= max(2 * r.noise, 8 * np.finfo(float).eps * r.g) * (1 + 1e-12)
    assert narrow or abs(at_root.s) <= at_root.noise
    assert r.evaluations <= 15
    # exact finite model above it by the discretisation error of level 3 (2.4e-5 here)
    assert 0 < r.g / g_ref - 1 < 1e-4


def _scatter_ratio(model, root, half_width=10):
    """This CPU's scatter of ``s`` in units of its noise estimate: the largest deviation from
    the linear fit over 41 growths within ``half_width`` resolutions of ``root.g``, over the
    median estimate ``s^2 eps |v|^T |K| |v|``."""
    c = eigen._cos_pattern(model, 2)
    vals = [
        eigen._bordered(model, root.g + d * root.noise, c)
        for d in np.linspace(-half_width, half_width, 41)
    ]
    g = np.array([v.g for v in vals]) - root.g
    s = np.array([v.s for v in vals])
    fit = np.polyval(np.polyfit(g, s, 1), g)
    return float(np.max(np.abs(s - fit)) / np.median([v.noise for v in vals]))


@pytest.mark.parametrize("level", [2, 3])
def test_noise_estimate_is_the_order_of_the_observed_scatter(level):
    """``s`` minus its linear fit near the root, in units of the estimated noise
    ``s^2 eps |v|^T |K| |v|``, is of order one: the estimate models the tangent as known to
    ``eps |K|``, while its assembly sums element terms larger than the assembled entries and
    the factorisation pivots, so the scatter can exceed it by a small factor (measured 0.88 at
    level 3 and 2.9 at level 2 on an AMD EPYC, 0.3-0.7 at level 3 on an AVX-512 Xeon). The
    search does not rely on it being a bound: the inertia proves the bracket
    (:func:`test_converges_when_the_function_is_far_noisier` with estimates up to 10 times too
    small)."""
    model, g_ref = _hard_model(level)
    ratio = _scatter_ratio(model, bracket_root(model, 2, g_ref))
    assert 0.1 <= ratio <= 4.0


#: seeds per noisy case: a CPU (MKL code path, thread count) changes the bordered values at
#: the rounding level, so the search takes another path; the seeds exercise such paths here
#: (``tests/test_code_paths.py`` reruns these tests under other code paths with fewer)
SEEDS = int(os.environ.get("WRINKLE_TEST_SEEDS", "200"))


def _assert_every_seed(n, attempt):
    """``attempt(seed)``: the searches' failed checks for one noise draw (a list of messages);
    an :class:`EigenError` counts as one. Fails listing the first five failed seeds."""
    failures = []
    for seed in range(n):
        try:
            failures += [f"seed {seed}: {m}" for m in attempt(seed)]
        except EigenError as err:
            failures.append(f"seed {seed}: {err}")
    assert not failures, f"{len(failures)} of {n} seeds: " + "; ".join(failures[:5])


def _noisy(bordered, amplify, under, rng, inertia_seen):
    """``bordered`` made ``amplify`` times noisier than the arithmetic's, its noise estimate
    scaled with it but ``under`` times too small (the scatter exceeds the estimate, so the
    signs of ``s`` near the root are random); ``inertia_seen`` records each evaluation's
    inertia (that of the true factorisation: the noise is added to ``s`` only)."""

    def noisy(model, g, c):
        e = bordered(model, g, c)
        inertia_seen[e.g] = e.negative
        e.noise *= amplify
        e.s += under * e.noise * rng.uniform(-1, 1)
        return e

    return noisy


@pytest.mark.parametrize(
    "amplify, under", [(1.0, 0.7), (1e2, 1.0), (1e4, 1.0), (1e2, 3.0), (1e4, 10.0)]
)
def test_converges_when_the_function_is_far_noisier(monkeypatch, amplify, under):
    """For every one of :data:`SEEDS` noise draws, a bordered function ``amplify`` times
    noisier than the arithmetic's with a noise estimate ``under`` times too small (``(1, 0.7)``:
    another CPU's rounding, at most the measured scatter): the search ends inside a bracket
    whose ends differ in inertia by one (proven), within ``(1 + under)`` amplified resolutions
    of the clean root (an ``s`` inside its estimated band
    is up to ``1 + under`` estimates from zero; a bracket stopped at two resolutions is within
    two), times 1.25 for the slope (its chord spans 100 noise estimates: a scatter of ``under``
    estimates moves it by at most ``2 under / 100``, and the band's curvature; measured
    distances 0.96-0.98 of the bound's ``1 + under`` at the worst seed), plus the clean
    arithmetic's own resolution (both roots carry it: ``2 (1 + rho)`` clean resolutions, ``rho``
    this CPU's measured scatter of ``s`` in noise estimates, :func:`_scatter_ratio`). The
    reported resolution is the amplified one to that slope (measured ratio 0.82-1.09).

    A fixed relative step of 1e-11 could not be reached here. On the search before issue 44
    (a bracket decided by the computed sign of ``s``), 0 / 58 / 56 / 120 / 171 of the 200 seeds
    failed these checks; 0 / 23 / 15 / 72 / 140 on the bracket alone: a sign change of the
    noise ended the search on an unproven bracket, or hid every bracket from the secant."""
    model, g_ref = _hard_model(level=2)
    clean = bracket_root(model, 2, g_ref)
    intrinsic = 2 * (1 + _scatter_ratio(model, clean)) * clean.noise
    resolution = amplify * clean.noise
    bordered = eigen._bordered

    def attempt(seed):
        seen = {}
        noisy = _noisy(bordered, amplify, under, np.random.default_rng(seed), seen)
        monkeypatch.setattr(eigen, "_bordered", noisy)
        r = bracket_root(model, 2, g_ref)
        lo, hi = r.bracket
        out = []
        if not (lo <= r.g <= hi and seen[lo] + 1 == seen[hi]):
            out.append(f"bracket [{lo!r}, {hi!r}] inertia {seen[lo]}, {seen[hi]}")
        if not 0.75 <= r.noise / resolution <= 1.33:
            out.append(f"resolution {r.noise:.3g}, amplified {resolution:.3g}")
        if not abs(r.g - clean.g) <= 1.25 * (1 + under) * resolution + intrinsic:
            out.append(f"|g - clean| = {abs(r.g - clean.g):.3g}")
        return out

    _assert_every_seed(SEEDS, attempt)


def _synthetic(root, pole, w=1.0):
    """``s = -lam / (w + R lam)``, ``lam = root - g`` (one eigenvalue crossing at ``root``; the
    other modes' ``R`` puts a pole of ``s`` at ``pole``), noise 1e-14 |s|^2."""

    def value(model, g, c):
        lam = root - g
        R = -w / (root - pole)
        s = -lam / (w + R * lam)
        return eigen.BorderedValue(g, s, 1e-14 * (1 + s * s), int(g > root), np.zeros(2))

    return value


def test_a_pole_of_the_bordered_function_is_not_taken_for_a_root(monkeypatch):
    model, _ = _hard_model(level=0)
    monkeypatch.setattr(eigen, "_bordered", _synthetic(root=1.0, pole=1.003))
    r = bracket_root(model, 2, 1.0025)  # started next to the pole
    assert r.g == pytest.approx(1.0, abs=1e-12)
    monkeypatch.setattr(eigen, "_bordered", _synthetic(root=1.0, pole=0.997))
    assert bracket_root(model, 2, 0.9975).g == pytest.approx(1.0, abs=1e-12)


#: (pole, start, resolution, under, flip) of the synthetic noisy cases: next to the pole at
#: 1e-8, and 5e-5 from the root at 2e-6 with the estimate right (with it 10 times too small
#: there, the only chord spanning 100 estimates reaches far enough to see the pole's curvature
#: and the reported resolution is off by up to 2x, while the root stays in its proven bracket)
SYNTHETIC_CASES = [
    (pole, start, 1e-8, under, flip)
    for pole, start in ((1.003, 1.0025), (0.997, 0.9975))
    for under, flip in ((1.0, 0.0), (10.0, 0.0), (1.0, 1.0))
] + [(1.003, 1.00005, 2e-6, 1.0, flip) for flip in (0.0, 1.0)]


@pytest.mark.parametrize("pole, start, resolution, under, flip", SYNTHETIC_CASES)
def test_a_noisy_function_next_to_a_pole_ends_on_the_root_for_every_seed(
    monkeypatch, pole, start, resolution, under, flip
):
    """The synthetic bordered function with a pole 3e-3 from its root, noise ``resolution``
    relative (``under`` times its estimate; ``ds/dg = 1`` at the root), started next to the
    pole, or (noise 2e-6) 5e-5 from the root, where the search's evaluations lie within 100
    noise estimates of it and the slope needs evaluations farther out, for ``5 SEEDS``
    seeds: the bracket holds the crossing and the root is within ``1.25 (1 + under)``
    resolutions of it (as in :func:`test_converges_when_the_function_is_far_noisier`), the
    reported resolution within 25 %, every evaluation inside the search window. ``flip``: the
    inertia is that of a growth moved by up to ``flip`` resolutions (the factorisation's
    rounding moves the crossing eigenvalue too), so the crossing is known to that band. On
    the search before issue 44, 137 / 132 / 735 / 744 of the 1000 seeds of the first two
    starts failed."""
    model, _ = _hard_model(level=0)
    clean = _synthetic(root=1.0, pole=pole)
    lo_win, hi_win = (w * start for w in eigen.SEARCH_WINDOW)

    def attempt(seed):
        rng = np.random.default_rng(seed)
        outside = []

        def noisy(model, g, c):
            e = clean(model, g, c)
            e.noise *= resolution / 1e-14
            e.s += under * e.noise * rng.uniform(-1, 1)
            e.negative = int(g + flip * resolution * rng.uniform(-1, 1) > 1.0)
            if not lo_win <= g <= hi_win:
                outside.append(g)
            return e

        monkeypatch.setattr(eigen, "_bordered", noisy)
        r = bracket_root(model, 2, start)
        lo, hi = r.bracket
        band = flip * resolution
        out = []
        if not (lo - band <= 1.0 <= hi + band and lo <= r.g <= hi):
            out.append(f"bracket [{lo!r}, {hi!r}], g {r.g!r}")
        if not 0.75 <= r.noise / resolution <= 1.33:
            out.append(f"resolution {r.noise:.3g}, not {resolution:g}")
        if not abs(r.g - 1.0) <= 1.25 * (1 + under) * resolution + band:
            out.append(f"|g - 1| = {abs(r.g - 1):.3g}")
        if outside:
            out.append(f"evaluated outside the window at {outside[0]!r}")
        return out

    _assert_every_seed(5 * SEEDS, attempt)


def test_no_root_near_the_guess_fails_with_a_specific_message(monkeypatch):
    model, g_ref = _hard_model(level=0)

    def never(model, g, c):
        return eigen.BorderedValue(g, 1.0 + g, 1e-16, 0, np.zeros(model.ndof))

    monkeypatch.setattr(eigen, "_bordered", never)
    with pytest.raises(EigenError, match="no FE root of the n = 2 mode"):
        bracket_root(model, 2, g_ref, maxit=10)


def test_stencil_minimiser_on_a_closed_form():
    """``f(x) = exp(k (x - a)) - k (x - a) + noise``: every derivative nonzero (the quartic's
    truncation shows), minimiser ``a``; the error bar covers the error and is not vacuous."""
    a, k = 1.0123, 20.0
    rng = np.random.default_rng(3)
    noise = 1e-12

    def f(x):
        return math.exp(k * (x - a)) - k * (x - a) + noise * rng.uniform(-1, 1), noise

    for x0 in (a - 1e-3, a + 3e-3):  # Brent (xatol 1e-3) lands within the fine stencil
        x, err = stencil_minimiser(f, x0, 2.5e-3)
        assert abs(x - a) <= err
        assert err < 1e-6
    exact = stencil_minimiser(lambda x: ((x - a) ** 2 + 0.7 * (x - a) ** 3, 0.0), a, 2.5e-3)
    assert exact[0] == pytest.approx(a, abs=1e-13)  # a quartic fits a cubic exactly
    assert exact[1] < 1e-12


@pytest.mark.parametrize(
    "mu, rg, nu, L_factor, level, tol",
    [
        (1.2, 1.0, NU, 1.0, 1, 5e-3),  # film barely stiffer than the substrate (measured 2.3e-3)
        (1000.0, 1.0, NU, 1.0, 1, 5e-3),  # very stiff film (2.7e-3)
        (10.0, 1.0, 0.4999, 1.0, 1, 2e-2),  # nearly incompressible: the coarse mesh locks (1.1e-2)
        (10.0, 1.0, 0.0, 1.0, 1, 5e-3),  # no Poisson effect, lambda = 0 (3.5e-4)
        (10.0, 0.0, NU, 1.0, 1, 5e-3),  # growth in the film only (1.4e-3)
        (10.0, 1.0, NU, 8.0, 1, 5e-3),  # kh -> 0: one wave over 8 L_crw (2.7e-4)
        (10.0, 1.0, NU, 0.5, 3, 2e-3),  # kh large: a wave 5.7 h_f long (5e-4; level 1: 2.1e-2)
    ],
)
def test_stiff_and_extreme_cases_are_bracketed_and_resolved(mu, rg, nu, L_factor, level, tol):
    """The root finder on the extremes: a bracket proven by the inertia, the FE value above the
    exact finite model's (the FE tangent is stiffer) by less than ``tol`` (the discretisation
    error of that mesh level, measured value beside each case), a resolution no coarser than
    1e-8 relative (measured 3e-13 to 2.3e-9, the largest at mu_f/mu_s = 1000)."""
    from wrinkle.analytic.critical import local_minimum

    loc = local_minimum(Bilayer(mu, rg, nu))
    L = L_factor * 2 * math.pi / loc.kh
    model = BilayerModel(Bilayer(mu, rg, nu), L, 30 * L, L, level)
    g_ref = modal_growths(2, L, 30 * L, Bilayer(mu, rg, nu))[0]
    r = bracket_root(model, 2, g_ref)
    lo, hi = r.bracket
    assert eigen.inertia(model, lo) < eigen.inertia(model, hi)
    assert 0 <= r.g / g_ref - 1 < tol
    assert r.noise / r.g < 1e-8


def test_a_mode_the_mesh_cannot_resolve_is_an_error_not_a_far_root():
    """A wave 1.4 h_f long (kh_f = 4.4): the exact finite model bifurcates at g_f = 0.836, the
    FE model has no crossing of that mode within [0.9, 1.5] of it (before the search window,
    the secant walked to g_f = 13.3, 16x the exact value, and returned it)."""
    from wrinkle.analytic.critical import local_minimum

    L = 0.125 * 2 * math.pi / local_minimum(Bilayer(10.0, 1.0, NU)).kh
    model = BilayerModel(Bilayer(10.0, 1.0, NU), L, 30 * L, L, 1)
    g_ref = modal_growths(2, L, 30 * L, Bilayer(10.0, 1.0, NU))[0]
    with pytest.raises(EigenError, match=r"no FE root of the n = 2 mode within \[0.9, 1.5\]"):
        bracket_root(model, 2, g_ref)
