"""The Bloch-Floquet reference (wrinkle.bloch): discretisation, forms, and the physics checks
that do not depend on it (the exact flat-state critical growth, the translation mode, two
bases of the same period-doubling block, the exact q-dependence of a Bloch block)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.bloch.band import ldl, ldl_solve, matvec, quadratic_band
from wrinkle.bloch.cell import Basis, Cell, Resolution, gauss_lobatto_nodes, lagrange_basis
from wrinkle.bloch.convergence import study_family
from wrinkle.bloch.wrinkle import (
    LowestEigenvalue,
    WrinkleBranch,
    WrinkleProblem,
    bloch_crossing,
    factorise_band,
    period_doubling,
    smallest_eigenvalue,
    stability_map,
)
from wrinkle.continuation.engine import Params

COARSE = Resolution(harmonics=4, degree=3, film_elements=2, substrate_elements=6, depth=16.0)


def dense(ab):
    """Full matrix of an upper band."""
    u, n = ab.shape[0] - 1, ab.shape[1]
    K = np.zeros((n, n), dtype=ab.dtype)
    for r in range(u + 1):
        s = u - r
        idx = np.arange(s, n)
        K[idx - s, idx] = ab[r, s:]
    return np.triu(K) + np.triu(K, 1).conj().T


@pytest.fixture(scope="module")
def point():
    loc, _ = sinusoidal_minimum(Bilayer(10.0, 1.0, 0.49))
    return loc


@pytest.fixture(scope="module")
def branch(point):
    cell = Cell(Bilayer(10.0, 1.0, 0.49), point.kh, COARSE, q_min=0.5 * point.kh)
    br = WrinkleBranch(cell, point.g_f)
    br.extend(6)
    return br


def test_lagrange_basis_interpolates_polynomials_of_its_degree():
    p = 6
    nodes = gauss_lobatto_nodes(p)
    x = np.linspace(-0.97, 0.95, 11)
    L, dL = lagrange_basis(nodes, x)
    f = lambda t: 3 * t**6 - t**3 + 0.5  # noqa: E731
    df = lambda t: 18 * t**5 - 3 * t**2  # noqa: E731
    assert np.allclose(L @ f(nodes), f(x), atol=1e-13)
    assert np.allclose(dL @ f(nodes), df(x), atol=1e-11)
    assert np.allclose(L.sum(axis=1), 1.0, atol=1e-14)


def test_band_ldl_gives_the_inertia_and_solves():
    rng = np.random.default_rng(3)
    n, u = 120, 9
    ab = rng.standard_normal((u + 1, n))
    ab[u] += np.linspace(-4.0, 12.0, n)
    K = dense(ab)
    Ut, d, ok = ldl(ab)
    assert ok
    assert int(np.sum(d < 0)) == int(np.sum(np.linalg.eigvalsh(K) < 0))
    x = rng.standard_normal(n)
    assert np.allclose(matvec(ab, x), K @ x, atol=1e-12)
    assert np.allclose(ldl_solve(Ut, d, K @ x), x, atol=1e-9)


@pytest.mark.parametrize("shift", [0.0, 5.0, 20.0])
def test_factorise_band_counts_and_solves_definite_and_indefinite(shift, monkeypatch):
    """Cholesky where the matrix is definite (``U^T D U`` is then never called), ``U^T D U``
    where it is not: the same inertia as the dense eigenvalues, the same solution."""
    import wrinkle.bloch.wrinkle as bw

    rng = np.random.default_rng(5)
    n, u = 150, 11
    ab = 0.3 * rng.standard_normal((u + 1, n))
    ab[u] = np.linspace(-4.0, 12.0, n) + shift
    K = dense(ab)
    definite = bool(np.all(np.linalg.eigvalsh(K) > 0))
    assert definite == (shift == 20.0)
    if definite:

        def no_ldl(_):
            raise AssertionError("a definite matrix must not need U^T D U")

        monkeypatch.setattr(bw, "ldl", no_ldl)
    f = factorise_band(ab)
    assert f.negative == int(np.sum(np.linalg.eigvalsh(K) < 0))
    x = rng.standard_normal(n)
    assert np.allclose(f.solve(K @ x), x, atol=1e-8)


def test_quadratic_band_combines_into_a_column_major_array():
    rng = np.random.default_rng(7)
    H0, H1, H2 = rng.standard_normal((3, 6, 40))
    out = np.empty((6, 40), order="F")
    quadratic_band(H0, H1, H2, 0.37, out)
    assert np.allclose(out, H0 + 0.37 * H1 + 0.37**2 * H2, rtol=1e-15, atol=1e-15)


def test_tangent_and_growth_derivative_match_finite_differences(point):
    cell = Cell(Bilayer(10.0, 1.0, 0.49), point.kh, COARSE, q_min=0.5 * point.kh)
    pb = WrinkleProblem(cell)
    n = pb.basis.size * (cell.n_nodes - 1)
    rng = np.random.default_rng(0)
    u, g, h = 1e-3 * rng.standard_normal(n), 0.15, 1e-6
    v = rng.standard_normal(n)
    J = dense(pb.jacobian(u, g))
    fd = (pb.residual(u + h * v, g) - pb.residual(u - h * v, g)) / (2 * h)
    assert np.linalg.norm(J @ v - fd) <= 1e-6 * np.linalg.norm(fd)
    fd_g = (pb.residual(u, g + h) - pb.residual(u, g - h)) / (2 * h)
    assert np.linalg.norm(pb.dp(u, g) - fd_g) <= 1e-7 * np.linalg.norm(fd_g)


def test_flat_cell_bifurcates_at_the_exact_critical_growth(branch, point):
    """The Stroh (exact) critical growth is an independent value: the cell's B1 converges to
    it with the degree in X2 (1.3e-4 at p = 3, 1e-7 at p = 6 with 10 substrate elements)."""
    fine = Resolution(harmonics=2, degree=6, film_elements=2, substrate_elements=10, depth=16.0)
    cell = Cell(Bilayer(10.0, 1.0, 0.49), point.kh, fine, q_min=0.5 * point.kh)
    b1_fine = WrinkleBranch(cell, point.g_f).b1_g
    coarse_err = abs(branch.b1_g / point.g_f - 1)
    fine_err = abs(b1_fine / point.g_f - 1)
    assert coarse_err < 2e-4
    assert fine_err < 1e-6 and fine_err < coarse_err / 100


def test_wrinkle_is_supercritical_and_has_its_crest_at_the_origin(branch, point):
    p = branch.points
    assert all(b.amplitude > a.amplitude > 0 for a, b in zip(p[:-1], p[1:], strict=True))
    assert all(x.g_f > point.g_f for x in p[1:])  # mu_f/mu_s = 10: c1 > 0


def test_half_period_shift_is_an_equilibrium(branch):
    pb, pt = branch.problem, branch.points[-1]
    r = pb.residual(pb.shift_half_period(pt.u), pt.g_f)
    assert np.linalg.norm(r) <= 1e-8 * max(1.0, np.linalg.norm(pb.dp(pt.u, pt.g_f)))


def test_translation_is_the_zero_mode_of_the_q0_block(branch):
    """The wrinkle can slide along X1: H(0) is singular on the branch (but not on the flat
    state, where the clamped bottom holds every k-periodic field)."""
    pb, pt = branch.problem, branch.points[-1]
    H0, _, _ = pb.bloch_blocks(pt.u, pt.g_f)
    scale = np.max(np.abs(H0[-1]))
    lam0 = smallest_eigenvalue(H0)
    assert abs(lam0) <= 1e-9 * scale
    assert pb.bloch_eigenvalues(pt.u, pt.g_f, [0.25 * branch.cell.kh])[0] > 1e3 * abs(lam0)


def test_bloch_block_is_exactly_quadratic_in_q(branch):
    pb, pt = branch.problem, branch.points[-1]
    cell = branch.cell
    H0, H1, H2 = pb.bloch_blocks(pt.u, pt.g_f)
    q = 0.3 * cell.kh
    direct = cell.hessian_band(pb._state(pt.u, pt.g_f)["A"], cell.bloch_basis(q))
    assert np.allclose(H0 + q * H1 + q * q * H2, direct, atol=1e-11 * np.max(np.abs(direct)))


def test_hessian_from_fourier_coefficients_equals_the_quadrature_sum(branch):
    """The Hessian formed from the tangent moduli's discrete Fourier coefficients and the
    one summed over the quadrature angles: the same numbers to rounding, on every basis."""
    pb, pt = branch.problem, branch.points[-1]
    cell = branch.cell
    A = pb._state(pt.u, pt.g_f)["A"]
    bases = [
        cell.symmetric_basis(),
        cell.doubling_basis("crest"),
        cell.doubling_basis("trough"),
        cell.bloch_basis(0.3 * cell.kh),
    ]
    for b in bases:
        Hq = cell.hessian_band(A, b, quadrature=True)
        Ahat = np.fft.ifft(A, axis=2)
        for c, i, d, j in [(0, 0, 0, 0), (0, 0, 1, 1), (1, 1, 0, 1), (1, 0, 1, 1)]:
            G = cell._fourier_products(Ahat, b, c, i, d, j)
            vals = (b.D, b.T)
            Sl, Sr = vals[i][b.block(c)], vals[j][b.block(d)]
            a = A[..., 2 * c + i, 2 * d + j]
            ref = np.einsum("bt,eqt,ct->eqbc", np.conj(Sl), a, Sr) / len(cell.theta)
            assert np.max(np.abs(G - (ref if b.complex else ref.real))) <= 1e-13 * np.max(
                np.abs(ref)
            ), b.name
        assert np.max(np.abs(cell.hessian_band(A, b) - Hq)) <= 1e-13 * np.max(np.abs(Hq))


def test_bloch_block_is_real_by_the_reflection_symmetry(branch):
    """With ``i`` on the u1 functions every entry of the Bloch block is real (the wrinkle's
    reflection times complex conjugation commutes with the Hessian): the full complex form
    on the same functions has an imaginary part at rounding, the same real part, and the
    plain exponential basis (a unitary change of basis) the same spectrum."""
    pb, pt = branch.problem, branch.points[-1]
    cell = branch.cell
    A = pb._state(pt.u, pt.g_f)["A"]
    for q in (0.07, 0.25, 0.5):
        b = cell.bloch_basis(q * cell.kh)
        assert b.real_form and not b.complex
        full = Basis(b.comp, b.T, b.D, b.order, "full")
        H, Hc = cell.hessian_band(A, b), cell.hessian_band(A, full)
        scale = np.max(np.abs(Hc))
        assert H.dtype == float and Hc.dtype == complex
        assert np.max(np.abs(Hc.imag)) <= 1e-14 * scale
        assert np.max(np.abs(Hc.real - H)) <= 1e-14 * scale
        s = np.where(b.comp == 0, -1j, 1.0)[:, None]  # back to exp(i m X1) on u1
        plain = Basis(b.comp, b.T * s, b.D * s, b.order, "plain")
        Hp = cell.hessian_band(A, plain)
        assert np.max(np.abs(Hp.imag)) > 1e-6 * scale  # the plain basis is not real
        lam = np.linalg.eigvalsh(dense(H))[:3]
        assert np.allclose(np.linalg.eigvalsh(dense(Hp))[:3], lam, rtol=1e-10, atol=1e-12 * scale)


def test_complex_half_block_holds_both_real_doubling_classes(branch):
    """At q = k/2 the complex Bloch block on the frequencies +-(m + 1/2) k, m <= N, spans the
    same fields as the two real classes together: the lowest eigenvalues agree to rounding
    (the complex basis functions have twice the mean square of a sine, hence the factor 2)."""
    pb, pt = branch.problem, branch.points[-1]
    cell = branch.cell
    N = cell.res.harmonics
    A = pb._state(pt.u, pt.g_f)["A"]
    lam_c = smallest_eigenvalue(cell.hessian_band(A, cell.bloch_basis(0.5 * cell.kh, -N - 1)))
    classes = [pb.doubling_eigenvalue(pt.u, pt.g_f, c) for c in ("crest", "trough")]
    assert lam_c == pytest.approx(2 * min(classes), rel=1e-9)


def test_warm_lowest_eigenvalue_equals_the_banded_eigensolver(branch):
    pb = branch.problem
    f = LowestEigenvalue()
    for pt in branch.points[1:]:
        A = pb._state(pt.u, pt.g_f)["A"]
        ab = branch.cell.hessian_band(A, branch.cell.doubling_basis("trough"))
        assert f(ab) == pytest.approx(smallest_eigenvalue(ab), rel=1e-9, abs=1e-13)


def test_map_boundary_converges_to_the_pinpointed_crossings(point):
    """The map's boundary (a polynomial through the bracketing step's end and interior
    values) against Brent's pinpointing on the same branch: at q = k/4 (a complex block)
    and q = k/2 (the lower of the two real classes), closer with more interior points."""
    cell = Cell(Bilayer(10.0, 1.0, 0.49), point.kh, COARSE, q_min=0.25 * point.kh)
    prm = Params(ds=0.05, ds_max=0.25, corrector_ratio=0.3, newton_tol=1e-11, pin_tol=1e-12)
    br = WrinkleBranch(cell, point.g_f, prm)
    b2 = period_doubling(cell, point.g_f, branch=br)
    maps = {n: stability_map(br, [0.25, 0.5], 1.8 * b2.g_f, interior=n) for n in (1, 4)}
    quarter = bloch_crossing(br, 0.25 * cell.kh).g_f
    for j, ref in ((0, quarter), (1, b2.g_f)):
        errs = {n: abs(m.boundary_g_f[j] / ref - 1) for n, m in maps.items()}
        assert errs[4] < 1e-7 and errs[4] < errs[1]


def test_period_doubling_of_mu10_is_trough_centred_and_above_b1(point):
    res = Resolution(harmonics=6, degree=4, film_elements=2, substrate_elements=8, depth=16.0)
    cell = Cell(Bilayer(10.0, 1.0, 0.49), point.kh, res, q_min=0.5 * point.kh)
    r = period_doubling(cell, point.g_f)
    assert r.centre == "trough"
    # the reference resolution's value is 0.228805 +- 2e-5 (README's Bloch table); this
    # cell is within its harmonics family's coarsest member's distance (0.3 %)
    assert r.g_f == pytest.approx(0.228805, rel=5e-3)
    assert r.classes["crest"].g_f > 1.5 * r.g_f


def test_aitken_family_recovers_a_geometric_limit():
    xs = [1.0 + 0.5**k for k in (3, 4, 5)]
    f = study_family("harmonics", (6, 8, 10), xs, [1, 2, 3], [0.1, 0.2, 0.3])
    assert f.asymptotic and f.ratio == pytest.approx(0.5)
    assert f.extrapolated == pytest.approx(1.0, abs=1e-14)
    assert f.error_bar == pytest.approx(3 * 0.5**5)
    g = study_family("depth", (1, 2, 3), [1.0, 1.1, 1.0], [1, 1, 1], [0, 0, 0])
    assert not g.asymptotic and g.error_bar == pytest.approx(0.1)


@pytest.mark.parametrize(
    "argv, field",
    [
        (["--mu-ratio", "10", "--growth-ratio", "1", "--q-points", "0"], "--q-points"),
        (["--mu-ratio", "-1", "--growth-ratio", "1"], "--mu-ratio"),
        (["--mu-ratio", "10", "--growth-ratio", "1", "--nu", "0.5"], "--nu"),
    ],
)
def test_bloch_cli_refuses_bad_input_in_one_line(argv, field):
    r = subprocess.run(
        [sys.executable, "-m", "wrinkle.cli", "bloch", *argv, "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in r.stderr


def test_bloch_without_a_wrinkle_fails_with_a_specific_message():
    """mu_f = mu_s, r_g = 1: a homogeneous half-space has no preferred wavelength."""
    r = subprocess.run(
        [sys.executable, "-m", "wrinkle.cli", "bloch", "--mu-ratio", "1", "--growth-ratio", "1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 1
    assert "Traceback" not in r.stderr and "local minimum" in r.stderr


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.4999])
@pytest.mark.parametrize("mu_ratio", [1.5, 50.0])
def test_b1_of_the_cell_at_extreme_poisson_and_stiffness_ratios(nu, mu_ratio):
    """Stiff and extreme cases: nu from 0 to 1/2 - 1e-4, mu_f/mu_s near 1 and large; the flat
    cell's B1 against the exact critical growth at the same moderate resolution."""
    loc, _ = sinusoidal_minimum(Bilayer(mu_ratio, 1.0, nu))
    res = Resolution(harmonics=2, degree=6, film_elements=2, substrate_elements=10, depth=16.0)
    cell = Cell(Bilayer(mu_ratio, 1.0, nu), loc.kh, res, q_min=0.5 * loc.kh)
    assert WrinkleBranch(cell, loc.g_f).b1_g == pytest.approx(loc.g_f, rel=1e-6)


