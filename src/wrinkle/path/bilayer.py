"""The FE bilayer as a continuation :class:`~wrinkle.continuation.problem.Problem` in ``(u, g_f)``.

Unknowns are scaled, ``x = u/S`` with ``S`` the flat-state displacement per unit growth. The
arclength metric weighs the horizontal displacements ``u1`` (zero on the flat path, of the
order of the wrinkle amplitude on a wrinkled branch) by ``w1`` such that a sinusoidal wrinkle
of surface amplitude ``A_REF`` h_f has unit length: arclength then measures the wrinkle
amplitude and the growth alike. Without it the flat-state growth of the deep substrate
(``u2 ~ depth * strain`` at every node) swamps the wrinkle, and a large step along a weakly
curved wrinkled branch can land back on the flat path unnoticed. The stop check reports element
inversion (``det F <= 0`` at an integration point) and self-contact of the free surface (the
crease: the deformed surface polyline crosses itself or, at a sliding end, its mirror image).
The mirror symmetry ``X1 -> L - X1`` (``u1 -> -u1``) acts on the unknowns as a signed
permutation, used to recognise mirror-image branches.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from wrinkle.bilayer import Bilayer
from wrinkle.continuation.problem import Factorised, Problem, SolveError, Stop
from wrinkle.fe.linalg import FactorisationError
from wrinkle.fe.linalg import factorise as fe_factorise
from wrinkle.fe.model import BilayerModel
from wrinkle.rounding import residual_level

#: the stop kind of a branch that ends in self-contact of the free surface
CREASE = "crease"


class BilayerProblem(Problem):
    dp_step = 1e-6
    #: surface amplitude (h_f) of a wrinkle of unit arclength
    A_REF = 10.0

    def __init__(self, model: BilayerModel):
        self.model = model
        self.S = float(np.linalg.norm(model.flat_state(1.0))) or 1.0
        # the last model evaluation (x, g, outputs): the corrector asks for the residual, the
        # tangent and dR/dg at the same point; a tangent evaluation provides all three
        self._cache = (None, None, {})
        self._last_tangent = None  # |K| of a nearby point sets the residual's rounding level
        self._mirror = _mirror_map(model)
        self.weights = _arclength_weights(model, self.S, self.A_REF)

    def factorise(self, J):
        """The sparse tangent by the FE model's ``L D L^T`` with inertia (PARDISO, else
        SuperLU); its failures reach the engine as :class:`SolveError`."""
        try:
            f = fe_factorise(J)
        except FactorisationError as exc:
            raise SolveError(str(exc)) from exc
        return Factorised(solve=f.solve, negative=f.negative)

    def mirror(self, x):
        """The mirror image ``X1 -> L - X1`` of the state ``x``."""
        idx, sgn = self._mirror
        return sgn * np.asarray(x)[idx]

    def to_x(self, u):
        return np.asarray(u) / self.S

    def to_u(self, x):
        return np.asarray(x) * self.S

    def _evaluate(self, x, g, want_k):
        cx, cg, out = self._cache
        if cx is x and cg == g and (not want_k or "tangent" in out):
            return out
        out = self.model.evaluate(self.to_u(x), g, want_k=want_k)
        self._cache = (x, g, out)
        return out

    def residual(self, x, g):
        # an intermediate Newton iterate may invert an element (its Gauss points then add
        # nothing); a converged point that does is stopped at by check()
        return self._evaluate(x, g, False)["residual"]

    def dp(self, x, g):
        cx, cg, out = self._cache
        if cx is x and cg == g and "dresidual_dg" in out:
            return out["dresidual_dg"]
        return self.model.dresidual_dg(self.to_u(x), g)

    def jacobian(self, x, g):
        out = self._evaluate(x, g, True)
        if not out["min_det_F"] > 0:  # the kernels skip inverted points: K would be garbage
            raise SolveError(f"element inversion (det F = {out['min_det_F']:.3g})")
        K = self._last_tangent = out["tangent"]
        # K * S without scipy's copy of the index arrays (the model's pattern, shared)
        return sp.csr_matrix((K.data * self.S, K.indices, K.indptr), shape=K.shape)

    def residual_floor(self, x, g):
        """:func:`wrinkle.rounding.residual_level` with the last assembled tangent (the
        displacements reach ~200 h_f at depth)."""
        K = self._last_tangent
        if K is None:
            K = self._evaluate(x, g, True)["tangent"]
        return residual_level(K, self.to_u(x))

    def check(self, x, g):
        """Stop at element inversion (``det F <= 0`` at an integration point) or at a crease
        (:func:`self_contact`, stop kind :data:`CREASE`)."""
        jmin = self._evaluate(x, g, False)["min_det_F"]
        if not jmin > 0:
            return Stop("element inversion", f"element inversion (det F = {jmin:.3g})")
        contact = self_contact(self.model, self.to_u(x))
        return None if contact is None else Stop(CREASE, contact)

    def surface_amplitude(self, x, g, waves):
        """Amplitude of ``cos(2 pi waves X1/L)`` in the top deflection relative to the flat
        state (units of h_f): the ``A_s`` of the weakly nonlinear analysis."""
        m = self.model
        X1, w = m.surface_profile(self.to_u(x) - m.flat_state(g))
        c = np.cos(2 * math.pi * waves * X1 / m.length)
        return float((w @ c) / (c @ c))


def exploration_problem(bilayer: Bilayer, width_over_lcrw, depth_over_lcrw, level, degree):
    """``(local minimum, L_crw, model, problem)`` of a model ``width_over_lcrw`` by
    ``depth_over_lcrw`` critical wavelengths, ``L_crw`` from the exact local minimum; the
    explorations' model (``wrinkle path``, ``multistability``, ``convergence``)."""
    from wrinkle.analytic.critical import sinusoidal_minimum

    loc, Lc = sinusoidal_minimum(bilayer, "L_crw")
    model = BilayerModel(
        bilayer, width_over_lcrw * Lc, depth_over_lcrw * Lc, Lc, level, degree=degree
    )
    return loc, Lc, model, BilayerProblem(model)


