r"""Extrapolation and error bar of a three-member refinement family (any stage).

Members coarse to fine with values ``x0, x1, x2`` of one quantity at refinement parameters
``r0, r1, r2``: the differences ``d1 = x1 - x0``, ``d2 = x2 - x1``, the contraction
``rho = d2/d1``, the observed algebraic order ``log|d1/d2| / log(r2/r1)``, and for
``0 < rho < 1`` (the asymptotic range) the Aitken value ``x2 - d2^2/(d2 - d1)`` (exact for
geometric convergence, as of a spectral or p family, and for an algebraic order at a constant
refinement ratio) with the error bar ``3 |x2 - x_extrapolated|`` (the safety factor of Roache's
grid convergence index for an order not confirmed by a fourth member); outside it the value is
``x2`` and the bar ``max(|d1|, |d2|)``.

A family of element degrees on one mesh (``last_change_floor``) gets at least
``rho_max / (1 - rho_max) |d2|`` as its bar, the remaining error of ``x2`` for any later
contraction up to :data:`P_CONTRACTION_MAX` = 1/4: the contraction of a p family rises with the
degree, so the Aitken value of three degrees assumes a convergence faster than the next degree
shows. Measured (the FE first loss after B1 at ``L = 2 L_crw``, the paper scene, rule
``bloch_fe``): the contraction of p = 3, 4, 5 is 0.013-0.057 and that of p = 4, 5, 6 0.074-0.15
at the same points, and at two of the four points (``mu_f/mu_s = 50, r_g = 1`` and
``10, 2.5``) the p = 3-5 value +- its Aitken bar and the p = 4-6 value +- its own do not overlap
(2.8e-6 apart against bars 9.3e-7 + 1.4e-6; 3.9e-7 against 1.7e-7 + 1.3e-7). 1/4 is 1.7x the
largest contraction measured with a fourth degree (0.15): an assumption beyond the data for
the next degree, checked where a fourth degree runs, in the ``p_bar`` rows of the report
(``wrinkle.verify.bloch``: the p = 3-5 triple at ``L = 2 L_crw``; the scene's other p families
have no fourth degree; the on-demand family ``p6`` checks the p family at one point). The
FE model's p families use it (``wrinkle.path.convergence``, ``wrinkle.verify.bloch``); the
Bloch cell's degree family (``wrinkle.bloch.convergence``) does not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SAFETY = 3.0  # factor on the extrapolation's correction (as the GCI's for an unconfirmed order)
P_CONTRACTION_MAX = 0.25  # a p family's later contractions, for its bar's floor


@dataclass
class FamilyResult:
    family: str
    values: tuple
    g_f: list
    dofs: list
    runtime_s: list
    ratio: float
    observed_order: float
    extrapolated: float
    error_bar: float  # absolute
    asymptotic: bool

    def to_dict(self):
        return self.__dict__.copy()


def study_family(family, values, g_f, dofs, runtime, last_change_floor=False) -> FamilyResult:
    """Aitken extrapolation and error bar of one three-member family (coarse to fine); with
    ``last_change_floor`` (a family of element degrees) the bar is at least
    ``|d2| rho_max / (1 - rho_max)`` (:data:`P_CONTRACTION_MAX`)."""
    x0, x1, x2 = g_f
    d1, d2 = x1 - x0, x2 - x1
    rho = d2 / d1 if d1 != 0 else math.nan
    r1, r2 = float(values[1]), float(values[2])
    order = math.log(abs(d1 / d2)) / math.log(r2 / r1) if d1 and d2 else math.inf
    asymptotic = bool(0.0 < rho < 1.0)
    if asymptotic:
        ext = x2 - d2 * d2 / (d2 - d1)
        bar = SAFETY * abs(x2 - ext)
        if last_change_floor:
            bar = max(bar, P_CONTRACTION_MAX / (1.0 - P_CONTRACTION_MAX) * abs(d2))
    else:
        ext = x2
        bar = max(abs(d1), abs(d2))
    return FamilyResult(
        family,
        tuple(values),
        list(g_f),
        list(dofs),
        list(runtime),
        rho,
        order,
        ext,
        bar,
        asymptotic,
    )
