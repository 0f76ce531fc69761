"""Rounding levels of computed quantities: what floating point can resolve, so that iterative
stops are tied to the arithmetic instead of fixed tolerances (``eps`` = double precision).

Both bounds treat the assembled matrix ``K`` (dense or scipy sparse) as known only to
``|dK| <= eps |K|`` entrywise, which covers the rounding of its assembly and of a backward
stable solve with it.
"""

from __future__ import annotations

import numpy as np

EPS = float(np.finfo(float).eps)


def residual_level(K, u) -> float:
    """``eps || |K| |u| ||``: the rounding level of a residual whose gradients are formed from
    the displacements ``u`` (they round by ``eps |u|``). The exact flat state's computed FE
    residual is 0.2-0.35 of it (levels 3-4, mu_f/mu_s 1.5-50)."""
    return EPS * float(np.linalg.norm(abs(K) @ np.abs(u)))


def quadratic_form_level(K, v) -> float:
    """``eps |v|^T |K| |v|``: how far ``|dK| <= eps |K|`` can move ``v^T K v`` (and hence a
    bordered system's ``c^T K^-1 c`` at ``v = K^-1 c``)."""
    a = np.abs(v)
    return EPS * float(a @ (abs(K) @ a))
