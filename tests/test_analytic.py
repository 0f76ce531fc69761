"""Exact bifurcation condition and critical states: closed forms, limits, mpmath, paper."""

import math

import numpy as np
import pytest

from wrinkle.analytic import critical as C
from wrinkle.analytic.stroh import biot_det, layer_coefficients
from wrinkle.bilayer import Bilayer
from wrinkle.material import lame_lambda
from wrinkle.prestate import nominal_strain

NU = 0.49


@pytest.mark.parametrize("g", [0.0, 0.1, 0.8, 2.0])
@pytest.mark.parametrize("nu", [0.3, 0.4999])
def test_neo_hookean_exponent_factorisation(g, nu):
    # r^2 = (T11 - T22)(Q22 - Q11) makes p^2 = Q22/T11 and Q11/T22 exact roots
    Q11, Q22, T11, T22, R12, R21, p1sq, p2sq = layer_coefficients(g, 1.0, lame_lambda(1, nu))
    r = R12 + R21
    assert r**2 == pytest.approx((T11 - T22) * (Q22 - Q11), rel=1e-12)
    for X in (p1sq, p2sq):
        assert T11 * T22 * X**2 + (r**2 - T11 * Q22 - T22 * Q11) * X + Q11 * Q22 == pytest.approx(
            0.0, abs=1e-9 * Q11 * Q22
        )


def test_biot_strain_paper_value(paper_values):
    row = next(e for e in paper_values["critical_state"] if "eps_cr" in e)
    eps = nominal_strain(C.biot_growth_substrate(NU))
    assert eps == pytest.approx(row["eps_cr"], abs=row["tol"])
    cs = C.critical_state(Bilayer(1.0, 1.0, NU))
    assert cs.mode == "biot" and cs.eps_f_cr == pytest.approx(eps, rel=1e-12)


def test_biot_strain_incompressible_limit():
    nus = [0.3, 0.45, 0.49, 0.499, 0.4999]
    eps = [nominal_strain(C.biot_growth_substrate(nu)) for nu in nus]
    assert all(np.diff(eps) < 0)  # monotone approach from above
    assert eps[-1] == pytest.approx(0.456311, abs=1e-5)  # Biot (1963), incompressible
    # the remaining gap shrinks ~ (1 - 2 nu)
    assert abs(eps[-2] - 0.456311) / abs(eps[-1] - 0.456311) == pytest.approx(10, rel=0.15)


def test_homogeneous_bilayer_root_is_kh_independent():
    khs = np.geomspace(1e-4, 50, 30)
    g = C.curve(khs, Bilayer(1.0, 1.0, NU))
    assert np.ptp(g) / g.mean() < 1e-12
    assert g[0] == pytest.approx(C.biot_growth_substrate(NU), rel=1e-12)


@pytest.mark.parametrize("mu_ratio,rg", [(2.5, 1.0), (10.0, 3.0), (1.5, 0.5), (50.0, 2.0)])
def test_kh_to_zero_is_biot(mu_ratio, rg):
    gb = C.biot_growth(rg, NU)
    assert C.lowest_root(0.0, Bilayer(mu_ratio, rg, NU)) == pytest.approx(gb, rel=1e-12)
    # continuous approach, error O(kh) or better
    e1 = abs(C.lowest_root(1e-4, Bilayer(mu_ratio, rg, NU)) - gb)
    e2 = abs(C.lowest_root(1e-5, Bilayer(mu_ratio, rg, NU)) - gb)
    assert e2 < e1 and e1 / e2 > 8  # at least first order in kh
    assert e2 < 1e-3 * gb


def test_biot_det_consistent_with_bilayer_at_kh_zero():
    lam = lame_lambda(0.4, NU)
    gs = C.biot_growth_substrate(NU)
    assert abs(biot_det(gs, 0.4, lam)) < 1e-12


