"""Weakly nonlinear coefficient c1: literature limit, convergence, independent energies."""

import numpy as np
import pytest
from scipy.optimize import brentq

from wrinkle.analytic import critical as C
from wrinkle.analytic import finite_amplitude as FA
from wrinkle.analytic import weakly_nonlinear as W
from wrinkle.bilayer import Bilayer
from wrinkle.material import moduli, moduli3, moduli4

NU = 0.49
FINE = W.Resolution(p=10, n_film=3, n_sub=16, depth=50.0)


def _sign_change(nu, res=W.DEFAULT_RES):
    return brentq(lambda m: W.c1_coefficient(Bilayer(m, 1.0, nu), res).c1, 1.5, 2.2, xtol=1e-10)


def test_higher_material_derivatives_by_finite_differences():
    rng = np.random.default_rng(3)
    F = np.eye(2) + 0.2 * rng.standard_normal((2, 2))
    mu, lam = 1.1, 7.0
    h = 1e-5
    B, Cc = moduli3(F, mu, lam), moduli4(F, mu, lam)
    for c in range(4):
        dF = np.zeros(4)
        dF[c] = h
        dF = dF.reshape(2, 2)
        fdB = (moduli(F + dF, mu, lam) - moduli(F - dF, mu, lam)).reshape(4, 4) / (2 * h)
        fdC = (moduli3(F + dF, mu, lam) - moduli3(F - dF, mu, lam)) / (2 * h)
        np.testing.assert_allclose(B[:, :, c], fdB, rtol=1e-7, atol=1e-7 * np.abs(B).max())
        np.testing.assert_allclose(Cc[..., c], fdC, rtol=1e-7, atol=1e-7 * np.abs(Cc).max())
    # full symmetry of the derivative tensors
    np.testing.assert_allclose(B, B.transpose(1, 2, 0), atol=1e-12)
    np.testing.assert_allclose(Cc, Cc.transpose(3, 0, 1, 2), atol=1e-11)


def test_incompressible_limit_matches_cai_fu():
    # r_g = 1: the sign change tends to r_m = 0.57045 (Cai & Fu 1999) like (1 - 2 nu)
    nus = [0.499, 0.4999, 0.49999]
    mus = [_sign_change(nu) for nu in nus]
    d1, d2 = mus[0] - mus[1], mus[1] - mus[2]
    assert d1 > 0 and d2 > 0 and d1 / d2 == pytest.approx(10, rel=0.1)
    lim = mus[2] - d2 / 9
    assert 1 / lim == pytest.approx(0.57045, abs=5e-4)


def test_sign_change_at_paper_nu(paper_values):
    lo, hi = paper_values["weakly_nonlinear"][1]["plausible_range"]
    m = _sign_change(NU)
    assert lo <= m <= hi
    assert m == pytest.approx(_sign_change(NU, FINE), rel=1e-7)  # resolution-independent


@pytest.mark.parametrize("mu_ratio,rg", [(10.0, 1.0), (1.75, 1.0), (2.5, 2.0), (50.0, 0.5)])
def test_c1_converges_to_six_digits(mu_ratio, rg):
    a = W.c1_coefficient(Bilayer(mu_ratio, rg, NU))
    b = W.c1_coefficient(Bilayer(mu_ratio, rg, NU), FINE)
    assert a.c1 == pytest.approx(b.c1, rel=1e-6)
    # and the discrete critical growth converges to the exact Stroh root
    assert b.g_f_cr_discrete == pytest.approx(b.g_f_cr, rel=1e-8)


@pytest.mark.parametrize("mu_ratio", [10.0, 2.5])
def test_koiter_quartic_matches_finite_amplitude_energies(mu_ratio):
    r = W.c1_coefficient(Bilayer(mu_ratio, 1.0, NU))
    c4, ratios = FA.direct_C4(
        Bilayer(mu_ratio, 1.0, NU), r.kh_cr, r.g_f_cr, amplitudes=(0.03, 0.06, 0.09, 0.12), nh=4
    )
    assert c4 == pytest.approx(r.C4, rel=1e-4)  # four digits from an independent path
    assert ratios[0] == pytest.approx(c4, rel=0.01)  # E/A^4 already close at A = 0.03 h_f


def test_signs_and_normalisation():
    stiff = W.c1_coefficient(Bilayer(10.0, 1.0, NU))
    soft = W.c1_coefficient(Bilayer(1.5, 1.0, NU))
    assert stiff.supercritical and stiff.c1 > 0
    assert not soft.supercritical and soft.c1 < 0
    assert stiff.dE2_dg < 0
    assert "V2(h_f) = 1" in stiff.normalisation


def test_boundary_and_threshold_ordering():
    rc, rb = W.c1_boundary(2.5, NU), C.biot_threshold(2.5, NU)
    assert 0 < rc < rb  # sinusoidal mode critical on the boundary
    assert W.c1_coefficient(Bilayer(2.5, rc, NU)).c1 == pytest.approx(0.0, abs=1e-8)
    rc10, rb10 = W.c1_boundary(10.0, NU), C.biot_threshold(10.0, NU)
    assert rc10 > rb10  # above the transition: Biot mode critical there


@pytest.mark.parametrize(
    "mu_ratio,rg,nu",
    [(10.0, 1.0, 0.4999), (1.01, 1.0, NU), (1000.0, 1.0, NU), (10.0, 0.0, NU), (2.5, 0.0, NU)],
)
def test_extreme_cases(mu_ratio, rg, nu):
    r = W.c1_coefficient(Bilayer(mu_ratio, rg, nu))
    assert np.isfinite(r.c1)
    assert r.g_f_cr_discrete == pytest.approx(r.g_f_cr, rel=1e-7)
    assert r.c1 == pytest.approx(W.c1_coefficient(Bilayer(mu_ratio, rg, nu), FINE).c1, rel=1e-5)


def test_extreme_signs():
    assert (
        W.c1_coefficient(Bilayer(1.01, 1.0, NU)).c1 < 0
    )  # near-homogeneous: subcritical like Biot
    assert W.c1_coefficient(Bilayer(1000.0, 1.0, NU)).c1 > 0  # stiff film: supercritical


def test_no_local_minimum_is_a_clear_error():
    with pytest.raises(C.CriticalStateError, match="no local minimum"):
        W.c1_coefficient(Bilayer(2.5, 3.0, NU))


def test_coarse_resolution_is_refused():
    with pytest.raises(C.CriticalStateError, match="refine the resolution"):
        W.c1_coefficient(Bilayer(10.0, 1.0, NU), W.Resolution(p=2, n_film=1, n_sub=2, depth=10.0))
