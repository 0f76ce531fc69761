r"""Asymptotic expansions of the critical state for small ``r_m = mu_s/mu_f`` (paper Sec. 2.2).

Uniform growth (``r_g = 1``), expansion of the nominal strain (Eq. epsilonCrUniformGrowth)::

    eps_cr   = C r_m^(2/3) + D r_m + g4 r_m^(4/3) + g5 r_m^(5/3) + O(r_m^2)
    (kh)_cr  = g1 r_m^(1/3) + g2 r_m + g3 r_m^(4/3) + O(r_m^(5/3))

Differential growth, expansion of the film growth factor (Eq. GfcrDiffGrowth)::

    g_f,cr   = C r_m^(2/3) + D r_m + g4* r_m^(4/3) + g5* r_m^(5/3) + O(r_m^2)
    (kh)_cr  = g1 r_m^(1/3) + g2* r_m + g3* r_m^(4/3) + O(r_m^(5/3))

with ``C = 3^(2/3) (1-nu)^(4/3) / (6-8nu)^(2/3)`` and ``D = (1-nu)(2nu-1)/(4nu-3)``.
``order="first"`` keeps the leading term only; ``order="higher"`` keeps every printed term.
The two expansions agree to O(r_m) and differ from O(r_m^(4/3)) on exactly as
``g = eps/(1-eps)`` requires (tested). Coefficients are transcribed from the paper; the
incompressible forms (Eqs. UniGrowAppIncomp, app7) are kept separately so that the tests can
compare them with the ``nu -> 1/2`` limits. The printed ``+3/20 r_m`` of Eq. (app7) is *not*
the limit of ``g2`` (which gives ``-27/20``); the exact solver decides (verification report).
"""

from __future__ import annotations

import math

from wrinkle.bilayer import Bilayer
from wrinkle.prestate import growth_from_strain, nominal_strain


def _cbrt(x):
    return math.copysign(abs(x) ** (1.0 / 3.0), x)


def coef_C(nu):
    return 3.0 ** (2 / 3) * (1 - nu) ** (4 / 3) / (6 - 8 * nu) ** (2 / 3)


def coef_D(nu):
    return (1 - nu) * (2 * nu - 1) / (4 * nu - 3)


def coef_g1(nu):
    return 2 ** (2 / 3) * 3 ** (1 / 3) * _cbrt((nu - 1) ** 2 / (3 - 4 * nu))


def coef_g2(nu):
    return (-507 + 1400 * nu - 1064 * nu**2 - 544 * nu**3 + 960 * nu**4) / (60 * (3 - 4 * nu) ** 2)


def coef_g3(nu):
    num = (1 - 2 * nu) * (-25 + 80 * nu - 72 * nu**2 - 32 * nu**3 + 64 * nu**4)
    return num / (2 * 3 ** (2 / 3) * (3 - 4 * nu) ** 2 * _cbrt(8 * nu**2 - 14 * nu + 6))


def coef_g4(nu):
    num = (1 - nu) ** (2 / 3) * (240 * nu**4 + 16 * nu**3 - 199 * nu**2 + 160 * nu - 72)
    return num / (20 * 2 ** (1 / 3) * 3 ** (2 / 3) * (3 - 4 * nu) ** (7 / 3))


def coef_g5(nu):
    num = 128 * nu**6 - 256 * nu**5 - 20 * nu**4 + 434 * nu**3 - 431 * nu**2 + 167 * nu - 22
    return num / (2 * 2 ** (2 / 3) * 3 ** (1 / 3) * (3 - 4 * nu) ** (8 / 3) * (1 - nu) ** (2 / 3))


def coef_g2s(nu, rg):
    num = 15 * (16 * nu**3 - 8 * nu**2 - 1) * rg + 4 * (4 * nu - 3) * (
        60 * nu**3 - 4 * nu**2 - 62 * nu + 41
    )
    return num / (60 * (3 - 4 * nu) ** 2)


def coef_g3s(nu, rg):
    num = (1 - 2 * nu) * (
        (16 * nu**3 - 8 * nu**2 - 1) * rg + 8 * (8 * nu**4 - 6 * nu**3 - 8 * nu**2 + 10 * nu - 3)
    )
    return num / (2 * 2 ** (1 / 3) * 3 ** (2 / 3) * (3 - 4 * nu) ** (7 / 3) * (1 - nu) ** (1 / 3))


