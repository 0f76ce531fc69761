r"""Weakly nonlinear (Koiter) analysis of the first sinusoidal bifurcation: ``c1``.

For one period of the infinite bilayer (wavenumber ``k`` of the local minimum ``kh_f > 0``)
the potential energy per unit width, measured from the flat state at the same ``g_f``, is
expanded in the perturbation ``u``::

    E[u] = 1/2 E2(g)[u,u] + 1/6 E3[u,u,u] + 1/24 E4[u,u,u,u] + ...,
    E2[u,u] = <int A_ab u_a u_b>,  E3 = <int B_abc ...>,  E4 = <int C_abcd ...>

(``<.>`` the average over ``X1``, ``A, B, C`` the 2nd-4th derivatives of ``Wbar`` at the
homogeneous pre-state, constant in each layer). With ``u = A_s v + A_s^2 w``, where ``v`` is the
critical mode and ``w`` the second-order field solving ``E2[w, .] = -1/2 E3[v, v, .]``
(harmonics 0 and 2; ``E3[v,v,v] = 0`` by symmetry), the reduced energy is
``1/2 (g - g_c) E2'[v,v] A_s^2 + C4 A_s^4`` with ``C4 = E4[v^4]/24 - E2[w,w]/2``, hence

    (g_f - g_f,cr) A_s - c1 A_s^3 = 0,   c1 = -4 C4 / E2'[v,v],   E2' = dE2/dg_f at fixed v.

Normalisation: ``v = (V1(X2) sin kX1, V2(X2) cos kX1)`` with ``V2(h_f) = 1``, so ``A_s`` is the
amplitude of the top-surface deflection in units of ``h_f``, ``u2(X1, h_f) = A_s cos kX1``, and
``A_s^2 = (g_f - g_f,cr)/c1`` is a prediction the FE model can check. In the paper's notation
``u = A v e^{ikX1} + c.c.`` this is ``A = A_s/2``. ``c1 > 0``: supercritical (stable wrinkles).

Discretisation: Lagrange elements of degree ``p`` in ``X2`` (film uniform, substrate graded in
``k X2`` down to the truncation depth ``k H = depth``), exact trigonometric averages in ``X1``
by an 8-point rule. The discrete critical growth is found on the discrete operator (Newton on
its smallest eigenvalue) and converges to the exact Stroh value; ``c1`` converges with ``p``
(see :func:`convergence_table`). The material derivatives come from :mod:`wrinkle.material`.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from wrinkle.analytic import critical as crit
from wrinkle.bilayer import Bilayer
from wrinkle.material import moduli, moduli3_grown, moduli4_grown
from wrinkle.prestate import vertical_elastic_stretch
from wrinkle.rounding import EPS, quadratic_form_level

NTHETA = 8  # exact for trigonometric polynomials of degree < 8 (E4 of a harmonic-1 field: 4)
NORMALISATION = (
    "v = (V1 sin kX1, V2 cos kX1) with V2(h_f) = 1: A_s is the top-surface deflection "
    "amplitude in units of h_f, u2(X1, h_f) = A_s cos kX1; A_s^2 = (g_f - g_f,cr)/c1 "
    "(paper's A = A_s/2)"
)


@dataclass(frozen=True)
class Resolution:
    """Discretisation in X2: degree, film and substrate elements, truncation depth (in 1/k)."""

    p: int = 7
    n_film: int = 2
    n_sub: int = 12
    depth: float = 40.0
    grading: float = 2.5

    def __post_init__(self):
        if self.p < 2 or self.n_film < 1 or self.n_sub < 2 or self.depth <= 0:
            raise ValueError(f"invalid resolution {self}")


DEFAULT_RES = Resolution()

#: the closest approach to incompressibility c1 resolves: at mu_f/mu_s = 10, r_g = 1, c1 moves
#: by 4e-5 (relative) from 1 - 2 nu = 1e-5 to 1e-6 and by 1.1e-3 at 1e-8, where the rounding of
#: the volumetric terms (lambda/mu = 2 nu / (1 - 2 nu)) takes over
NU_GAP_RESOLVED = 1e-6


def _gll(p):
    """Gauss-Lobatto-Legendre nodes on [-1, 1]."""
    if p == 1:
        return np.array([-1.0, 1.0])
    x = np.polynomial.legendre.Legendre.basis(p).deriv().roots()
    return np.concatenate([[-1.0], np.sort(x.real), [1.0]])


def _lagrange(nodes, x):
    """Values and derivatives of the Lagrange basis on ``nodes`` at points ``x``."""
    n = len(nodes)
    V = np.vander(nodes, n, increasing=True)
    coef = np.linalg.inv(V)  # column j: coefficients of basis j
    P = np.vander(x, n, increasing=True)
    dP = np.zeros_like(P)
    dP[:, 1:] = P[:, :-1] * np.arange(1, n)
    return P @ coef, dP @ coef


def _mesh(kh, res: Resolution):
    """Element end points in X2 (units h_f, bottom first) and a film flag per element."""
    ys = (
        res.depth * np.expm1(res.grading * np.linspace(1, 0, res.n_sub + 1)) / np.expm1(res.grading)
    )
    sub = -ys / kh
    film = np.linspace(0.0, 1.0, res.n_film + 1)
    ends = np.concatenate([sub, film[1:]])
    is_film = np.array([False] * res.n_sub + [True] * res.n_film)
    return ends, is_film


class BilayerStrip:
    """One period of the bilayer discretised in X2; forms of harmonic ``n`` fields."""

    def __init__(self, bilayer: Bilayer, kh, res: Resolution = DEFAULT_RES):
        self.bilayer, self.kh, self.res = bilayer, kh, res
        self.r_m, self.r_g, self.nu = bilayer.r_m, bilayer.growth_ratio, bilayer.nu
        self.lam_f, self.lam_s = bilayer.lam_f, bilayer.lam_s
        ends, self.is_film = _mesh(kh, res)
        p = res.p
        nq = 2 * p + 2
        xg, wg = np.polynomial.legendre.leggauss(nq)
        N, dN = _lagrange(_gll(p), xg)
        h = np.diff(ends)
        self.n_el = len(h)
        self.n_nodes = self.n_el * p + 1
        self.X2q = ends[:-1, None] + 0.5 * (xg[None, :] + 1) * h[:, None]  # (e, q)
        self.wq = 0.5 * h[:, None] * wg[None, :]  # (e, q)
        self.N = np.broadcast_to(N, (self.n_el, nq, p + 1))  # (e, q, a)
        self.dN = dN[None, :, :] * (2.0 / h)[:, None, None]
        self.nodes = np.arange(self.n_el)[:, None] * p + np.arange(p + 1)[None, :]
        th = 2 * np.pi * np.arange(NTHETA) / NTHETA
        self.theta = th
        self.top = self.n_nodes - 1
        self._grad_cache = {}

    # --- material at the pre-state -------------------------------------------------------
    def _layer_F(self, g, mu, lam):
        b = vertical_elastic_stretch(g, mu, lam)
        return np.diag([1.0, (1.0 + g) * b])

    def tensors(self, g_f, order):
        """Per-element flattened derivative tensor of ``Wbar`` (order 2, 3 or 4)."""
        out = []
        for film in (False, True):
            g, mu, lam = (g_f, 1.0, self.lam_f) if film else (self.r_g * g_f, self.r_m, self.lam_s)
            F = self._layer_F(g, mu, lam)
            if order == 2:
                T = moduli(F / (1.0 + g), mu, lam).reshape(4, 4)
            elif order == 3:
                T = moduli3_grown(F, g, mu, lam)
            else:
                T = moduli4_grown(F, g, mu, lam)
            out.append(T)
        return np.where(self.is_film.reshape((-1,) + (1,) * out[0].ndim), out[1], out[0])

    # --- gradients -----------------------------------------------------------------------
    def basis_gradients(self, n):
        """``G[e, a, c, q, t, x]``: gradient component ``x`` (flattened F index) of local basis
        function ``a``, displacement component ``c`` (0: U1 sin, 1: U2 cos), harmonic ``n``."""
        k = self.kh
        c = np.cos(n * self.theta)
        s = np.sin(n * self.theta)
        e, q, a = self.N.shape
        G = np.zeros((e, a, 2, q, NTHETA, 4))
        N = self.N.transpose(0, 2, 1)[..., None]  # (e, a, q, 1)
        dN = self.dN.transpose(0, 2, 1)[..., None]
        G[:, :, 0, :, :, 0] = n * k * N * c  # u1,1
        G[:, :, 0, :, :, 1] = dN * s  # u1,2
        G[:, :, 1, :, :, 2] = -n * k * N * s  # u2,1
        G[:, :, 1, :, :, 3] = dN * c  # u2,2
        return G

    def dof_map(self):
        """Global dof of (element, local node, component): 2 per node, node-major."""
        return 2 * self.nodes[:, :, None] + np.arange(2)[None, None, :]

    def field_gradient(self, G, U):
        """Gradient ``(e, q, t, 4)`` of the global field ``U`` in the harmonic of ``G``."""
        Ue = U[self.dof_map()]  # (e, a, c)
        return np.einsum("eacqtx,eac->eqtx", G, Ue)

    def stiffness(self, g_f, n):
        """E2 matrix of harmonic ``n`` (dense, all dofs)."""
        G = self._grad_cache.get(n)
        if G is None:
            G = self._grad_cache[n] = self.basis_gradients(n)
        A = self.tensors(g_f, 2)
        e, a, c, q, t, x = G.shape
        Gm = G.reshape(e, a * c, q, t, x)
        GA = np.matmul(Gm, A[:, None, None, :, :])  # (e, ac, q, t, 4)
        GA *= (self.wq / NTHETA)[:, None, :, None, None]
        Ke = np.matmul(GA.reshape(e, a * c, -1), Gm.reshape(e, a * c, -1).transpose(0, 2, 1))
        ndof = 2 * self.n_nodes
        K = np.zeros((ndof, ndof))
        dm = self.dof_map().reshape(self.n_el, -1)
        for e in range(self.n_el):  # 1-D assembly of ~20 small blocks, not a hot path
            K[np.ix_(dm[e], dm[e])] += Ke[e]
        return K

    def free_dofs(self, n):
        """Bottom clamped (truncated half-space); for n = 0 only U2 carries energy."""
        ndof = 2 * self.n_nodes
        free = np.ones(ndof, bool)
        free[[0, 1]] = False
        if n == 0:
            free[0::2] = False
        return np.flatnonzero(free)


@dataclass
class C1Result:
    mu_ratio: float
    growth_ratio: float
    nu: float
    c1: float
    g_f_cr: float  # exact (Stroh) critical growth at kh_cr
    g_f_cr_discrete: float  # of the X2 discretisation
    kh_cr: float
    supercritical: bool
    C4: float
    dE2_dg: float
    normalisation: str
    resolution: dict
    runtime_s: float

    def to_dict(self):
        return asdict(self)


def _critical_mode(strip: BilayerStrip, g0):
    """Discrete critical growth and mode by a bordered solve: ``K V + sigma e_top = 0`` with
    ``V_top = 1`` (top U2 dof); ``sigma(g)`` vanishes where ``K`` is singular and the bordered
    matrix stays regular there. Secant iteration from the exact Stroh value. (An
    eigen-solver would be polluted by the tiny, mass-free eigenvalues of deep elements.)"""
    free = strip.free_dofs(1)
    itop = int(np.flatnonzero(free == 2 * strip.top + 1)[0])

    def solve(g):
        # bordered system [[K, e], [e^T, 0]] [V; sigma] = [0; 1]: regular at the critical point
        K = strip.stiffness(g, 1)[np.ix_(free, free)]
        n = len(free)
        M = np.zeros((n + 1, n + 1))
        M[:n, :n] = K
        M[itop, n] = M[n, itop] = 1.0
        rhs = np.zeros(n + 1)
        rhs[n] = 1.0
        x = np.linalg.solve(M, rhs)
        # rounding level of sigma: a perturbation |dK| <= eps |K| moves it by V^T dK V
        noise = quadratic_form_level(K, x[:n])
        return x[n], x[:n], noise

    g_a, g_b = g0, g0 * (1.0 + 1e-7)
    s_a, _, _ = solve(g_a)
    s_b, u, noise = solve(g_b)
    for _ in range(30):
        # stop once sigma is inside its rounding noise (a step from noise means nothing) or
        # the step is below a few ulp of g
        if abs(s_b) <= noise:
            break
        if s_b == s_a:
            raise crit.CriticalStateError(
                f"critical mode of the X2 discretisation: sigma stalled at {s_b:.3g} (rounding "
                f"level {noise:.3g}) near g_f = {g_b:.10g}"
            )
        step = s_b * (g_b - g_a) / (s_b - s_a)
        g_a, s_a = g_b, s_b
        g_b = g_b - step
        s_b, u, noise = solve(g_b)
        if abs(step) <= 8 * EPS * abs(g_b):
            break
    else:
        raise crit.CriticalStateError(
            f"critical mode of the X2 discretisation: the secant from g_f = {g0:.10g} did not "
            f"reach sigma's rounding level ({abs(s_b):.3g} > {noise:.3g}) in 30 steps"
        )
    U = np.zeros(2 * strip.n_nodes)
    U[free] = u
    return g_b, U


def _dA_dg(strip: BilayerStrip, g):
    h = 1e-5 * (1.0 + g)
    return (strip.tensors(g + h, 2) - strip.tensors(g - h, 2)) / (2 * h)


def koiter(strip: BilayerStrip, g_c, V):
    """``(C4, E2'[v,v])`` for the critical mode ``V`` (normalised) at ``g_c``."""
    G1 = strip.basis_gradients(1)
    strip._grad_cache[1] = G1
    Hv = strip.field_gradient(G1, V)  # (e, q, t, 4)
    B = strip.tensors(g_c, 3)
    Cc = strip.tensors(g_c, 4)
    wq = strip.wq
    vv = np.einsum("eqtx,eqty->eqtxy", Hv, Hv)
    e4 = np.einsum("exyzw,eqtxy,eqtzw,eq->", Cc, vv, vv, wq, optimize=True) / NTHETA
    T = np.einsum("exyz,eqtxy->eqtz", B, vv, optimize=True)  # B : v v, (e, q, t, 4)
    half_wFw = 0.0
    for n in (0, 2):
        Gn = strip._grad_cache.get(n)
        if Gn is None:
            Gn = strip._grad_cache[n] = strip.basis_gradients(n)
        Fe = 0.5 * np.einsum("eacqtz,eqtz,eq->eac", Gn, T, wq, optimize=True) / NTHETA
        F = np.zeros(2 * strip.n_nodes)
        np.add.at(F, strip.dof_map(), Fe)
        K = strip.stiffness(g_c, n)
        free = strip.free_dofs(n)
        W = np.linalg.solve(K[np.ix_(free, free)], -F[free])
        half_wFw += 0.5 * W @ F[free]  # -1/2 E2[w,w] = +1/2 W.F
    C4 = e4 / 24.0 + half_wFw
    dE2 = np.einsum("exy,eqtxy,eq->", _dA_dg(strip, g_c), vv, wq) / NTHETA
    return C4, dE2


def c1_coefficient(
    bilayer: Bilayer, res: Resolution = DEFAULT_RES, kh=None, check_tol=1e-3
) -> C1Result:
    """``c1`` at the local minimum ``kh_f > 0`` of ``g_f(kh_f)`` (also when Biot is global)."""
    t0 = time.perf_counter()
    if kh is None:
        loc, _ = crit.sinusoidal_minimum(bilayer, "c1")
        kh, g_exact = loc.kh, loc.g_f
    else:
        g_exact = crit.lowest_root(kh, bilayer)
    strip = BilayerStrip(bilayer, kh, res)
    g_h, V = _critical_mode(strip, g_exact)
    if abs(g_h - g_exact) > check_tol * g_exact:
        raise crit.CriticalStateError(
            f"X2 discretisation {res} misses the critical growth ({g_h:.6g} vs exact "
            f"{g_exact:.6g}); refine the resolution"
        )
    C4, dE2 = koiter(strip, g_h, V)
    if not dE2 < 0:
        raise crit.CriticalStateError(f"E2'[v,v] = {dE2:g} >= 0: the mode is not load-softening")
    c1 = -4.0 * C4 / dE2
    return C1Result(
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        nu=bilayer.nu,
        c1=float(c1),
        g_f_cr=float(g_exact),
        g_f_cr_discrete=float(g_h),
        kh_cr=float(kh),
        supercritical=bool(c1 > 0),
        C4=float(C4),
        dE2_dg=float(dE2),
        normalisation=NORMALISATION,
        resolution=asdict(res),
        runtime_s=time.perf_counter() - t0,
    )


def local_minimum_limit(mu_ratio, nu=0.49, r_max=50.0, tol=1e-6):
    """Growth ratio at which the local minimum of ``g_f(kh)`` (followed up from ``r_g = 0``)
    first disappears, or ``r_max``. ``None`` if there is none even at ``r_g = 0``."""
    if crit.local_minimum(Bilayer(mu_ratio, 0.0, nu)) is None:
        return None
    lo, r = 0.0, 0.5
    while r < r_max and crit.local_minimum(Bilayer(mu_ratio, r, nu)) is not None:
        lo, r = r, r * 1.5
    hi = min(r, r_max)
    if hi == r_max and crit.local_minimum(Bilayer(mu_ratio, r_max, nu)) is not None:
        return r_max
    while hi - lo > tol * max(1.0, hi):
        mid = 0.5 * (lo + hi)
        if crit.local_minimum(Bilayer(mu_ratio, mid, nu)) is not None:
            lo = mid
        else:
            hi = mid
    return lo


def c1_boundary(mu_ratio, nu=0.49, res: Resolution = DEFAULT_RES, r_max=50.0, xtol=1e-9):
    """Growth ratio where ``c1 = 0`` for this stiffness ratio (``None`` if ``c1`` keeps its
    sign over every ``r_g`` with a local minimum). ``c1`` decreases with ``r_g``."""
    from scipy.optimize import brentq

    r_top = local_minimum_limit(mu_ratio, nu, r_max)
    if r_top is None:
        return None

    def f(r):
        return c1_coefficient(Bilayer(mu_ratio, r, nu), res).c1

    f0 = f(0.0)
    if f0 <= 0:
        return 0.0 if f0 == 0 else None
    grid = np.unique(
        np.concatenate(
            [
                np.linspace(0.0, min(r_top, 4.0), 9)[1:],
                np.geomspace(4.0, r_top, 8) if r_top > 4 else [],
            ]
        )
    )
    # c1 falls steeply as the local minimum flattens out near r_top: probe close to it too
    grid = np.unique(
        np.concatenate(
            [grid[grid < 0.9 * r_top], r_top * np.array([0.9, 0.95, 0.98, 0.99, 0.995, 0.999])]
        )
    )
    a = 0.0
    for r in grid:
        if f(r) <= 0:
            return brentq(f, a, r, xtol=xtol, rtol=1e-12)
        a = r
    return None


def transition_point(nu=0.49, res: Resolution = DEFAULT_RES, bracket=(2.0, 30.0), xtol=1e-7):
    """Stiffness ratio where the ``c1 = 0`` curve meets the Biot threshold curve, and the
    growth ratio there. Below it the critical mode on the c1 = 0 boundary is sinusoidal."""
    from scipy.optimize import brentq

    from wrinkle.errors import InputError

    def h(m):
        rc, rb = c1_boundary(m, nu, res), crit.biot_threshold(m, nu)
        if rc is None or rb is None:
            which = "c1 = 0 boundary" if rc is None else "Biot threshold"
            raise InputError(
                f"no {which} at mu_f/mu_s = {m:g} (nu = {nu:g}): the bracket {bracket} holds no "
                "meeting point of the two curves"
            )
        return math.log(rc / rb)

    lo, hi = bracket
    h_lo, h_hi = h(lo), h(hi)
    if h_lo * h_hi > 0:
        raise InputError(
            f"the c1 = 0 curve and the Biot threshold do not cross in mu_f/mu_s in [{lo:g}, "
            f"{hi:g}] (log ratio {h_lo:.3g} and {h_hi:.3g} at the ends)"
        )
    m = brentq(h, lo, hi, xtol=xtol, rtol=1e-10)
    return m, c1_boundary(m, nu, res)


_SUMMARY_KEYS = (
    "mu_ratio",
    "growth_ratio",
    "nu",
    "c1",
    "g_f_cr",
    "kh_cr",
    "supercritical",
    "normalisation",
    "g_f_cr_discrete",
    "C4",
    "dE2_dg",
    "resolution",
    "runtime_s",
)


def c1_summary(bilayer: Bilayer) -> dict:
    """The JSON summary of ``wrinkle c1``: :func:`c1_coefficient` of the sinusoidal branch at
    the local minimum, labelled with the globally critical mode (``critical_mode``). Above
    the Biot threshold the Biot mode bifurcates first: ``g_f_cr`` is then the Biot growth and
    ``supercritical`` None (c1 is not the bilayer's verdict), the sinusoidal branch's values
    moved to ``g_f_local`` / ``supercritical_local`` with a ``note``.
    ``nu_beyond_resolved_limit``: ``1 - 2 nu`` below :data:`NU_GAP_RESOLVED` (logged)."""
    r = c1_coefficient(bilayer)
    cs = crit.critical_state(bilayer)
    near = 1 - 2 * bilayer.nu < NU_GAP_RESOLVED
    if near:
        logging.getLogger(__name__).warning(
            "nu = %s: 1 - 2 nu < %g, closer to 1/2 than c1 is resolved (rounding of the "
            "volumetric terms); c1 may be off by more than 1e-4 relative",
            bilayer.nu,
            NU_GAP_RESOLVED,
        )
    out = {k: getattr(r, k) for k in _SUMMARY_KEYS}
    out["critical_mode"] = cs.mode
    out["nu_beyond_resolved_limit"] = near
    if cs.mode == "biot":
        out["g_f_local"] = out.pop("g_f_cr")
        out["supercritical_local"] = out.pop("supercritical")
        out["g_f_cr"] = cs.g_f_cr
        out["supercritical"] = None
        out["note"] = (
            f"above the Biot threshold: the Biot mode is critical at g_f = {cs.g_f_cr:.6g}, "
            f"below the local minimum {r.g_f_cr:.6g}; c1 describes the sinusoidal branch there"
        )
    return out