def _arclength_weights(model: BilayerModel, S, a_ref):
    """``w = 1`` on ``u2`` dofs, ``w1`` on ``u1`` dofs with ``w1 |u1_A|^2 / S^2 = 1`` for the
    ``u1`` field of a wrinkle of surface amplitude ``a_ref`` (``sin(k X1) e^{k X2}`` decay
    below the interface, uniform in the film, ``k = 2 pi / wavelength``)."""
    X = model.X
    k = 2 * math.pi / model.wavelength
    u1 = a_ref * np.sin(k * X[:, 0]) * np.exp(k * np.minimum(X[:, 1], 0.0))
    free1 = model.node_dof[:, 0] >= 0
    c = float(np.linalg.norm(u1[free1])) / S
    w = np.ones(model.ndof)
    w[model.node_dof[free1, 0]] = 1.0 / c**2
    return w


def _mirror_map(model: BilayerModel):
    m = model.mesh
    nx = m.x.size
    nodes = np.arange(m.n_nodes)
    iy, ix = np.divmod(nodes, nx)
    mirror_node = iy * nx + (nx - 1 - ix)
    free = model.node_dof >= 0
    idx = np.empty(model.ndof, np.int64)
    sgn = np.empty(model.ndof)
    for c, s in ((0, -1.0), (1, 1.0)):
        ok = free[:, c]
        idx[model.node_dof[ok, c]] = model.node_dof[mirror_node[ok], c]
        sgn[model.node_dof[ok, c]] = s
    return idx, sgn


def self_contact(model: BilayerModel, u, gap=0.0):
    """``None``, or a message if the deformed free surface touches itself (the crease).

    The surface is the polyline through the top nodes (``p`` segments per element of degree
    ``p``). Contact is a crossing of two non-adjacent segments, or a surface point pushed
    through a sliding end (it then meets its mirror image across the end wall). ``gap``
    (units of h_f) also counts near-touching non-adjacent nodes as contact.
    """
    U = model.full_displacement(u)
    top = model.top_nodes()
    x = model.X[top, 0] + U[top, 0]
    y = model.X[top, 1] + U[top, 1]
    L = model.length
    out = np.flatnonzero((x < -1e-9 * L) | (x > L * (1 + 1e-9)))
    if out.size:
        X1 = model.X[top[out[0]], 0]
        return f"self-contact of the free surface (crease) at the end X1 = {X1:.4g}"
    # segment i: P_i -> P_{i+1}; test all pairs (i, j) with j >= i + 2
    px, py = x[:-1], y[:-1]
    dx, dy = np.diff(x), np.diff(y)
    n = dx.size
    i, j = np.triu_indices(n, k=2)
    den = dx[i] * dy[j] - dy[i] * dx[j]
    ok = np.abs(den) > 1e-300
    rx, ry = px[j] - px[i], py[j] - py[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (rx * dy[j] - ry * dx[j]) / den
        t = (rx * dy[i] - ry * dx[i]) / den
    hit = ok & (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
    if gap > 0:
        d = np.hypot(x[i] - x[j], y[i] - y[j])
        hit |= (j - i >= 3) & (d < gap)
    if hit.any():
        k = int(np.flatnonzero(hit)[0])
        return (
            "self-contact of the free surface (crease) at X1 = "
            f"{model.X[top[i[k]], 0]:.4g} and {model.X[top[j[k] + 1], 0]:.4g}"
        )
    return None