@pytest.mark.parametrize(
    "mu_ratio,rg,kh",
    [(2.5, 1.0, 0.6), (10.0, 3.0, 0.3), (1.5, 0.5, 2.0), (50.0, 1.0, 0.05)],
)
def test_against_mpmath_reference(mu_ratio, rg, kh):
    mp_reference = pytest.importorskip("mp_reference")
    g = C.lowest_root(kh, Bilayer(mu_ratio, rg, NU))
    gm = float(mp_reference.root(g, kh, 1 / mu_ratio, rg, NU))
    assert g == pytest.approx(gm, rel=1e-8)


def test_lowest_root_not_missed_by_scan():
    # the default geometric scan (ratio 1.12) finds the same lowest root as a 1 % scan
    for mu_ratio, rg in [(1.01, 0.0), (2.5, 2.2), (1000.0, 1.0), (10.0, 50.0)]:
        for kh in (1e-4, 0.05, 0.5, 5.0, 50.0):
            a = C.lowest_root(kh, Bilayer(mu_ratio, rg, NU))
            b = C.lowest_root(kh, Bilayer(mu_ratio, rg, NU), ratio=1.01)
            assert (np.isnan(a) and np.isnan(b)) or a == pytest.approx(b, rel=1e-12)


@pytest.mark.parametrize("mu_ratio", [1.01, 1000.0])
@pytest.mark.parametrize("rg", [0.0, 1.0, 50.0])
@pytest.mark.parametrize("nu", [0.3, 0.4999])
def test_curve_is_finite_and_continuous(mu_ratio, rg, nu):
    khs = np.geomspace(1e-4, 50, 300)
    g = C.curve(khs, Bilayer(mu_ratio, rg, nu))
    fin = np.isfinite(g)
    # NaN only where no bifurcation exists below G_HI: thin film on an unstrained substrate
    if rg > 0:
        assert fin.all()
    else:
        assert fin[khs > 1e-2].all()
    gf, kf = g[fin], khs[fin]
    assert np.all(gf > 0)
    # no jumps (no spurious roots): |d ln g / d ln kh| stays bounded (a jump would give ~100)
    slope = np.abs(np.diff(np.log(gf)) / np.diff(np.log(kf)))
    assert slope.max() < 5.0


def test_unstrained_substrate_thin_film_needs_large_growth():
    # r_g = 0, kh -> 0: the leading term eps_f ~ r_m/kh of Eq. UniGrowApp drives g_f up
    g = [C.lowest_root(kh, Bilayer(1.01, 0.0, NU)) for kh in (1e-2, 1e-3, 1e-4)]
    assert g[0] < g[1] < g[2] and nominal_strain(g[2]) > 0.9


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_critical_state_over_nu(nu):
    cs = C.critical_state(Bilayer(10.0, 1.0, nu))
    assert cs.mode == "sinusoidal"
    assert 0.09 < cs.eps_f_cr < 0.13 and 0.4 < cs.kh_cr < 0.7


def test_critical_state_trend_in_nu():
    eps = [C.critical_state(Bilayer(10.0, 1.0, nu)).eps_f_cr for nu in (0.49, 0.499, 0.4999)]
    # converges geometrically as nu -> 0.5 (differences shrink by ~10)
    d1, d2 = eps[0] - eps[1], eps[1] - eps[2]
    assert d1 / d2 == pytest.approx(10, rel=0.2)


def test_extreme_stiffness_ratios():
    soft = C.critical_state(Bilayer(1.01, 1.0, NU))
    assert soft.mode == "sinusoidal" and soft.g_f_cr < soft.g_f_biot
    stiff = C.critical_state(Bilayer(1000.0, 1.0, NU))
    assert stiff.kh_cr == pytest.approx((3e-3) ** (1 / 3), rel=0.05)  # leading asymptotics


def test_extreme_growth_ratios():
    big = C.critical_state(Bilayer(10.0, 50.0, NU))
    assert big.mode == "biot"
    assert big.eps_s_cr == pytest.approx(nominal_strain(C.biot_growth_substrate(NU)), rel=1e-12)
    zero = C.critical_state(Bilayer(10.0, 0.0, NU))
    assert zero.mode == "sinusoidal" and zero.g_f_biot is None and zero.eps_s_cr == 0.0


