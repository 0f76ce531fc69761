r"""The periodic sinusoidal wrinkle of the infinite bilayer and its Bloch-Floquet stability.

*Branch.* In the wrinkle's symmetry class (u1 odd, u2 even about a crest) the equilibrium
``R(U, g_f) = dE/dU = 0`` of one wavelength is a continuation problem
(:class:`WrinkleProblem`) for the engine of :mod:`wrinkle.continuation`: the flat path is
followed from below the critical growth, its first bifurcation (B1, the cell's discrete
critical growth: the exact Stroh value to the cell's resolution) switched onto, and the
wrinkled branch followed in ``g_f`` with the crest at ``X1 = 0`` (``U2^1(h_f) > 0``).

*Stability.* A perturbation ``exp(i q X1) w(X1, X2)`` with ``w`` k-periodic sees the Hessian
block ``H(q)`` (:meth:`~wrinkle.bloch.cell.Cell.bloch_basis`); the wrinkle is stable when every
block with ``0 < q <= k/2`` is positive definite. ``H(q) = H_0 + q H_1 + q^2 H_2`` exactly (the
X1-derivative of a basis function is ``i (n k + q)`` times it), so one state costs three
assemblies and one banded eigenvalue per ``q``; with ``i`` on the u1 functions the block is
real symmetric (the wrinkle's reflection times complex conjugation commutes with it). At
``q = k/2`` the block splits into two real classes
(:meth:`~wrinkle.bloch.cell.Cell.doubling_basis`): centred on a crest or on a trough; the
lower crossing is the infinite bilayer's period doubling B2. Each crossing
``lambda_min(q) = 0`` is pinpointed by Brent's method along the arclength step that brackets
it (the equilibrium re-corrected at every iterate).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eig_banded, eigvals_banded, get_lapack_funcs
from scipy.linalg.lapack import dgbtrf, dgbtrs, dpbtrf, dpbtrs
from scipy.optimize import brentq
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigsh

from wrinkle.bloch.band import ldl, ldl_solve, quadratic_band
from wrinkle.bloch.cell import Basis, Cell, Resolution
from wrinkle.continuation.engine import Params, continuation, correct, switch
from wrinkle.continuation.problem import Factorised, Problem, SolveError
from wrinkle.rounding import EPS


class BlochError(RuntimeError):
    """The wrinkle branch or a stability crossing could not be computed (message says why)."""


def smallest_eigenvalue(ab) -> float:
    """Smallest eigenvalue of a symmetric (or Hermitian) matrix in upper band storage (LAPACK
    ``?sbevx`` / ``?hbevx``)."""
    return float(eigvals_banded(ab, lower=False, select="i", select_range=(0, 0))[0])


#: Lanczos vectors of :class:`LowestEigenvalue` (6 measured fastest on the 32-q map: fewer
#: restarts than 4, fewer solves than 8 or 12)
LANCZOS_VECTORS = 6


class LowestEigenvalue:
    """``lambda_min`` of a sequence of nearby symmetric (or Hermitian) band matrices (along a
    branch, over ``q``): Lanczos on ``(H - sigma)^-1`` with ``sigma`` below the value
    extrapolated from the previous two, checked by a Cholesky factorisation (which exists
    only if ``sigma < lambda_min``), warm-started from the previous eigenvector (the first
    call shifts from 0). Where this fails, the banded eigensolver decides. Converged to
    ``tol`` relative in ``1 / (lambda - sigma)``; ``ncv`` Lanczos vectors (with ``sigma``
    close, ``1 / (lambda - sigma)`` is well separated and a short basis converges in one
    pass)."""

    def __init__(self, tol=1e-12, ncv=LANCZOS_VECTORS):
        self.tol = tol
        self.ncv = ncv
        self.value = None
        self.previous = None
        self.vector = None

    def __call__(self, ab) -> float:
        u = ab.shape[0] - 1
        scale = float(np.max(np.abs(ab[u])))
        # sigma just below the value expected from the last two (a distant shift slows
        # Lanczos where the lowest eigenvalues cluster, as near q = 0); without one, just
        # below 0 (the question is the sign); widened until the Cholesky test passes
        ref, change = (0.0, 0.0) if self.value is None else (self.value, 0.0)
        if self.previous is not None:
            change = abs(self.value - self.previous)
            ref = min(ref, 2.0 * self.value - self.previous)
        delta = max(0.5 * abs(ref), 0.5 * change, 1e-10 * scale)
        sigma = ref - delta
        pbtrf, pbtrs = get_lapack_funcs(("pbtrf", "pbtrs"), (ab,))
        for _ in range(24):
            cb = np.array(ab, order="F")  # column-major: LAPACK factorises it in place
            cb[u] -= sigma
            cb, info = pbtrf(cb, lower=0, overwrite_ab=1)
            if info == 0:
                break
            delta *= 4.0
            sigma = ref - delta
        else:
            return self._direct(ab)
        n = ab.shape[1]
        op = LinearOperator((n, n), matvec=lambda x: pbtrs(cb, x, lower=0)[0], dtype=ab.dtype)
        v0 = self.vector if self.vector is not None and len(self.vector) == n else None
        try:
            theta, vec = eigsh(op, k=1, which="LA", v0=v0, tol=self.tol, ncv=min(n, self.ncv))
        except ArpackNoConvergence:
            return self._direct(ab)
        return self._set(float(sigma + 1.0 / theta[0].real), vec[:, 0])

    def _set(self, value, vector):
        self.previous, self.value, self.vector = self.value, value, vector
        return value

    def _direct(self, ab):
        w, v = eig_banded(ab, lower=False, select="i", select_range=(0, 0))
        return self._set(float(w[0]), v[:, 0])


def _cholesky_solve(cb, b):
    x, info = dpbtrs(cb, np.asarray(b, float), lower=0)
    if info != 0:
        raise SolveError(f"banded Cholesky solve failed (LAPACK pbtrs info {info})")
    return x


def _general_band(ab):
    """Symmetric upper band -> LAPACK general band storage with ``kl = ku = u`` (and the ``kl``
    extra rows ``gbtrf`` fills)."""
    u1, n = ab.shape
    u = u1 - 1
    G = np.zeros((3 * u + 1, n))
    G[u : 2 * u + 1] = ab
    for d in range(1, u + 1):
        G[2 * u + d, : n - d] = ab[u - d, d:]
    return G, u


def factorise_band(ab) -> Factorised:
    """The solve and the inertia of a real symmetric band matrix: LAPACK's banded Cholesky
    where it exists with every pivot ``d_j = L_jj^2`` above the rounding level of its column
    (no negative eigenvalue; the column's scale ``K_jj + sum_k L_jk^2 = 2 K_jj - d_j``), else
    ``U^T D U`` (:func:`wrinkle.bloch.band.ldl`, the negative pivots). Where a pivot of that
    falls below its rounding level (no pivoting), LU with partial pivoting solves and the
    banded eigensolver counts."""
    cb, info = dpbtrf(ab, lower=0)
    if info == 0:
        d = cb[-1] ** 2
        if np.all(d > 64 * EPS * (2 * ab[-1] - d)):
            return Factorised(solve=lambda b: _cholesky_solve(cb, b), negative=0)
    W, d, ok = ldl(ab)
    if ok:
        return Factorised(
            solve=lambda b: ldl_solve(W, d, np.asarray(b, float)), negative=int(np.sum(d < 0))
        )
    G, u = _general_band(ab)
    lu, piv, info = dgbtrf(G, u, u)
    if info != 0:
        raise SolveError(f"the banded tangent is singular (LAPACK gbtrf info {info})")
    # a vanishing pivot: the matrix is singular to rounding here; count the eigenvalues below
    # a shift at its rounding level (the count at an exactly singular point is a convention)
    shifted = ab.copy()
    shifted[-1] -= 64 * EPS * np.max(np.abs(ab[-1]))
    _, d2, ok2 = ldl(shifted)
    if ok2:
        neg = int(np.sum(d2 < 0))
    else:
        neg = len(eigvals_banded(ab, lower=False, select="v", select_range=(-np.inf, 0.0)))

    def solve(b):
        x, info2 = dgbtrs(lu, u, u, np.asarray(b, float), piv)
        if info2 != 0:
            raise SolveError(f"banded solve failed (LAPACK gbtrs info {info2})")
        return x

    return Factorised(solve=solve, negative=neg)


class WrinkleProblem(Problem):
    """The cell's equilibrium in the symmetric class as a continuation problem in
    ``(U, g_f)``: the residual, its banded Jacobian and ``dR/dg_f`` (analytic)."""

    def __init__(self, cell: Cell):
        self.cell = cell
        self.basis = cell.symmetric_basis()
        self.weights = cell.weights(self.basis)
        b = self.basis  # every factor by its modulus: the rounding scales of the sums
        self._abs_basis = Basis(b.comp, np.abs(b.T), np.abs(b.D), b.order, "abs")
        self._cache = None

    def _state(self, u, p):
        c = self._cache
        if c is not None and c[1] == p and np.array_equal(c[0], u):
            return c[2]
        F = self.cell.deformation(u, self.basis)
        W, P, A = self.cell.material(F, p)
        st = {"F": F, "W": W, "P": P, "A": A}
        self._cache = (u.copy(), p, st)
        return st

    def residual(self, u, p):
        return self.cell.gradient(self._state(u, p)["P"], self.basis)

    def jacobian(self, u, p):
        st = self._state(u, p)
        if not np.all(np.isfinite(st["W"])):
            raise SolveError("a material point inverted (det F <= 0)")
        return self.cell.hessian_band(st["A"], self.basis)

    def dp(self, u, p):
        st = self._state(u, p)
        dP = self.cell.growth_derivative(st["F"], st["P"], st["A"], p)
        return self.cell.gradient(dP, self.basis)

    def residual_floor(self, u, p):
        st = self._state(u, p)
        absb = self._abs_basis
        return EPS * float(np.linalg.norm(self.cell.gradient(np.abs(st["P"]), absb, True)))

    def residual_bound(self, u, p):
        """``eps |G(|A| |F|_u + |P|)|``: the stress ``P`` rounds by ``eps`` of the moduli
        times the rounding scale of the deformation gradient, ``|F|_u = I + |N'| |U| |D|``
        (``F`` is a sum of terms of ``U``, large at depth where the grown state's
        displacements are, that cancel to ``O(1)``), summed as the residual's own terms
        (``G`` with every factor by its modulus). Where ``P`` is small (near the grown
        state) this is what rounds, not ``P``: at the c1 fit's start Newton stalls
        4-10 times above ``eps |G(|P|)|``."""
        st = self._state(u, p)
        c, absb = self.cell, self._abs_basis
        F = c.deformation(np.asarray(u, float), absb, absolute=True)
        A = np.abs(st["A"])
        AF = np.einsum("...ij,...j->...i", A, F.reshape(A.shape[:-1]))
        return EPS * float(np.linalg.norm(c.gradient(AF + np.abs(st["P"]), absb, True)))

    def factorise(self, J):
        return factorise_band(J)

    def energy(self, u, p):
        return self.cell.energy(self._state(u, p)["W"])

    def amplitude(self, u) -> float:
        """``U2^1`` at the film surface (units h_f): the wrinkle's first-harmonic deflection."""
        nb = self.basis.size
        j = int(np.flatnonzero((self.basis.comp == 1) & (self.basis.order == 1))[0])
        return float(u.reshape(-1, nb)[-1, j])

    def shift_half_period(self, u):
        """The same wrinkle moved by half a period (crest <-> trough): harmonic ``n`` times
        ``(-1)^n``."""
        s = np.where(self.basis.order % 2 == 0, 1.0, -1.0)
        return (u.reshape(-1, self.basis.size) * s).ravel()

    # --- stability blocks -----------------------------------------------------------------
    def doubling_eigenvalue(self, u, p, centre, solver=None):
        """Smallest eigenvalue of the period-doubling block of one class at ``(u, p)``
        (``solver``: a :class:`LowestEigenvalue` warm from a nearby state)."""
        A = self._state(u, p)["A"]
        ab = self.cell.hessian_band(A, self._basis(centre))
        return (solver or smallest_eigenvalue)(ab)

    def _basis(self, key):
        """The stability bases, built once per problem (with their Fourier-product caches):
        a doubling class by its centre, a Bloch block by its ``q``."""
        cache = self.__dict__.setdefault("_bases", {})
        if key not in cache:
            cell = self.cell
            cache[key] = cell.doubling_basis(key) if isinstance(key, str) else cell.bloch_basis(key)
        return cache[key]

    def bloch_blocks(self, u, p):
        """``(H_0, H_1, H_2)`` with ``H(q) = H_0 + q H_1 + q^2 H_2`` (band storage)."""
        A = self._state(u, p)["A"]
        k = self.cell.kh
        H0, Hp, Hm = (self.cell.hessian_band(A, self._basis(q)) for q in (0.0, k, -k))
        return H0, (Hp - Hm) / (2 * k), (Hp + Hm - 2 * H0) / (2 * k * k)

    def bloch_eigenvalues(self, u, p, qs, solvers=None):
        """``lambda_min(H(q))`` for every ``q`` in ``qs`` (``solvers``: one
        :class:`LowestEigenvalue` per ``q``, warm from a nearby state)."""
        H0, H1, H2 = (np.asfortranarray(H) for H in self.bloch_blocks(u, p))
        solvers = solvers or [smallest_eigenvalue] * len(qs)
        H = np.empty_like(H0, order="F")
        return np.array(
            [f(quadratic_band(H0, H1, H2, q, H)) for q, f in zip(qs, solvers, strict=True)]
        )


@dataclass
class BranchPoint:
    u: np.ndarray = field(repr=False)
    g_f: float
    tangent: np.ndarray = field(repr=False)
    amplitude: float
    negative: int  # negative eigenvalues within the symmetric class (the q = 0 even block)


@dataclass
class Crossing:
    """A stability crossing on the branch: growth, surface amplitude, branch point index."""

    g_f: float
    amplitude: float
    index: int
    u: np.ndarray = field(repr=False, default=None)


def _step_length(problem, a: BranchPoint, b: BranchPoint) -> float:
    """Arclength coordinate of ``b`` on the step from ``a`` (its projection on ``a``'s
    tangent, as the engine's predictor-corrector places it)."""
    t = a.tangent
    return problem.inner(t[:-1], b.u - a.u) + float(t[-1] * (b.g_f - a.g_f))


class WrinkleBranch:
    """The wrinkled branch of one cell from B1 onwards, extended on demand."""

    def __init__(self, cell: Cell, g_guess: float, prm: Params | None = None):
        self.cell = cell
        self.problem = WrinkleProblem(cell)
        self.prm = prm or Params(
            ds=0.05, ds_max=0.3, corrector_ratio=0.3, newton_tol=1e-11, pin_tol=1e-12
        )
        t0 = time.perf_counter()
        self.b1_g, self.points = self._start(g_guess)
        self.runtime = time.perf_counter() - t0
        self.stop = ""

    def _start(self, g_guess):
        pb = self.problem
        n = pb.basis.size * (self.cell.n_nodes - 1)
        flat_prm = Params(
            **{
                **self.prm.__dict__,
                "stop_at_bifurcation": True,
                "p_max": 2.0 * g_guess,
                "max_steps": 200,
            }
        )
        flat = continuation(pb, np.zeros(n), 0.85 * g_guess, flat_prm)
        events = [e for e in flat.events if e.kind == "bifurcation"]
        if not events:
            raise BlochError(f"no bifurcation of the flat cell below g_f = {2 * g_guess:.4g}")
        ev = events[0]
        kids = switch(
            pb, ev, Params(**{**self.prm.__dict__, "detect": False}), eps=0.02, max_steps=1
        )
        if not kids:
            raise BlochError(f"could not switch onto the wrinkled branch at g_f = {ev.p:.6g}")
        pt = kids[0].points[-1]
        u, t = pt.u, pt.tangent
        if pb.amplitude(u) < 0:  # the crest at X1 = 0: the half-period shifted copy
            u = pb.shift_half_period(u)
            t = np.append(pb.shift_half_period(t[:-1]), t[-1])
        return float(ev.p), [self._point(u, pt.p, t, pt.negative)]

    def _point(self, u, g, t, negative):
        return BranchPoint(u, float(g), t, self.problem.amplitude(u), int(negative))

    def extend(self, steps=8):
        """Continue the branch by up to ``steps`` accepted steps (without the engine's own
        event detection: the Bloch blocks are evaluated here)."""
        last = self.points[-1]
        ds = self.prm.ds
        if len(self.points) > 1:  # resume with the last accepted step length
            ds = min(self.prm.ds_max, 1.5 * _step_length(self.problem, self.points[-2], last))
        prm = Params(**{**self.prm.__dict__, "detect": False, "max_steps": steps, "ds": ds})
        t0 = time.perf_counter()
        br = continuation(self.problem, last.u, last.g_f, prm, t0=last.tangent)
        self.runtime += time.perf_counter() - t0
        self.stop = br.stop
        new = [self._point(p.u, p.p, p.tangent, p.negative) for p in br.points[1:]]
        if not new:
            raise BlochError(f"the wrinkled branch stops at g_f = {last.g_f:.6g} ({br.stop})")
        self.points.extend(new)
        return new

    def state_at(self, i, l):
        """The equilibrium at arclength ``l`` on the step from point ``i``: ``(u, g_f)``."""
        a = self.points[i]
        up = a.u + l * a.tangent[:-1]
        pp = a.g_f + l * a.tangent[-1]
        out = correct(self.problem, up, pp, a.tangent, self.prm, anchor=(up, pp), reuse=False)
        if out is None:
            raise BlochError(f"corrector failed near g_f = {pp:.6g}")
        return out[0], out[1]

    def crossing(self, i, f_lo, f_hi, test, xtol=1e-11):
        """Pinpoint ``test(u, g) = 0`` on the step ``i -> i+1`` (Brent on arclength)."""
        a, b = self.points[i], self.points[i + 1]
        lb = _step_length(self.problem, a, b)
        cache = {}

        def f(l):
            if l == 0.0:
                return f_lo
            if l == lb:
                return f_hi
            u, g = self.state_at(i, l)
            cache[l] = (u, g)
            return test(u, g)

        l_star = brentq(f, 0.0, lb, xtol=xtol * max(1.0, abs(lb)), rtol=4 * EPS, maxiter=100)
        u, g = cache.get(l_star) or self.state_at(i, l_star)
        return Crossing(float(g), self.problem.amplitude(u), i, u)


@dataclass
class DoublingResult:
    g_f_cr: float
    kh: float
    classes: dict  # centre -> Crossing
    branch: WrinkleBranch = field(repr=False)
    lambdas: dict = field(repr=False, default_factory=dict)  # centre -> per branch point
    runtime_s: float = 0.0
    stable_to: dict = field(default_factory=dict)  # centre -> g_f reached without a crossing

    @property
    def g_f(self) -> float:
        return min(c.g_f for c in self.classes.values())

    @property
    def centre(self) -> str:
        return min(self.classes, key=lambda k: self.classes[k].g_f)


def period_doubling(
    cell: Cell, g_guess: float, g_max=None, branch=None, centres=("crest", "trough")
) -> DoublingResult:
    """The period-doubling crossings of the classes ``centres`` on the wrinkled branch (with
    both, B2 is the lower).

    Raises :class:`BlochError` if a class has not lost stability by ``g_max`` (default
    ``max(4 g_f(B1), 0.6)``: growth beyond 60 % with the wrinkle still stable is outside this
    model's range) or the branch ends first."""
    centres = tuple(centres)
    t0 = time.perf_counter()
    br = branch or WrinkleBranch(cell, g_guess)
    pb = br.problem
    solver = {c: LowestEigenvalue() for c in centres}
    lam = {
        c: [pb.doubling_eigenvalue(br.points[0].u, br.points[0].g_f, c, solver[c])] for c in centres
    }
    found = {}
    reached = None  # where the search ended with a class still stable
    i = 0
    while len(found) < len(centres) and reached is None:
        while i + 1 >= len(br.points):
            limit = g_max if g_max is not None else max(4.0 * br.b1_g, 0.6)
            stop = None
            if br.points[-1].g_f > limit:
                stop = f"the limit {limit:.3g}"
            else:
                try:
                    br.extend()
                except BlochError as exc:
                    stop = str(exc)
            if stop is not None:
                if not found:  # nothing to report
                    raise BlochError(
                        f"no period doubling up to g_f = {br.points[-1].g_f:.5g} ({stop})"
                    )
                reached = (br.points[-1].g_f, stop)
                break
        if reached is not None:
            break
        for c in centres:
            if len(lam[c]) < i + 2:
                p1 = br.points[i + 1]
                lam[c].append(pb.doubling_eigenvalue(p1.u, p1.g_f, c, solver[c]))
        for c in centres:
            if c in found:
                continue
            lo, hi = lam[c][i], lam[c][i + 1]
            if lo > 0 >= hi:
                found[c] = br.crossing(
                    i, lo, hi, lambda u, g, c=c: pb.doubling_eigenvalue(u, g, c, solver[c])
                )
            elif i == 0 and lo <= 0:
                found[c] = Crossing(br.b1_g, 0.0, 0, br.points[0].u)  # unstable from B1
        i += 1
    return DoublingResult(
        g_f_cr=br.b1_g,
        kh=cell.kh,
        classes=found,
        branch=br,
        lambdas=lam,
        runtime_s=time.perf_counter() - t0,
        stable_to={c: reached[0] for c in centres if c not in found} if reached else {},
    )


@dataclass
class StabilityMap:
    """``lambda_min(q, g_f)`` along the branch and the stability boundary ``g_f(q)``."""

    q_over_k: np.ndarray
    g_f: np.ndarray  # branch points
    amplitude: np.ndarray
    lambda_min: np.ndarray  # (point, q)
    boundary_g_f: np.ndarray  # per q: first loss of stability (nan: none on the branch)
    boundary_amplitude: np.ndarray
    runtime_s: float
    branch: WrinkleBranch = field(repr=False, default=None)


def q_grid(n: int) -> np.ndarray:
    """``n`` Bloch numbers ``q/k`` in ``(0, 1/2]``: ``j / (2n)``, ``j = 1..n``."""
    return np.arange(1, n + 1) / (2.0 * n)


def stability_map(branch: WrinkleBranch, q_over_k, g_end: float, interior=2) -> StabilityMap:
    """Extend ``branch`` to ``g_end``, evaluate every Bloch block at every point, and find
    the stability boundary ``g_f(q)``: the first step on which ``lambda_min(q)`` changes
    sign gets ``interior`` more equilibria (at equal arclength fractions, shared by every
    ``q`` whose sign changes there), and the root is that of the polynomial through the
    step's ``interior + 2`` values in arclength (``g_f`` and the amplitude interpolated
    alike). The interpolant is local: ``lambda_min`` has kinks where two eigenvalues cross
    (a spline through the whole branch feels them on neighbouring steps).

    At ``q = k/2`` the block splits into the two real period-doubling classes, whose lowest
    eigenvalues cross each other along the branch; each class is rooted on its own (the
    column holds ``2 min`` of the two: an exponential basis function has twice the mean
    square of a sine)."""
    t0 = time.perf_counter()
    pb = branch.problem
    while branch.points[-1].g_f < g_end:
        branch.extend(steps=2)
    q_over_k = np.asarray(q_over_k, float)
    half = np.isclose(q_over_k, 0.5, rtol=0, atol=1e-12)
    qs = q_over_k[~half] * branch.cell.kh
    solvers = [LowestEigenvalue(tol=1e-9) for _ in qs]
    first = LowestEigenvalue(tol=1e-9)  # the first point: warm from q to q
    pts = branch.points
    lam = np.empty((len(pts), len(q_over_k)))
    H0, H1, H2 = pb.bloch_blocks(pts[0].u, pts[0].g_f)
    first_values = []
    for q, f in zip(qs[::-1], solvers[::-1], strict=True):
        first_values.append(first(H0 + q * H1 + q * q * H2))
        f.value, f.vector = first.value, first.vector
    lam[0, ~half] = first_values[::-1]
    centres = ("crest", "trough") if half.any() else ()
    class_solvers = {c: LowestEigenvalue(tol=1e-9) for c in centres}
    lam_class = {c: np.empty(len(pts)) for c in centres}
    for i, p in enumerate(pts):
        if i:
            lam[i, ~half] = pb.bloch_eigenvalues(p.u, p.g_f, qs, solvers)
        for c in centres:
            lam_class[c][i] = pb.doubling_eigenvalue(p.u, p.g_f, c, class_solvers[c])
        if centres:
            lam[i, half] = 2.0 * min(lam_class[c][i] for c in centres)
    # the columns to root: every q off k/2, and each class at k/2
    columns = [
        (lam[:, j], q, solvers[n])
        for n, (j, q) in enumerate(zip(np.flatnonzero(~half), qs, strict=True))
    ]
    columns += [(lam_class[c], c, class_solvers[c]) for c in centres]
    step_of = []
    for col, _, _ in columns:
        idx = np.flatnonzero((col[:-1] > 0) & (col[1:] <= 0))
        step_of.append(-1 if col[0] <= 0 else (int(idx[0]) if idx.size else None))
    roots = [None] * len(columns)
    for i in sorted({s for s in step_of if s is not None and s >= 0}):
        a, b = pts[i], pts[i + 1]
        lb = _step_length(pb, a, b)
        ls = lb * np.arange(interior + 2) / (interior + 1)
        states = [(a.u, a.g_f)] + [branch.state_at(i, l) for l in ls[1:-1]] + [(b.u, b.g_f)]
        g_loc = np.array([g for _, g in states])
        a_loc = np.array([pb.amplitude(u) for u, _ in states])
        here = [n for n, s in enumerate(step_of) if s == i]
        vals = {n: [columns[n][0][i]] for n in here}
        for u, g in states[1:-1]:
            blocks = None
            for n in here:
                col, key, f = columns[n]
                f.value, f.previous = col[i + 1], None  # a shift below the whole step
                if isinstance(key, str):
                    vals[n].append(pb.doubling_eigenvalue(u, g, key, f))
                    continue
                blocks = blocks or pb.bloch_blocks(u, g)
                vals[n].append(f(blocks[0] + key * blocks[1] + key * key * blocks[2]))
        for n in here:
            y = np.array(vals[n] + [columns[n][0][i + 1]])
            poly = np.polynomial.Polynomial.fit(ls, y, len(ls) - 1)
            # the first sub-interval whose values change sign (a dip inside the step comes
            # first); a value of exactly zero is the root
            k = int(np.flatnonzero((y[:-1] > 0) & (y[1:] <= 0))[0])
            if y[k + 1] == 0.0 or poly(ls[k + 1]) >= 0.0:
                l_star = float(ls[k + 1])
            else:
                l_star = brentq(poly, ls[k], ls[k + 1], xtol=1e-14 * max(1.0, lb))
            g_poly = np.polynomial.Polynomial.fit(ls, g_loc, len(ls) - 1)
            a_poly = np.polynomial.Polynomial.fit(ls, a_loc, len(ls) - 1)
            roots[n] = (float(g_poly(l_star)), float(a_poly(l_star)))
    loss = [
        (pts[0].g_f, pts[0].amplitude)
        if s == -1
        else (roots[n] if s is not None else (np.nan, np.nan))
        for n, s in enumerate(step_of)
    ]
    bg = np.full(len(q_over_k), np.nan)
    ba = np.full(len(q_over_k), np.nan)
    off = np.flatnonzero(~half)
    for n, j in enumerate(off):
        bg[j], ba[j] = loss[n]
    if centres:
        g_half, a_half = min(loss[len(off) :], key=lambda x: np.inf if np.isnan(x[0]) else x[0])
        bg[half], ba[half] = g_half, a_half
    return StabilityMap(
        q_over_k=q_over_k,
        g_f=np.array([p.g_f for p in pts]),
        amplitude=np.array([p.amplitude for p in pts]),
        lambda_min=lam,
        boundary_g_f=bg,
        boundary_amplitude=ba,
        runtime_s=time.perf_counter() - t0,
        branch=branch,
    )


#: the branch points' residual tolerance for the c1 fit (floored at the rounding level): near
#: B1 the soft mode magnifies a residual r into an amplitude error ~ r / lambda_min, and
#: (g - g_cr) / A_s^2 at A_s ~ 0.02 needs g to ~1e-11. At 1e-13 Newton stalls above the
#: residual's floor estimate at the flat start (mu_f/mu_s = 2.5: |R| 1.6e-11 vs a floor of
#: 4e-14); the corrector accepts the stall because it lies below the worst-case bound
#: (:meth:`WrinkleProblem.residual_bound`, 4.5e-10). Against the Koiter c1 at the paper scene's
#: four points: 1.2e-8 .. 1.0e-7 absolute at 1e-13, 4.8e-9 .. 1.3e-6 at 1e-12
NEWTON_TOL_C1 = 1e-13


def small_amplitude_c1(cell: Cell, g_guess: float, steps=8, ds_max=0.05):
    """``c1`` of the branch itself: ``(g_f - g_f,cr) / A_s^2 = c1 + c2 A_s^2 + c3 A_s^4`` fitted
    to the first ``steps`` points (``A_s <~ 0.3``), linear and quadratic in ``A_s^2``.
    Returns ``(c1, spread of the two fits)``: the fully nonlinear equilibria checked against
    the Koiter coefficient of :mod:`wrinkle.analytic.weakly_nonlinear` (another code, another
    expansion; the normalisation is the same, ``u2(X1, h_f) = A_s cos k X1``)."""
    prm = Params(
        ds=0.02, ds_max=ds_max, corrector_ratio=0.3, newton_tol=NEWTON_TOL_C1, pin_tol=1e-12
    )
    br = WrinkleBranch(cell, g_guess, prm)
    br.extend(steps)
    A = np.array([p.amplitude for p in br.points])
    y = (np.array([p.g_f for p in br.points]) - br.b1_g) / A**2
    fits = [float(np.polyfit(A**2, y, deg)[-1]) for deg in (2, 3)]
    return fits[1], abs(fits[1] - fits[0])


def bloch_test(problem: WrinkleProblem, q: float):
    """``(u, g) -> lambda_min(H(q))`` at the state, warm from the previous call."""
    f = LowestEigenvalue()

    def test(u, g):
        H0, H1, H2 = problem.bloch_blocks(u, g)
        return f(H0 + q * H1 + q * q * H2)

    return test


def bloch_crossing(branch: WrinkleBranch, q: float):
    """The first loss of positive definiteness of the Bloch block ``q`` along the points the
    branch has (warm Lanczos point to point, Brent on the bracketing step), or ``None``."""
    test = bloch_test(branch.problem, q)

    prev = test(branch.points[0].u, branch.points[0].g_f)
    if prev <= 0:
        return Crossing(branch.b1_g, 0.0, 0, branch.points[0].u)
    for i in range(len(branch.points) - 1):
        p1 = branch.points[i + 1]
        val = test(p1.u, p1.g_f)
        if val <= 0:
            return branch.crossing(i, prev, val, test)
        prev = val
    return None


def mode_name(q_over_k: float, centre: str | None = None) -> str:
    """The instability named by its Bloch number: period doubling (1/2, with its class),
    n-tupling (1/n), otherwise the ratio."""
    names = {2: "period doubling", 3: "period tripling", 4: "period quadrupling"}
    for n, name in names.items():
        if math.isclose(q_over_k, 1.0 / n, rel_tol=1e-9):
            return f"{name} ({centre}-centred)" if n == 2 and centre else name
    return f"Bloch q/k = {q_over_k:.4g}"


__all__ = [
    "BlochError",
    "Cell",
    "Resolution",
    "WrinkleBranch",
    "WrinkleProblem",
    "period_doubling",
    "stability_map",
]
