"""Moving an FE state between discretisations: the nodal field of one mesh interpolated onto
another's free dofs, exactly where the target's elements contain the source's piecewise
polynomials (a refinement family's members start from one another's states)."""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp


def lagrange_rows(nodes, degree, at):
    """The matrix ``P`` with ``P @ f(nodes) = f(at)`` for every piecewise polynomial ``f`` of
    ``degree`` on the elements ``nodes[::degree]`` (continuous Lagrange, ``degree + 1`` nodes
    per element): sparse ``(len(at), len(nodes))``. A point outside ``[nodes[0], nodes[-1]]``
    gets its nearest element's polynomial.

    >>> x = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    >>> np.round(lagrange_rows(x, 2, np.array([0.25, 1.75])) @ x**2, 12)
    array([0.0625, 3.0625])
    """
    nodes, at = np.asarray(nodes, float), np.asarray(at, float)
    p = int(degree)
    if p < 1 or (nodes.size - 1) % p:
        raise ValueError(f"{nodes.size} nodes are not elements of degree {p}")
    edges = nodes[::p]
    e = np.clip(np.searchsorted(edges, at, side="right") - 1, 0, edges.size - 2)
    cols = p * e[:, None] + np.arange(p + 1)
    local = nodes[cols]
    basis = np.ones_like(local)
    for a in range(p + 1):
        for b in range(p + 1):
            if a != b:
                basis[:, a] *= (at - local[:, b]) / (local[:, a] - local[:, b])
    rows = np.repeat(np.arange(at.size), p + 1)
    return sp.csr_matrix((basis.ravel(), (rows, cols.ravel())), shape=(at.size, nodes.size))


def transfer(U, node_x, node_y, degree, model):
    """The free-dof displacement vector of ``model`` interpolating the nodal field ``U``
    (``(node_row, node_col, component)`` on the tensor grid ``node_y`` x ``node_x`` of a mesh
    of ``degree``): ``P_y U_c P_x^T`` per component (:func:`lagrange_rows`). The field is a
    tensor product of piecewise polynomials, so this is exact wherever ``model``'s elements
    contain it (the same element edges, a degree at least ``degree``). Constrained dofs are 0
    in both: the constraints sit on the domain's edges, where both meshes have nodes."""
    m = model.mesh
    U = np.asarray(U, float)
    if U.shape != (len(node_y), len(node_x), 2):
        raise ValueError(f"field of shape {U.shape} is not on a {len(node_y)} x {len(node_x)} grid")
    if not (
        math.isclose(node_x[-1], m.x[-1], rel_tol=1e-9)
        and math.isclose(node_y[0], m.y[0], rel_tol=1e-9)
        and math.isclose(node_y[-1], m.y[-1], rel_tol=1e-9)
    ):
        raise ValueError(
            f"the state's domain (width {node_x[-1]:.6g}, bottom {node_y[0]:.6g}) is not the "
            f"model's (width {m.x[-1]:.6g}, bottom {m.y[0]:.6g})"
        )
    Px = lagrange_rows(node_x, degree, m.x)
    Py = lagrange_rows(node_y, degree, m.y)
    out = np.stack([Py @ (Px @ U[:, :, c].T).T for c in range(2)], axis=-1)
    full = out.reshape(-1, 2)
    free = model.node_dof >= 0
    u = np.zeros(model.ndof)
    u[model.node_dof[free]] = full[free]
    return u
