"""The FE bilayer as a continuation :class:`~wrinkle.path.problem.Problem` in ``(u, g_f)``.

Unknowns are scaled, ``x = u/S`` with ``S`` the flat-state displacement per unit growth, so
that the arclength weighs displacement and growth alike. The stop check reports element
inversion (``det F <= 0`` at an integration point).
"""

from __future__ import annotations

import math

import numpy as np

from wrinkle.fe.model import BilayerModel
from wrinkle.path.problem import Problem


class BilayerProblem(Problem):
    dp_step = 1e-6

    def __init__(self, model: BilayerModel):
        self.model = model
        self.S = float(np.linalg.norm(model.flat_state(1.0))) or 1.0

    def to_x(self, u):
        return np.asarray(u) / self.S

    def to_u(self, x):
        return np.asarray(x) * self.S

    def residual(self, x, g):
        return self.model.residual(self.to_u(x), g)

    def dp(self, x, g):
        return self.model.dresidual_dg(self.to_u(x), g)

    def jacobian(self, x, g):
        return self.model.tangent(self.to_u(x), g) * self.S

    def check(self, x, g):
        jmin = self.model.evaluate(self.to_u(x), g, want_k=False)["min_det_F"]
        return None if jmin > 0 else f"element inversion (det F = {jmin:.3g})"

    def surface_amplitude(self, x, g, waves):
        """Amplitude of ``cos(2 pi waves X1/L)`` in the top deflection relative to the flat
        state (units of h_f): the ``A_s`` of the weakly nonlinear analysis."""
        m = self.model
        X1, w = m.surface_profile(self.to_u(x) - m.flat_state(g))
        c = np.cos(2 * math.pi * waves * X1 / m.length)
        return float((w @ c) / (c @ c))
