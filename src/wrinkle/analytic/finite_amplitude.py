r"""Independent check of the Koiter coefficient: finite-amplitude one-wavelength solutions.

At the (discrete) critical growth the fully nonlinear energy of one period is minimised over
all fields of the symmetric class ``u1 = sum_n U1^n(X2) sin(n k X1)``, ``u2 = sum_n U2^n(X2)
cos(n k X1)`` (harmonics ``0..nh``) with the top-surface deflection of harmonic 1 prescribed,
``U2^1(h_f) = A_s``. Then ``E(A_s) = C4 A_s^4 + O(A_s^6)``, and ``E/A_s^4`` extrapolated to
``A_s -> 0`` gives ``C4`` from the strain energy ``Wbar`` alone: no third or fourth
derivatives, no second-order boundary-value problem, no Koiter algebra. Only the mesh in
``X2`` is shared with :mod:`wrinkle.analytic.weakly_nonlinear`.
"""

from __future__ import annotations

import numpy as np

from wrinkle.analytic.weakly_nonlinear import BilayerStrip, _critical_mode
from wrinkle.bilayer import Bilayer
from wrinkle.material import grown_batch
from wrinkle.prestate import vertical_elastic_stretch
from wrinkle.rounding import residual_level

NTHETA_NL = 32  # the nonlinear integrand is not a trigonometric polynomial: spectral rule


class NonlinearStrip:
    """Fully nonlinear energy of one period on the :class:`BilayerStrip` mesh."""

    def __init__(self, strip: BilayerStrip, g_f, nh=3):
        self.s, self.g_f, self.nh = strip, g_f, nh
        th = 2 * np.pi * np.arange(NTHETA_NL) / NTHETA_NL
        e, q, a = strip.N.shape
        blocks = []
        for n in range(nh + 1):
            c, s = np.cos(n * th), np.sin(n * th)
            G = np.zeros((e, a, 2, q, NTHETA_NL, 4))
            N = strip.N.transpose(0, 2, 1)[..., None]
            dN = strip.dN.transpose(0, 2, 1)[..., None]
            G[:, :, 0, :, :, 0] = n * strip.kh * N * c
            G[:, :, 0, :, :, 1] = dN * s
            G[:, :, 1, :, :, 2] = -n * strip.kh * N * s
            G[:, :, 1, :, :, 3] = dN * c
            blocks.append(G)
        self.G = np.stack(blocks, axis=1)  # (e, n, a, c, q, t, 4)
        nd = 2 * strip.n_nodes
        self.ndof = (nh + 1) * nd
        # global dof of (e, n, a, c)
        self.dmap = np.arange(nh + 1)[None, :, None, None] * nd + strip.dof_map()[:, None, :, :]
        free = np.ones(self.ndof, bool)
        for n in range(nh + 1):
            free[n * nd + np.array([0, 1])] = False  # clamped bottom
            if n == 0:
                free[0:nd:2] = False  # no mean u1 (symmetry)
        self.free = free
        self.amp_dof = 1 * nd + 2 * strip.top + 1  # U2 of harmonic 1 at the top
        # pre-state and material per element
        F0, gq, muq, lamq = [], [], [], []
        for film in strip.is_film:
            g, mu, lam = (
                (g_f, 1.0, strip.lam_f) if film else (strip.r_g * g_f, strip.r_m, strip.lam_s)
            )
            b = vertical_elastic_stretch(g, mu, lam)
            F0.append([1.0, 0.0, 0.0, (1.0 + g) * b])
            gq.append(g)
            muq.append(mu)
            lamq.append(lam)
        shape = (e, q, NTHETA_NL)
        self.F0 = np.broadcast_to(np.array(F0)[:, None, None, :], shape + (4,))
        self.mat = [
            np.broadcast_to(np.array(x)[:, None, None], shape).ravel() for x in (gq, muq, lamq)
        ]
        self.w = strip.wq[:, :, None] / NTHETA_NL * np.ones(NTHETA_NL)
        W0, _, _ = grown_batch(self.F0.reshape(-1, 2, 2).copy(), *self.mat)
        self.W0 = W0.reshape(shape)

    def _grad(self, U):
        return np.einsum("enacqtx,enac->eqtx", self.G, U[self.dmap], optimize=True)

    def evaluate(self, U):
        """Energy (measured from the flat state), gradient and Hessian (dense)."""
        H = self._grad(U)
        F = (self.F0 + H).reshape(-1, 2, 2).copy()
        W, P, A = grown_batch(F, *self.mat)
        shape = H.shape[:3]
        E = float(np.sum((W.reshape(shape) - self.W0) * self.w))
        P = P.reshape(shape + (4,)) * self.w[..., None]
        A = A.reshape(shape + (4, 4)) * self.w[..., None, None]
        Re = np.einsum("enacqtx,eqtx->enac", self.G, P, optimize=True)
        R = np.zeros(self.ndof)
        np.add.at(R, self.dmap, Re)
        e = self.G.shape[0]
        Gm = self.G.reshape(e, -1, *self.G.shape[4:])  # (e, m, q, t, 4)
        GA = np.einsum("emqtx,eqtxy->emqty", Gm, A, optimize=True)
        Ke = np.einsum("emqty,enqty->emn", GA, Gm, optimize=True)
        K = np.zeros((self.ndof, self.ndof))
        dm = self.dmap.reshape(e, -1)
        for i in range(e):  # ~20 small blocks
            K[np.ix_(dm[i], dm[i])] += Ke[i]
        return E, R, K

    def minimise(self, amplitude, U0=None, tol=1e-12, maxit=30):
        """Minimum energy with ``U2^1(h_f) = amplitude``; returns ``(E, U, iterations)``."""
        U = np.zeros(self.ndof) if U0 is None else U0.copy()
        U[self.amp_dof] = amplitude
        act = self.free.copy()
        act[self.amp_dof] = False
        idx = np.flatnonzero(act)
        for it in range(maxit):
            E, R, K = self.evaluate(U)
            r = R[idx]
            Ka = K[np.ix_(idx, idx)]
            # floored at the residual's rounding level (reachable anywhere)
            floor = 2 * residual_level(Ka, U[idx])
            if np.linalg.norm(r) <= max(tol * max(1.0, amplitude**3), floor):
                return E, U, it
            dU = np.linalg.solve(Ka, -r)
            U[idx] += dU
        raise RuntimeError(f"finite-amplitude Newton did not converge (amplitude {amplitude})")


def direct_C4(bilayer: Bilayer, kh, g_guess, res=None, amplitudes=(0.01, 0.02, 0.03), nh=3):
    """``C4`` from finite-amplitude energies, Richardson-extrapolated in ``A_s^2``.

    Returns ``(C4, E/A^4 per amplitude)``.
    """
    from wrinkle.analytic.weakly_nonlinear import DEFAULT_RES

    strip = BilayerStrip(bilayer, kh, res or DEFAULT_RES)
    g_c, V = _critical_mode(strip, g_guess)
    nl = NonlinearStrip(strip, g_c, nh=nh)
    ratios = []
    U, prev = None, None
    nd = 2 * strip.n_nodes
    for a in amplitudes:
        if U is None:
            U0 = np.zeros(nl.ndof)
            U0[nd : 2 * nd] = a * V  # start from the scaled linear mode
        else:
            U0 = U * (a / prev)  # continue from the previous amplitude
        E, U, _ = nl.minimise(a, U0)
        prev = a
        ratios.append(E / a**4)
    x = np.asarray(amplitudes) ** 2
    coef = np.polyfit(x, ratios, len(x) - 1)
    return float(coef[-1]), ratios
