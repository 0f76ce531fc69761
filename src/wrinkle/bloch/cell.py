r"""One wavelength of the infinite bilayer: Fourier series in X1 times Lagrange elements in X2.

Lengths in units of the film thickness ``h_f`` (film ``0 <= X2 <= 1``, substrate
``-H <= X2 <= 0``, bottom clamped), the period ``2 pi / k``, ``theta = k X1``. A displacement
field is a sum over a *trigonometric basis* ``phi_b(X1)`` (one displacement component ``c_b``
each) times nodal functions ``N_a(X2)``::

    u_c(X1, X2) = sum_{b: c_b = c} sum_a U[a, b] phi_b(X1) N_a(X2),
    du_c/dX1 = sum U phi_b' N_a,   du_c/dX2 = sum U phi_b N_a'

The energy per unit width is the average over one period of ``Wbar(F; g)`` (the grown
neo-Hookean law of :mod:`wrinkle.material`, ``F = I + grad u``, growth ``g_f`` in the film,
``r_g g_f`` in the substrate) integrated through the depth: Gauss-Legendre in X2 (``2p + 2``
points per element), ``M`` equispaced points in X1 (spectral for the periodic integrand). The
Hessian of the energy on a basis ``{phi_b}`` at the state ``F(X1, X2)``::

    H[(a,b), (a',b')] = < int conj(G_(a,b))_alpha A_alpha,beta G_(a',b')_beta dX2 >

(``A = d2Wbar/dF2``, ``G`` the gradient of one basis field) is assembled into LAPACK upper band
storage (nodes outermost, so the band width is ``(p + 1) n_b - 1``): it is real symmetric for
the sine/cosine bases and for the Bloch basis (``i exp(i (n k + q) X1)`` on u1,
``exp(i (n k + q) X1)`` on u2; :meth:`Cell.bloch_basis` says why), Hermitian on a general
complex basis. Products of two
basis functions are ``k``-periodic for every basis used here (integer or half-integer
harmonics of ``k``), so the one-period rule integrates every form exactly up to the
non-polynomial part of ``A``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.bloch.band import assemble
from wrinkle.material import grown_batch, lame_lambda


@dataclass(frozen=True)
class Resolution:
    """Discretisation of the cell: harmonics, X2 elements and depth.

    ``harmonics`` ``N``: the wrinkle carries harmonics ``0..N`` of ``k``, a Bloch block the
    ``2N + 1`` frequencies ``n k + q``, ``|n| <= N``. ``depth``: the substrate depth times the
    slowest decay rate of the fields it must hold (``H = depth / q_min``, ``q_min`` the
    smallest Bloch wave number asked for, at most ``k``). Substrate elements grow
    geometrically from the film's element size at the interface to the depth.
    ``x1_points``: quadrature points per period (0: ``4 (N + 1)``).
    """

    harmonics: int = 10
    degree: int = 5
    film_elements: int = 2
    substrate_elements: int = 10
    depth: float = 24.0
    x1_points: int = 0

    def __post_init__(self):
        for name in ("harmonics", "degree", "film_elements", "substrate_elements"):
            if int(getattr(self, name)) != getattr(self, name) or getattr(self, name) < 1:
                raise ValueError(f"Resolution.{name} must be a positive integer")
        if self.degree < 2:
            raise ValueError("Resolution.degree must be at least 2")
        if not (self.depth > 0 and np.isfinite(self.depth)):
            raise ValueError("Resolution.depth must be positive")
        if self.x1_points and self.x1_points < 2 * self.harmonics + 2:
            raise ValueError("Resolution.x1_points must be at least 2 harmonics + 2")

    @property
    def points(self) -> int:
        return self.x1_points or 4 * (self.harmonics + 1)

    def to_dict(self):
        return asdict(self)


def gauss_lobatto_nodes(p: int) -> np.ndarray:
    """The ``p + 1`` Gauss-Lobatto-Legendre points on ``[-1, 1]`` (ends and the roots of
    ``P_p'``): well-conditioned Lagrange nodes for high ``p``."""
    inner = np.polynomial.legendre.Legendre.basis(p).deriv().roots().real
    return np.concatenate([[-1.0], np.sort(inner), [1.0]])


def lagrange_basis(nodes: np.ndarray, x: np.ndarray):
    """Values ``L_a(x)`` and derivatives ``L_a'(x)``, shape ``(len(x), len(nodes))``, by the
    barycentric form (``x`` never a node: Gauss points)."""
    n = len(nodes)
    diff = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(diff, 1.0)
    wbar = 1.0 / np.prod(diff, axis=1)  # barycentric weights
    d = x[:, None] - nodes[None, :]  # (m, n)
    ell = np.prod(d, axis=1)  # node polynomial
    L = ell[:, None] * wbar[None, :] / d
    # L_a' = L_a * sum_{j != a} 1 / (x - x_j)
    inv = 1.0 / d
    s = inv.sum(axis=1)[:, None] - inv
    return L, L * s if n > 1 else np.zeros_like(L)


def substrate_breaks(depth: float, n: int, top: float) -> np.ndarray:
    """Element ends ``0 > ... > -depth`` (``n`` elements, geometric, the first of size ``top``;
    uniform if ``n top >= depth``)."""
    if n * top >= depth:
        return -np.linspace(0.0, depth, n + 1)
    lo, hi = 1.0, 2.0
    while top * (hi**n - 1) / (hi - 1) < depth:
        hi *= 2.0
    for _ in range(200):  # bisection on the ratio: sum of the sizes = depth
        r = 0.5 * (lo + hi)
        if top * (r**n - 1) / (r - 1) < depth:
            lo = r
        else:
            hi = r
    sizes = top * r ** np.arange(n)
    ends = np.concatenate([[0.0], np.cumsum(sizes)])
    return -ends * (depth / ends[-1])


class Basis:
    """A trigonometric basis on one period: component ``comp[b]`` (0: u1, 1: u2), values
    ``T[b, t]`` and X1-derivatives ``D[b, t]`` at the cell's quadrature angles, and the
    harmonic order ``order[b]`` (units of ``k``) that names it. ``real_form``: complex
    functions on which every Hessian the cell forms is real (the real part is all that is
    computed, and the band is real)."""

    def __init__(self, comp, T, D, order, name, real_form=False, fourier=None):
        self.comp = np.asarray(comp, int)
        self.T, self.D = np.asarray(T), np.asarray(D)
        self.order = np.asarray(order, float)
        self.name = name
        self.size = len(self.comp)
        self.real_form = bool(real_form)
        self.fourier = fourier  # (alpha, beta, m): see :func:`trigonometric_basis`
        self.complex = (np.iscomplexobj(self.T) or np.iscomplexobj(self.D)) and not real_form
        if np.any(np.diff(self.comp) < 0):
            raise ValueError("a basis lists its u1 functions before its u2 functions")

    def block(self, c: int) -> slice:
        """The contiguous range of the basis functions of component ``c``."""
        idx = np.flatnonzero(self.comp == c)
        return slice(int(idx[0]), int(idx[-1]) + 1) if idx.size else slice(0, 0)


def trigonometric_basis(comp, alpha, m, k, q, theta, order, name, real=False, real_form=False):
    """A basis given by its exponentials: function ``b`` is ``sum_s alpha[b, s] exp(i m[b, s]
    theta)`` (``theta = k X1``; the frequencies ``m`` of one basis differ by integers), its
    X1-derivative ``sum_s beta[b, s] exp(...)`` with ``beta = i (m k + q) alpha`` (``q``: the
    dropped Bloch factor ``exp(i q X1)``). ``real``: the functions are real (their values'
    imaginary parts are rounding and are dropped). The coefficients let
    :meth:`Cell.hessian_band` form every entry from the Fourier coefficients of the tangent
    moduli instead of a sum over the quadrature angles."""
    alpha = np.asarray(alpha, complex)
    m = np.asarray(m, float)
    beta = 1j * (m * k + q) * alpha
    E = np.exp(1j * m[..., None] * theta)  # (b, s, t)
    T, D = np.einsum("bs,bst->bt", alpha, E), np.einsum("bs,bst->bt", beta, E)
    if real:
        T, D = T.real.copy(), D.real.copy()
    return Basis(comp, T, D, order, name, real_form, fourier=(alpha, beta, m))


def _sin_cos(n, c):
    """``sin(n theta)`` (``c = "sin"``) or ``cos(n theta)`` as two exponentials each."""
    n = np.asarray(n, float)
    one = np.ones_like(n)
    a = np.stack([one / 2j, -one / 2j] if c == "sin" else [one / 2, one / 2], axis=1)
    return a, np.stack([n, -n], axis=1)


class Cell:
    """One wavelength ``2 pi / kh`` of the bilayer (mu_f = 1, mu_s = 1/mu_ratio) discretised
    in X2; the wave number ``q_min`` fixes the depth (``Resolution.depth / q_min``)."""

    def __init__(self, bilayer: Bilayer, kh, res: Resolution = Resolution(), q_min=None):
        if not kh > 0:
            raise ValueError("the periodic wrinkle needs a wave number kh > 0")
        self.bilayer = bilayer
        self.mu_ratio, self.growth_ratio, self.nu, self.kh, self.res = (
            bilayer.mu_ratio,
            bilayer.growth_ratio,
            bilayer.nu,
            float(kh),
            res,
        )
        q_min = kh if q_min is None else min(float(q_min), kh)
        self.q_min = q_min
        self.depth = res.depth / q_min
        p = res.degree
        sub = substrate_breaks(self.depth, res.substrate_elements, 1.0 / res.film_elements)
        film = np.linspace(0.0, 1.0, res.film_elements + 1)
        ends = np.concatenate([sub[::-1], film[1:]])  # bottom first
        self.ends = ends
        self.n_el = len(ends) - 1
        self.is_film = np.arange(self.n_el) >= res.substrate_elements
        xg, wg = np.polynomial.legendre.leggauss(2 * p + 2)
        L, dL = lagrange_basis(gauss_lobatto_nodes(p), xg)
        h = np.diff(ends)
        self.wq = 0.5 * h[:, None] * wg[None, :]  # (e, q) X2 weights
        self.X2q = ends[:-1, None] + 0.5 * h[:, None] * (xg[None, :] + 1.0)
        self.N = np.broadcast_to(L, (self.n_el,) + L.shape)  # (e, q, a)
        self.dN = dL[None] * (2.0 / h)[:, None, None]
        ref = gauss_lobatto_nodes(p)
        self.X2 = np.concatenate(
            [ends[:1]] + [ends[e] + 0.5 * h[e] * (ref[1:] + 1.0) for e in range(self.n_el)]
        )
        self.n_nodes = self.n_el * p + 1
        self.node_of = np.arange(self.n_el)[:, None] * p + np.arange(p + 1)[None, :]
        M = res.points
        self.theta = 2.0 * np.pi * np.arange(M) / M
        # growth factor, shear modulus and Lame constant per element
        mu_s = 1.0 / self.mu_ratio
        self.g_scale = np.where(self.is_film, 1.0, self.growth_ratio)
        self.mu = np.where(self.is_film, 1.0, mu_s)
        self.lam = np.array([lame_lambda(m, self.nu) for m in self.mu])
        shape = (self.n_el, self.N.shape[1], M)
        self._mu_pts = np.broadcast_to(self.mu[:, None, None], shape).ravel().copy()
        self._lam_pts = np.broadcast_to(self.lam[:, None, None], shape).ravel().copy()
        self._gs_pts = np.broadcast_to(self.g_scale[:, None, None], shape).ravel().copy()
        self.shape = shape

    # --- bases ----------------------------------------------------------------------------
    def symmetric_basis(self) -> Basis:
        """The wrinkle's class: ``u1 = sum_{n>=1} sin(n theta)``, ``u2 = sum_{n>=0} cos(n
        theta)`` (u1 odd, u2 even about the crest ``X1 = 0``)."""
        N = self.res.harmonics
        n1, n2 = np.arange(1, N + 1), np.arange(0, N + 1)
        (a1, m1), (a2, m2) = _sin_cos(n1, "sin"), _sin_cos(n2, "cos")
        comp = [0] * len(n1) + [1] * len(n2)
        return trigonometric_basis(
            comp,
            np.concatenate([a1, a2]),
            np.concatenate([m1, m2]),
            self.kh,
            0.0,
            self.theta,
            np.concatenate([n1, n2]),
            "symmetric",
            real=True,
        )

    def bloch_basis(self, q: float, lowest=None) -> Basis:
        r"""The Bloch block at wave number ``q``: ``u1 = i exp(i (n k + q) X1)``, ``u2 =
        exp(i (n k + q) X1)``, ``lowest <= n <= N`` (default ``-N``); the factor ``exp(i q
        X1)`` cancels in every Hermitian form and is dropped from the values (it stays in the
        derivatives).

        The factor ``i`` on u1 makes the block real symmetric: the wrinkle is symmetric under
        the reflection ``R: X1 -> -X1, u1 -> -u1``, so the Hessian commutes with the
        antiunitary ``T w = R conj(w)``, which maps ``exp(i m X1)`` to itself and a
        coefficient pair ``(c1, c2)`` to ``(-conj(c1), conj(c2))``; the basis functions are
        fixed by ``T`` and every entry ``<phi_a, H phi_b>`` is real. A real symmetric band
        costs a quarter of a Hermitian one to factorise."""
        N, k = self.res.harmonics, self.kh
        n = np.arange(-N if lowest is None else lowest, N + 1)
        alpha = np.concatenate([np.full(len(n), 1j), np.ones(len(n))])[:, None]
        return trigonometric_basis(
            [0] * len(n) + [1] * len(n),
            alpha,
            np.concatenate([n, n])[:, None],
            k,
            q,
            self.theta,
            np.concatenate([n + q / k, n + q / k]),
            f"bloch q/k={q / k:.6g}",
            real_form=True,
        )

    def doubling_basis(self, centre: str) -> Basis:
        """Period doubling (``q = k/2``) in one symmetry class, real: ``"crest"``: u2 even and
        u1 odd about the crest ``X1 = 0`` (``u1 ~ sin((m + 1/2) theta)``, ``u2 ~ cos``);
        ``"trough"``: about the trough ``X1 = pi / k`` (``u1 ~ cos``, ``u2 ~ sin``)."""
        m = np.arange(self.res.harmonics + 1) + 0.5
        if centre not in ("crest", "trough"):
            raise ValueError(f"centre must be 'crest' or 'trough', got {centre!r}")
        kinds = ("sin", "cos") if centre == "crest" else ("cos", "sin")
        (a1, m1), (a2, m2) = (_sin_cos(m, c) for c in kinds)
        return trigonometric_basis(
            [0] * len(m) + [1] * len(m),
            np.concatenate([a1, a2]),
            np.concatenate([m1, m2]),
            self.kh,
            0.0,
            self.theta,
            np.concatenate([m, m]),
            centre,
            real=True,
        )

    # --- fields ---------------------------------------------------------------------------
    def nodal(self, U_free: np.ndarray, basis: Basis) -> np.ndarray:
        """Free dofs (bottom node clamped) -> ``U[node, b]``."""
        U = np.zeros((self.n_nodes, basis.size), dtype=U_free.dtype)
        U[1:] = U_free.reshape(self.n_nodes - 1, basis.size)
        return U

    def deformation(self, U_free, basis: Basis, absolute=False) -> np.ndarray:
        """``F`` at every quadrature point, shape ``(e, q, t, 2, 2)`` (real bases;
        ``absolute``: every factor of the sum by its modulus, the scale of its rounding)."""
        U = self.nodal(U_free, basis)[self.node_of]  # (e, a, b)
        N, dN = (np.abs(self.N), np.abs(self.dN)) if absolute else (self.N, self.dN)
        if absolute:
            U = np.abs(U)
        X = np.einsum("eqa,eab->eqb", N, U)
        Y = np.einsum("eqa,eab->eqb", dN, U)
        F = np.zeros(self.shape + (2, 2))
        for c in (0, 1):
            m = basis.comp == c
            F[..., c, 0] = X[..., m] @ basis.D[m]
            F[..., c, 1] = Y[..., m] @ basis.T[m]
        F[..., 0, 0] += 1.0
        F[..., 1, 1] += 1.0
        return F

    def material(self, F, g_f):
        """``Wbar``, ``dWbar/dF`` (flattened ``2 i + A``) and ``d2Wbar/dF2`` at the points."""
        g = self._gs_pts * g_f
        W, P, A = grown_batch(F.reshape(-1, 2, 2), g, self._mu_pts, self._lam_pts)
        return W.reshape(self.shape), P.reshape(self.shape + (4,)), A.reshape(self.shape + (4, 4))

    def growth_derivative(self, F, P, A, g_f):
        """``d/dg_f (dWbar/dF)`` at fixed ``F``: ``s (Pbar - Abar : F) / (1 + g)`` with
        ``g = s g_f`` (``s = 1`` film, ``r_g`` substrate), from ``Pbar = (1+g) P(F/(1+g))``."""
        s = self._gs_pts.reshape(self.shape)
        g = s * g_f
        AF = np.einsum("eqtab,eqtb->eqta", A, F.reshape(self.shape + (4,)))
        return (s / (1.0 + g))[..., None] * (P - AF)

    # --- forms ----------------------------------------------------------------------------
    def gradient(self, P, basis: Basis, absolute=False) -> np.ndarray:
        """``dE/dU`` on the free dofs: ``< int P_alpha G_alpha dX2 >`` (``absolute``: every
        factor by its modulus, the scale of the sum's rounding)."""
        M = len(self.theta)
        N, dN = (np.abs(self.N), np.abs(self.dN)) if absolute else (self.N, self.dN)
        Re = np.zeros((self.n_el, self.N.shape[2], basis.size))
        for c in (0, 1):
            m = basis.comp == c
            a1 = (P[..., 2 * c] @ basis.D[m].T) / M  # (e, q, b)
            a2 = (P[..., 2 * c + 1] @ basis.T[m].T) / M
            Re[..., m] += np.einsum("eq,eqa,eqb->eab", self.wq, N, a1)
            Re[..., m] += np.einsum("eq,eqa,eqb->eab", self.wq, dN, a2)
        R = np.zeros((self.n_nodes, basis.size))
        np.add.at(R, self.node_of, Re)
        return R[1:].ravel()

    def energy(self, W) -> float:
        """``E = < int Wbar dX2 >`` per unit width."""
        return float(np.sum(W.mean(axis=2) * self.wq))

    def hessian_band(self, A, basis: Basis, quadrature=False) -> np.ndarray:
        """Upper band storage ``ab[u + i - j, j] = H[i, j]`` (``i <= j``) of the Hessian on
        the free dofs, ``u = (p + 1) n_b - 1``.

        The X1 half of an entry is the mean over the angles ``theta_t`` of ``conj(phi_b)
        A phi_b'``; for a basis of exponentials (:func:`trigonometric_basis`) that is a sum of
        the discrete Fourier coefficients ``Ahat[n] = mean_t A(theta_t) exp(i n theta_t)`` at
        ``n = m_b' - m_b`` (mod the number of angles, exactly the same sum), used for bases
        of single exponentials; ``quadrature`` forms it from the values (the check of the
        first)."""
        M = len(self.theta)
        nb = basis.size
        na = self.N.shape[2]
        nq = self.N.shape[1]
        dtype = complex if basis.complex else float
        vals = (basis.D, basis.T)  # derivative index 0 (d/dX1) pairs with N, 1 with N'
        # the coefficient sum is the cheaper where each function is one exponential (Bloch
        # blocks: 25 % faster than the angle sum at N = 10); sines and cosines (two each)
        # make it the dearer (35 % slower), so real bases sum over the angles
        fourier = basis.fourier is not None and basis.fourier[2].shape[1] == 1
        Ahat = np.fft.ifft(A, axis=2) if fourier and not quadrature else None

        def products(c, i, d, j):  # (e, q, b in c, b' in d)
            if Ahat is not None:
                return self._fourier_products(Ahat, basis, c, i, d, j)
            Sl, Sr = vals[i][basis.block(c)], vals[j][basis.block(d)]
            a = A[..., 2 * c + i, 2 * d + j][:, :, None, :]  # (e, q, 1, t)
            if basis.real_form:  # Re(conj(Sl) a Sr)
                C = np.matmul(Sl.real * a, Sr.real.T) + np.matmul(Sl.imag * a, Sr.imag.T)
            else:
                C = np.matmul(np.conj(Sl) * a, Sr.T)
            return C / M

        # X1 halves G_ij[e, q, b, b'] for the derivative pairs (0, 0), (1, 1), (0, 1); in
        # G_ii the block (c, d) = (1, 0) is the Hermitian transpose of (0, 1), and the pair
        # (1, 0) adds the Hermitian transpose of the element matrix of (0, 1)
        K = {}
        for i, j in ((0, 0), (1, 1), (0, 1)):
            G = np.zeros((self.n_el, nq, nb, nb), dtype=dtype)
            for c in (0, 1):
                for d in (0, 1):
                    sc, sd = basis.block(c), basis.block(d)
                    if i == j and (c, d) == (1, 0):
                        G[:, :, sc, sd] = np.conj(G[:, :, sd, sc].transpose(0, 1, 3, 2))
                    else:
                        G[:, :, sc, sd] = products(c, i, d, j)
            K[i, j] = np.matmul(self._shape_products(i, j), G.reshape(self.n_el, nq, nb * nb))
        shape = (self.n_el, na, na, nb, nb)
        Kd = (K[0, 0] + K[1, 1]).reshape(shape)
        Kx = K[0, 1].reshape(shape)
        Ke = (Kd + Kx).transpose(0, 1, 3, 2, 4) + np.conj(Kx.transpose(0, 2, 4, 1, 3))
        m = na * nb
        Ke = Ke.reshape(self.n_el, m, m)
        u = m - 1
        n_full = self.n_nodes * nb
        offsets = np.arange(self.n_el) * (na - 1) * nb
        ab = assemble(np.ascontiguousarray(Ke), offsets, u, n_full)
        ab = ab[:, nb:]  # drop the clamped bottom node
        r = np.arange(u + 1)[:, None]
        j = np.arange(nb, n_full)[None, :]
        ab[(j - u + r) < nb] = 0.0  # couplings to the clamped node
        return ab

    def _fourier_products(self, Ahat, basis: Basis, c, i, d, j):
        """``mean_t conj(V_i[b]) A[2c+i, 2d+j] V_j[b']`` for ``b`` in component ``c``, ``b'``
        in ``d`` (``V_0``: the X1-derivatives, ``V_1``: the values) from ``Ahat``, shape
        ``(e, q, b, b')``."""
        alpha, beta, m = basis.fourier
        coef = (beta, alpha)
        sc, sd = basis.block(c), basis.block(d)
        M = Ahat.shape[2]
        key = (c, i, d, j)
        cache = basis.__dict__.setdefault("_fourier", {})
        if key not in cache:
            ml, mr = m[sc].ravel(), m[sd].ravel()  # (b s)
            n = np.rint(mr[None, :] - ml[:, None]).astype(int) % M
            w = np.conj(coef[i][sc]).ravel()[:, None] * coef[j][sd].ravel()[None, :]
            cache[key] = (n, w)
        n, w = cache[key]
        G = Ahat[:, :, :, 2 * c + i, 2 * d + j][:, :, n] * w  # (e, q, b s, b' s')
        e, nq = G.shape[:2]
        S = m.shape[1]
        G = G.reshape(e, nq, sc.stop - sc.start, S, sd.stop - sd.start, S).sum(axis=(3, 5))
        return G if basis.complex else G.real

    def _shape_products(self, i, j):
        """``w_q Ntilde_i[a](q) Ntilde_j[c](q)`` as ``(e, a*c, q)`` (``Ntilde_0 = N``,
        ``Ntilde_1 = N'``), cached: the X2 half of every Hessian entry."""
        key = (i, j)
        cache = self.__dict__.setdefault("_nn", {})
        if key not in cache:
            L, R = (self.N, self.dN)[i], (self.N, self.dN)[j]
            nn = np.einsum("eq,eqa,eqc->eacq", self.wq, L, R)
            cache[key] = nn.reshape(self.n_el, -1, self.N.shape[1])
        return cache[key]

    def weights(self, basis: Basis) -> np.ndarray:
        """Arclength weights of the free dofs: the lumped X2 length of each node times
        ``exp(k X2)`` in the substrate, and 0 for the X1-uniform functions (the flat state's
        vertical displacement, ``(lambda_2 - 1)(X2 + H)``, grows with the depth and must not
        swamp the wrinkle's amplitude in the arclength metric)."""
        lumped = np.zeros(self.n_nodes)
        np.add.at(lumped, self.node_of, np.einsum("eq,eqa->ea", self.wq, self.N))
        w = lumped * np.exp(self.kh * np.minimum(self.X2, 0.0))
        return np.outer(w[1:], basis.order != 0).ravel()

    def top_node(self) -> int:
        return self.n_nodes - 1
