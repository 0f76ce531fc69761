"""The flat-path root finder (wrinkle.fe.eigen.bracket_root) and the width minimiser's stencil
(wrinkle.fe.width.stencil_minimiser): stopping rules tied to the arithmetic, not to a fixed
tolerance."""

import math

import numpy as np
import pytest

import wrinkle.fe.eigen as eigen
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.fe.eigen import EigenError, bracket_root
from wrinkle.fe.model import BilayerModel
from wrinkle.fe.width import stencil_minimiser

NU = 0.49
# the width at which the fixed-1e-11 secant failed on an AVX-512 machine (issue 14)
HARD = (50.0, 20.0, 20.208961551305773)


def _hard_model(level=3):
    mu, rg, L = HARD
    return BilayerModel(mu, rg, L, 30 * L, L, NU, level), modal_growths(2, L, 30 * L, mu, rg, NU)[0]


def test_root_is_bracketed_by_an_inertia_step_and_resolved_to_its_noise():
    model, g_ref = _hard_model()
    r = bracket_root(model, 2, g_ref)
    lo, hi = r.bracket
    assert lo <= r.g <= hi
    assert eigen.inertia(model, lo) + 1 == eigen.inertia(model, hi)
    # the resolution is what the arithmetic gives near the Biot threshold: ~1e-10 relative
    assert 1e-13 < r.noise / r.g < 1e-9
    # resolved: either the bracket is down to the noise, or s at the root is inside its noise
    at_root = eigen._bordered(model, r.g, eigen._cos_pattern(model, 2))
    narrow = hi - lo <= max(2 * r.noise, 8 * np.finfo(float).eps * r.g) * (1 + 1e-12)
    assert narrow or abs(at_root.s) <= at_root.noise
    assert r.evaluations <= 15
    # exact finite model above it by the discretisation error of level 3 (2.4e-5 here)
    assert 0 < r.g / g_ref - 1 < 1e-4


def test_noise_estimate_bounds_the_observed_scatter():
    """Across 21 growths within 2e-9 of the root, ``s`` minus its linear fit stays below the
    estimated noise ``s^2 eps |v|^T |K| |v|`` (measured ratio 0.3-0.7 at level 3)."""
    model, g_ref = _hard_model()
    r = bracket_root(model, 2, g_ref)
    c = eigen._cos_pattern(model, 2)
    vals = [eigen._bordered(model, r.g * (1 + d), c) for d in np.linspace(-2e-9, 2e-9, 21)]
    g = np.array([v.g for v in vals])
    s = np.array([v.s for v in vals])
    fit = np.polyval(np.polyfit(g - r.g, s, 1), g - r.g)
    assert np.max(np.abs(s - fit)) <= np.median([v.noise for v in vals])


@pytest.mark.parametrize("amplify", [1e2, 1e4])
def test_converges_when_the_function_is_far_noisier(monkeypatch, amplify):
    """A bordered function ``amplify`` times noisier than the arithmetic's (noise estimate
    scaled with it): the search still ends, inside a proven bracket, within its own reported
    resolution of the clean root. A fixed relative step of 1e-11 could not be reached here."""
    model, g_ref = _hard_model(level=2)
    clean = bracket_root(model, 2, g_ref)
    rng = np.random.default_rng(7)
    bordered = eigen._bordered

    def noisy(model, g, c):
        e = bordered(model, g, c)
        e.noise *= amplify
        e.s += e.noise * rng.uniform(-1, 1)
        return e

    monkeypatch.setattr(eigen, "_bordered", noisy)
    r = bracket_root(model, 2, g_ref)
    assert r.noise > 10 * clean.noise
    assert abs(r.g - clean.g) <= 2 * r.noise + clean.noise
    lo, hi = r.bracket
    assert eigen.inertia(model, lo) < eigen.inertia(model, hi)


def test_no_root_near_the_guess_fails_with_a_specific_message(monkeypatch):
    model, g_ref = _hard_model(level=0)

    def never(model, g, c):
        return eigen.BorderedValue(g, 1.0 + g, 1e-16, 0, np.zeros(model.ndof))

    monkeypatch.setattr(eigen, "_bordered", never)
    with pytest.raises(EigenError, match="no bracket of the n = 2 mode"):
        bracket_root(model, 2, g_ref, maxit=10)


def test_stencil_minimiser_on_a_closed_form():
    """``f(x) = (x - a)^2 + b (x - a)^3 + noise``: minimiser ``a`` to the stated error."""
    a, b = 1.0123, 0.7
    rng = np.random.default_rng(3)
    noise = 1e-12

    def f(x):
        return (x - a) ** 2 + b * (x - a) ** 3 + noise * rng.uniform(-1, 1), noise

    for x0 in (a - 1e-3, a + 3e-3):  # Brent (xatol 1e-3) lands within the fine stencil
        x, err = stencil_minimiser(f, x0, 2.5e-3)
        assert abs(x - a) <= err
        assert err < 1e-6
    exact_cubic = stencil_minimiser(lambda x: ((x - a) ** 2 + b * (x - a) ** 3, 0.0), a, 2.5e-3)
    assert exact_cubic[0] == pytest.approx(a, abs=1e-13)  # a quartic fits a cubic exactly
    assert math.isfinite(exact_cubic[1])
