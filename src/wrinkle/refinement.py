r"""Extrapolation and error bar of a three-member refinement family (any stage).

Members coarse to fine with values ``x0, x1, x2`` of one quantity at refinement parameters
``r0, r1, r2``: the differences ``d1 = x1 - x0``, ``d2 = x2 - x1``, the contraction
``rho = d2/d1``, the observed algebraic order ``log|d1/d2| / log(r2/r1)``, and for
``0 < rho < 1`` (the asymptotic range) the Aitken value ``x2 - d2^2/(d2 - d1)`` (exact for
geometric convergence, as of a spectral or p family, and for an algebraic order at a constant
refinement ratio) with the error bar ``3 |x2 - x_extrapolated|`` (the safety factor of Roache's
grid convergence index for an order not confirmed by a fourth member); outside it the value is
``x2`` and the bar ``max(|d1|, |d2|)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SAFETY = 3.0  # factor on the extrapolation's correction (as the GCI's for an unconfirmed order)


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


def study_family(family, values, g_f, dofs, runtime) -> FamilyResult:
    """Aitken extrapolation and error bar of one three-member family (coarse to fine)."""
    x0, x1, x2 = g_f
    d1, d2 = x1 - x0, x2 - x1
    rho = d2 / d1 if d1 != 0 else math.nan
    r1, r2 = float(values[1]), float(values[2])
    order = math.log(abs(d1 / d2)) / math.log(r2 / r1) if d1 and d2 else math.inf
    asymptotic = bool(0.0 < rho < 1.0)
    if asymptotic:
        ext = x2 - d2 * d2 / (d2 - d1)
        bar = SAFETY * abs(x2 - ext)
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
