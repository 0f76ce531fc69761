"""The grown bilayer as a finite-element problem: residual, tangent and energy in ``(u, g_f)``.

Boundary conditions: ``u1 = 0`` at ``X1 = 0, L`` (sliding ends), ``u2 = 0`` at the bottom.
Film growth ``g_f``, substrate ``r_g g_f``. Unknowns are the free dofs only; the sparse pattern
of the tangent is computed once and the numba kernels fill its data array.

>>> from wrinkle.bilayer import Bilayer
>>> m = BilayerModel(Bilayer(10.0, 1.0), length=11.4, depth=30.0, wavelength=11.4, level=0)
>>> u0 = m.flat_state(0.1)
>>> bool(abs(m.residual(u0, 0.1)).max() < 1e-10)
True
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wrinkle.bilayer import Bilayer
from wrinkle.fe.element import DEFAULT_DEGREE, check_degree, reference_element
from wrinkle.fe.families import identity
from wrinkle.fe.kernels import element_blocks, element_dr_dg, scatter_add, scatter_vec
from wrinkle.fe.mesh import DEFAULT_LEVEL, bilayer_mesh
from wrinkle.material import lame_lambda
from wrinkle.prestate import vertical_elastic_stretch


class BilayerModel:
    def __init__(
        self,
        bilayer: Bilayer,
        length,
        depth,
        wavelength=None,
        level=DEFAULT_LEVEL,
        degree=DEFAULT_DEGREE,
    ):
        self.bilayer = bilayer
        self.length, self.depth = float(length), float(depth)
        self.level = level
        self.degree = check_degree(degree)
        self.wavelength = float(wavelength or length)
        self.mesh = bilayer_mesh(length, depth, wavelength or length, level, self.degree)
        m = self.mesh
        self.r_m = bilayer.r_m
        self.mu_el = np.where(m.film, 1.0, self.r_m)
        self.lam_el = np.where(m.film, bilayer.lam_f, bilayer.lam_s)
        self.gfac_el = np.where(m.film, 1.0, bilayer.growth_ratio)  # g_el = gfac * g_f
        _, self.dNr, self.wq = reference_element(self.degree)
        # dofs: 2 per node; constrained -> -1
        X = m.coords()
        nn = m.n_nodes
        fixed = np.zeros((nn, 2), bool)
        fixed[np.isclose(X[:, 0], 0.0) | np.isclose(X[:, 0], length), 0] = True
        fixed[np.isclose(X[:, 1], -depth), 1] = True
        num = -np.ones((nn, 2), np.int64)
        num[~fixed] = np.arange(int((~fixed).sum()))
        self.node_dof = num
        self.ndof = int((~fixed).sum())
        self.el_dofs = num[m.conn].reshape(len(m.conn), 2 * m.conn.shape[1])
        self.X = X
        self._pattern()

    @property
    def identity(self) -> dict:
        """The discretisation's name, ladder level and degree
        (:func:`wrinkle.fe.families.identity`)."""
        return identity(self.level, self.degree)

    @property
    def mu_ratio(self):
        return self.bilayer.mu_ratio

    @property
    def growth_ratio(self):
        return self.bilayer.growth_ratio

    @property
    def nu(self):
        return self.bilayer.nu

    # --- sparsity pattern ----------------------------------------------------------------
    def _pattern(self):
        d = self.el_dofs
        n_el, nd = d.shape
        rows = np.repeat(d, nd, axis=1).ravel()
        cols = np.tile(d, (1, nd)).ravel()
        ok = (rows >= 0) & (cols >= 0)
        key = rows[ok] * self.ndof + cols[ok]
        uniq, inv = np.unique(key, return_inverse=True)
        pos = -np.ones(rows.size, np.int64)
        pos[ok] = inv
        self.pos = pos.reshape(n_el, nd, nd)
        r, c = np.divmod(uniq, self.ndof)
        self._shape = (self.ndof, self.ndof)
        self._coo = (r, c)
        csr = sp.csr_matrix((np.zeros(uniq.size), (r, c)), shape=self._shape)
        # the CSR built from sorted unique (row, col) keys has its data in the same order
        self.indptr, self.indices = csr.indptr, csr.indices

    # --- fields --------------------------------------------------------------------------
    def full_displacement(self, u):
        """Nodal displacements ``(n_nodes, 2)`` from the free-dof vector ``u``."""
        U = np.zeros((self.mesh.n_nodes, 2))
        free = self.node_dof >= 0
        U[free] = u[self.node_dof[free]]
        return U

    def _element_fields(self, u):
        U = self.full_displacement(u)
        return np.ascontiguousarray(U[self.mesh.conn])  # (n_el, n_a, 2)

    def evaluate(self, u, g_f, want_k=True):
        m = self.mesh
        E, R, K, Rg, jmin = element_blocks(
            self._element_fields(u),
            m.hx,
            m.hy,
            self.gfac_el * g_f,
            self.mu_el,
            self.lam_el,
            self.dNr,
            self.wq,
            want_k,
        )
        r = np.zeros(self.ndof)
        scatter_vec(R, self.el_dofs, r)
        out = {"energy": float(E.sum()), "residual": r, "min_det_F": float(jmin.min())}
        if want_k:
            data = np.zeros(self.indices.size)
            scatter_add(K, self.pos, data)
            out["tangent"] = sp.csr_matrix((data, self.indices, self.indptr), shape=self._shape)
            rg = np.zeros(self.ndof)
            scatter_vec(Rg * self.gfac_el[:, None], self.el_dofs, rg)
            out["dresidual_dg"] = rg
        return out

    def dresidual_dg(self, u, g_f):
        """``dR/dg_f`` at fixed ``u`` (analytic, from the material law)."""
        m = self.mesh
        R = element_dr_dg(
            self._element_fields(u),
            m.hx,
            m.hy,
            self.gfac_el * g_f,
            self.gfac_el,
            self.mu_el,
            self.lam_el,
            self.dNr,
            self.wq,
        )
        r = np.zeros(self.ndof)
        scatter_vec(R, self.el_dofs, r)
        return r

    def energy(self, u, g_f):
        return self.evaluate(u, g_f, want_k=False)["energy"]

    def residual(self, u, g_f):
        return self.evaluate(u, g_f, want_k=False)["residual"]

    def tangent(self, u, g_f):
        return self.evaluate(u, g_f)["tangent"]

    # --- the homogeneous flat state (prestate: the stress-free grown layers) ---------------
    def flat_state(self, g_f):
        """Exact fundamental solution: ``u1 = 0``, ``u2`` piecewise linear with the layer
        stretches ``lambda2 = (1+g) b`` and ``u2 = 0`` at the bottom."""
        gs = self.growth_ratio * g_f
        l2s = (1 + gs) * vertical_elastic_stretch(gs, self.r_m, lame_lambda(self.r_m, self.nu))
        l2f = (1 + g_f) * vertical_elastic_stretch(g_f, 1.0, lame_lambda(1.0, self.nu))
        Y = self.X[:, 1]
        u2 = np.where(Y <= 0, (l2s - 1) * (Y + self.depth), (l2s - 1) * self.depth + (l2f - 1) * Y)
        U = np.column_stack([np.zeros_like(u2), u2])
        u = np.zeros(self.ndof)
        free = self.node_dof >= 0
        u[self.node_dof[free]] = U[free]
        return u

    def top_nodes(self):
        """Node numbers of the free surface, ordered in X1."""
        m = self.mesh
        return np.array([m.node(ix, m.y.size - 1) for ix in range(m.x.size)])

    def surface_profile(self, u):
        """``(X1, u2)`` along the free surface."""
        U = self.full_displacement(u)
        top = self.top_nodes()
        return self.X[top, 0], U[top, 1]