def test_biot_thresholds(paper_values):
    for e in paper_values["critical_state"]:
        if "growth_ratio" in e and "mu_ratio" in e and "eps_cr" not in e and "tol" in e:
            thr = C.biot_threshold(e["mu_ratio"], NU)
            assert thr == pytest.approx(e["growth_ratio"], abs=e["tol"])
            # at the threshold the two minima are equal
            loc = C.local_minimum(Bilayer(e["mu_ratio"], thr, NU))
            assert loc.g_f == pytest.approx(C.biot_growth(thr, NU), rel=1e-9)


def test_fig5_local_minima(paper_values):
    e = next(x for x in paper_values["critical_state"] if "no_local_minimum_at_growth_ratio" in x)
    for rg in e["local_minimum_exists_at_growth_ratio"]:
        assert C.local_minimum(Bilayer(e["mu_ratio"], rg, NU)) is not None
    for rg in e["no_local_minimum_at_growth_ratio"]:
        assert C.local_minimum(Bilayer(e["mu_ratio"], rg, NU)) is None


def test_shortest_wavelength_near_paper(paper_values):
    e = next(x for x in paper_values["critical_state"] if "argmin_mu_ratio_of_L_crw" in x)
    mus = np.geomspace(1.5, 6, 25)
    L = [C.critical_state(Bilayer(m, 1.0, NU)).L_crw_over_hf for m in mus]
    assert mus[int(np.argmin(L))] == pytest.approx(e["argmin_mu_ratio_of_L_crw"], abs=e["tol"])


def test_local_minimum_is_stationary():
    loc = C.local_minimum(Bilayer(10.0, 1.0, NU))
    h = 1e-4 * loc.kh
    gm, gp = (C.lowest_root(loc.kh + s * h, Bilayer(10.0, 1.0, NU)) for s in (-1, 1))
    assert gm > loc.g_f and gp > loc.g_f
    assert abs(gp - gm) / (2 * h) < 1e-6  # dg/dkh = 0


def test_bad_parameters_raise():
    with pytest.raises(ValueError, match="mu_ratio"):
        C.critical_state(Bilayer(0.0, 1.0))
    with pytest.raises(ValueError, match="growth_ratio"):
        C.critical_state(Bilayer(2.0, -1.0))
    with pytest.raises(ValueError, match="nu"):
        C.critical_state(Bilayer(2.0, 1.0, 0.5))


def test_wavelength_definition():
    cs = C.critical_state(Bilayer(10.0, 1.0, NU))
    assert cs.L_crw_over_hf == pytest.approx(2 * math.pi / cs.kh_cr)


def test_nu_zero_is_computed_not_a_crash():
    """nu = 0 (lambda = 0): the Biot determinant's traction basis degenerates exactly at the
    Biot point (R12 = 0); before, the normalisation divided by zero there. The Biot growth is
    continuous in nu through 0 and equals sqrt(2 + sqrt 5) - 1 (the stretch (1+g)^2 = 2 + sqrt 5
    = phi^3, found numerically here to 1e-15); the local minimum and c1 are finite and
    continuous."""
    import math

    from wrinkle.analytic.critical import biot_growth_substrate, local_minimum
    from wrinkle.analytic.weakly_nonlinear import c1_coefficient

    g0 = biot_growth_substrate(0.0)
    assert g0 == pytest.approx(math.sqrt(2 + math.sqrt(5)) - 1, rel=1e-14)
    for nu in (-1e-6, 1e-6):
        assert biot_growth_substrate(nu) == pytest.approx(g0, rel=1e-8)
    a, b = local_minimum(Bilayer(10.0, 1.0, 0.0)), local_minimum(Bilayer(10.0, 1.0, 1e-6))
    assert a.g_f == pytest.approx(b.g_f, rel=1e-5)
    assert a.kh == pytest.approx(b.kh, rel=1e-5)
    c_a, c_b = (
        c1_coefficient(Bilayer(10.0, 1.0, 0.0)).c1,
        c1_coefficient(Bilayer(10.0, 1.0, 1e-6)).c1,
    )
    assert math.isfinite(c_a) and c_a == pytest.approx(c_b, rel=1e-4)