def test_branch_c1_at_its_tolerance_equals_the_koiter_c1_where_newton_stalls_above_the_floor():
    """mu_f/mu_s = 2.5, r_g = 1, reference resolution: at the c1 fit's tolerance (1e-13) Newton
    at the flat start stalls above the residual's floor estimate and below its worst-case
    bound, where the corrector stops instead of failing ("no equilibrium at the starting
    point" before); the branch's c1 equals the Koiter c1 of the analytic stage (another code,
    another expansion) to 1e-6 relative (measured 1.8e-7; 5.7e-6 at 1e-12)."""
    from wrinkle.analytic.critical import sinusoidal_minimum
    from wrinkle.analytic.weakly_nonlinear import c1_coefficient
    from wrinkle.bloch.convergence import REFERENCE
    from wrinkle.bloch.wrinkle import NEWTON_TOL_C1, small_amplitude_c1

    bl = Bilayer(2.5, 1.0, 0.49)
    loc, _ = sinusoidal_minimum(bl, purpose="the periodic wrinkle")
    cell = Cell(bl, loc.kh, REFERENCE, 0.5 * loc.kh)
    c1, spread = small_amplitude_c1(cell, loc.g_f)
    assert NEWTON_TOL_C1 == 1e-13
    assert c1 == pytest.approx(c1_coefficient(bl).c1, rel=1e-6)
    assert spread < 1e-6
