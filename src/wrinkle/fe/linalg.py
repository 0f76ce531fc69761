"""Sparse symmetric factorisation with inertia (number of negative eigenvalues).

MKL PARDISO's ``L D L^T`` where available (:mod:`wrinkle.fe.pardiso`, about 4x faster),
else, and for matrices on which PARDISO had to perturb pivots, SuperLU:
SuperLU in symmetric mode with ``diag_pivot_thresh = 0`` uses the same symmetric
fill-reducing ordering for rows and columns and never pivots off the diagonal, so
``P A P^T = L U`` with ``U = D L^T``: the signs of ``diag(U)`` are the signs of the pivots of
an ``L D L^T`` factorisation and, by Sylvester's law of inertia, count the negative
eigenvalues. The tests compare with dense ``eigvalsh``. A zero or tiny pivot (singular or
near-singular tangent) is reported, not hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


class FactorisationError(RuntimeError):
    pass


@dataclass
class Factor:
    lu: object
    negative: int  # number of negative eigenvalues
    min_abs_pivot: float

    def solve(self, b):
        return self.lu.solve(b)


def factorise(K):
    """Factorisation of the symmetric sparse ``K`` with ``solve(b)`` and ``negative``."""
    from wrinkle.fe import pardiso

    f = pardiso.factorise(K)
    if f is not None:
        return f
    return superlu(K)


def superlu(K) -> Factor:
    """SuperLU in symmetric mode (see the module docstring)."""
    K = sp.csc_matrix(K)
    try:
        lu = spla.splu(
            K, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
    except RuntimeError as exc:  # exactly singular
        raise FactorisationError(f"tangent is singular: {exc}") from exc
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise FactorisationError("SuperLU pivoted off the diagonal: inertia is not available")
    d = lu.U.diagonal()
    return Factor(lu=lu, negative=int(np.sum(d < 0)), min_abs_pivot=float(np.min(np.abs(d))))