def coef_g4s(nu, rg):
    num = (1 - nu) ** (2 / 3) * (
        15 * (16 * nu**3 - 8 * nu**2 - 1) * rg
        + (4 * nu - 3) * (60 * nu**3 - 101 * nu**2 + 152 * nu - 71)
    )
    return num / (20 * 2 ** (1 / 3) * 3 ** (2 / 3) * (3 - 4 * nu) ** (7 / 3))


def coef_g5s(nu, rg):
    num = (16 * nu**4 - 88 * nu**3 + 124 * nu**2 - 79 * nu + 20) * rg + 2 * (1 - 2 * nu) * (
        4 * nu - 3
    ) * (8 * nu**3 - 3 * nu**2 - 2 * nu + 1)
    return num / (2 ** (5 / 3) * 3 ** (1 / 3) * (1 - nu) ** (-1 / 3) * (3 - 4 * nu) ** (8 / 3))


def _check(r_m, nu, order):
    if not r_m > 0:
        raise ValueError(f"r_m = mu_s/mu_f must be positive, got {r_m}")
    if not (-1.0 < nu < 0.5):
        raise ValueError(f"nu must lie in (-1, 0.5), got {nu}")
    if order not in ("first", "higher"):
        raise ValueError(f"order must be 'first' or 'higher', got {order!r}")


def uniform_eps_cr(r_m, nu=0.49, order="higher"):
    """``eps_cr`` for uniform growth (Eq. epsilonCrUniformGrowth)."""
    _check(r_m, nu, order)
    t = coef_C(nu) * r_m ** (2 / 3)
    if order == "higher":
        t += coef_D(nu) * r_m + coef_g4(nu) * r_m ** (4 / 3) + coef_g5(nu) * r_m ** (5 / 3)
    return t


def kh_cr(r_m, nu=0.49, order="higher", rg=1.0):
    """``(kh_f)_cr`` (Eq. khcrDiffGrowth; equals Eq. khUniformGrowthApp at ``rg = 1``)."""
    _check(r_m, nu, order)
    t = coef_g1(nu) * r_m ** (1 / 3)
    if order == "higher":
        t += coef_g2s(nu, rg) * r_m + coef_g3s(nu, rg) * r_m ** (4 / 3)
    return t


def diff_g_f_cr(r_m, rg, nu=0.49, order="higher"):
    """``g_f,cr`` for differential growth (Eq. GfcrDiffGrowth)."""
    _check(r_m, nu, order)
    t = coef_C(nu) * r_m ** (2 / 3)
    if order == "higher":
        t += (
            coef_D(nu) * r_m + coef_g4s(nu, rg) * r_m ** (4 / 3) + coef_g5s(nu, rg) * r_m ** (5 / 3)
        )
    return t


def incompressible_eps_cr(r_m, order="higher"):
    """Printed incompressible form (Eq. UniGrowAppIncomp)."""
    x = 3 * r_m
    t = 0.25 * x ** (2 / 3)
    if order == "higher":
        t += -33 / 160 * r_m * x ** (1 / 3) + x ** (5 / 3) / 24
    return t


def incompressible_kh_cr(r_m, order="higher"):
    """Printed incompressible form (Eq. app7): ``(3 r_m)^(1/3) + 3/20 r_m``."""
    t = (3 * r_m) ** (1 / 3)
    if order == "higher":
        t += 3 / 20 * r_m
    return t


def critical_asymptotic(bilayer: Bilayer, order="higher"):
    """Asymptotic ``eps_f_cr`` and ``kh_cr`` (the CLI's ``asymptotic`` verb).

    For ``growth_ratio == 1`` the strain expansion (uniform growth) is used; otherwise the
    ``g_f`` expansion, converted with ``eps = g/(1+g)``. ``formula`` names which.
    """
    if not bilayer.mu_ratio > 0:
        raise ValueError(f"mu_ratio must be positive, got {bilayer.mu_ratio}")
    if not bilayer.growth_ratio >= 0:
        raise ValueError(f"growth_ratio must be >= 0, got {bilayer.growth_ratio}")
    r_m = 1.0 / bilayer.mu_ratio
    if bilayer.growth_ratio == 1.0:
        eps = uniform_eps_cr(r_m, bilayer.nu, order)
        formula = "eps_cr expansion (uniform growth)"
    else:
        eps = nominal_strain(diff_g_f_cr(r_m, bilayer.growth_ratio, bilayer.nu, order))
        formula = "g_f,cr expansion (differential growth)"
    return {
        "eps_f_cr": eps,
        "g_f_cr": growth_from_strain(eps),
        "kh_cr": kh_cr(r_m, bilayer.nu, order, bilayer.growth_ratio),
        "formula": formula,
        "order": order,
    }
