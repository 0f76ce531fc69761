"""Asymptotic expansions: internal consistency, nu -> 0.5 limits, convergence to exact."""

import numpy as np
import pytest

from wrinkle.analytic import asymptotic as A
from wrinkle.analytic import critical as C
from wrinkle.bilayer import Bilayer
from wrinkle.prestate import nominal_strain

NUS = [0.0, 0.3, 0.45, 0.49]


@pytest.mark.parametrize("nu", NUS)
def test_uniform_and_differential_forms_agree_at_rg1(nu):
    c, d = A.coef_C(nu), A.coef_D(nu)
    assert A.coef_g2s(nu, 1.0) == pytest.approx(A.coef_g2(nu), rel=1e-13)
    assert A.coef_g3s(nu, 1.0) == pytest.approx(A.coef_g3(nu), rel=1e-12, abs=1e-15)
    # g = eps/(1 - eps) = eps + eps^2 + ...: r_m^(4/3) gains C^2, r_m^(5/3) gains 2 C D
    assert A.coef_g4s(nu, 1.0) == pytest.approx(A.coef_g4(nu) + c**2, rel=1e-12)
    assert A.coef_g5s(nu, 1.0) == pytest.approx(A.coef_g5(nu) + 2 * c * d, rel=1e-12)


def test_incompressible_strain_form_is_the_limit():
    nu = 0.5 - 1e-10
    for rm in (1e-3, 1e-2, 0.1):
        assert A.uniform_eps_cr(rm, nu) == pytest.approx(A.incompressible_eps_cr(rm), rel=1e-8)
    assert A.coef_g1(nu) == pytest.approx(3 ** (1 / 3), rel=1e-9)
    assert abs(A.coef_g3(nu)) < 1e-8


def test_printed_incompressible_kh_coefficient_is_inconsistent():
    # Eq. (app7) prints +3/20 r_m; the nu -> 0.5 limit of g2 is -27/20
    assert A.coef_g2(0.5 - 1e-12) == pytest.approx(-27 / 20, rel=1e-9)
    # and the exact solver sides with g2: (kh - g1 r_m^(1/3))/r_m -> g2 as r_m -> 0
    nu = 0.4999
    grid = np.geomspace(1e-4, 30, 60)
    vals = []
    for rm in (1e-4, 3e-4):
        loc = C.local_minimum(Bilayer(1 / rm, 1.0, nu), kh_grid=grid)
        vals.append((loc.kh - A.coef_g1(nu) * rm ** (1 / 3)) / rm)
    assert vals[0] == pytest.approx(A.coef_g2(nu), abs=0.03)
    assert abs(vals[0] - 3 / 20) > 1.4


@pytest.mark.parametrize("rg", [0.0, 1.0, 2.0])
def test_higher_order_converges_to_exact(rg):
    nu = 0.49
    grid = np.geomspace(1e-4, 30, 80)
    err_g, err_k = [], []
    rms = np.array([1e-2, 1e-3, 1e-4])
    for rm in rms:
        loc = C.local_minimum(Bilayer(1 / rm, rg, nu), kh_grid=grid)
        if rg == 1.0:
            err_g.append(abs(A.uniform_eps_cr(rm, nu) - nominal_strain(loc.g_f)))
        else:
            err_g.append(abs(A.diff_g_f_cr(rm, rg, nu) - loc.g_f))
        err_k.append(abs(A.kh_cr(rm, nu, "higher", rg) - loc.kh))
    slope_g = np.polyfit(np.log(rms), np.log(err_g), 1)[0]
    slope_k = np.polyfit(np.log(rms), np.log(err_k), 1)[0]
    assert slope_g == pytest.approx(2.0, abs=0.15)  # O(r_m^2) remainder
    assert slope_k > 1.5  # O(r_m^(5/3)) remainder
    # first order is worse everywhere
    e1 = abs(A.kh_cr(1e-2, nu, "first", rg) - C.local_minimum(Bilayer(100, rg, nu)).kh)
    assert e1 > 5 * err_k[0]


def test_cli_dict_and_bad_input():
    out = A.critical_asymptotic(Bilayer(10.0, 1.0, 0.49), "first")
    assert out["eps_f_cr"] == pytest.approx(A.coef_C(0.49) * 0.1 ** (2 / 3))
    with pytest.raises(ValueError, match="order"):
        A.critical_asymptotic(Bilayer(10.0, 1.0, 0.49), "third")
    with pytest.raises(ValueError, match="mu_ratio"):
        A.critical_asymptotic(Bilayer(-1.0, 1.0))
