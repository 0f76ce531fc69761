"""Newton's method for equilibrium ``R(u, g) = 0`` at fixed growth (sparse symmetric solves)."""

from __future__ import annotations

import numpy as np

from wrinkle.fe.linalg import factorise
from wrinkle.rounding import residual_level


class NewtonError(RuntimeError):
    pass


def newton(model, u0, g_f, tol=1e-10, maxit=25):
    """Equilibrium near ``u0``; returns ``(u, history of residual norms)``.

    Converged when ``|R| <= max(tol * max(1, |R(0)|), 2 eps || |K| |u| ||)`` (the second
    term: the rounding level of the residual, whose gradients are formed from ``|u|``);
    raises :class:`NewtonError` (with the history) otherwise, or if an element inverts
    (``det F <= 0``).
    """
    u = np.array(u0, dtype=float)
    hist = []
    scale = None
    for _ in range(maxit):
        out = model.evaluate(u, g_f)
        if out["min_det_F"] <= 0:
            raise NewtonError(f"element inversion (det F = {out['min_det_F']:.3g})")
        r = out["residual"]
        nr = float(np.linalg.norm(r))
        hist.append(nr)
        if scale is None:
            scale = max(1.0, nr)
        K = out["tangent"]
        if nr <= max(tol * scale, 2 * residual_level(K, u)):
            return u, hist
        u -= factorise(K).solve(r)
    raise NewtonError(f"Newton did not converge in {maxit} iterations: {hist}")
