"""FE model: element, exact pre-state, consistency of the kernels, inertia, eigenvalues."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from wrinkle.analytic.critical import local_minimum, lowest_root
from wrinkle.analytic.finite_depth import flat_path_spectrum, modal_growths
from wrinkle.bilayer import Bilayer
from wrinkle.fe import pardiso
from wrinkle.fe.eigen import flat_bifurcations, locate
from wrinkle.fe.element import reference_element
from wrinkle.fe.linalg import FactorisationError, factorise, superlu
from wrinkle.fe.mesh import bilayer_mesh
from wrinkle.fe.model import BilayerModel
from wrinkle.fe.solve import newton
from wrinkle.fe.width import fe_width

NU = 0.49


def small_model(mu=10.0, rg=1.0, nu=NU, level=0, L=11.4, D=30.0, wavelength=None):
    return BilayerModel(Bilayer(mu, rg, nu), L, D, wavelength or L, level)


def test_reference_element():
    N, dN, w = reference_element()
    np.testing.assert_allclose(N.sum(axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(dN.sum(axis=1), 0.0, atol=1e-13)
    assert w.sum() == pytest.approx(4.0)
    # bicubic interpolation reproduces x^3 y^3 exactly
    from wrinkle.fe.element import NODES_1D

    xn = np.array([NODES_1D[a % 4] for a in range(16)])
    yn = np.array([NODES_1D[a // 4] for a in range(16)])
    g = np.polynomial.legendre.leggauss(4)[0]
    xq = np.array([g[q % 4] for q in range(16)])
    yq = np.array([g[q // 4] for q in range(16)])
    np.testing.assert_allclose(N @ (xn**3 * yn**3), xq**3 * yq**3, atol=1e-13)


def test_mesh_grading_and_extent():
    m = bilayer_mesh(40.0, 300.0, 10.0, level=2)
    assert m.y[0] == pytest.approx(-300.0) and m.y[-1] == pytest.approx(1.0)
    assert m.x[-1] == pytest.approx(40.0)
    sub = np.sort(m.hy[~m.film])
    assert sub[0] < 2.0 and sub[-1] > 20 * sub[0]  # densest at the interface
    np.testing.assert_allclose(m.hx.sum() / (len(m.hx) / (len(m.x) // 3)), 40.0)


@pytest.mark.parametrize(
    "mu,rg,nu",
    [(10.0, 1.0, NU), (2.5, 2.065, NU), (1.5, 0.0, NU), (10.0, 3.0, 0.4999), (1.01, 1.0, 0.3)],
)
def test_flat_state_is_exact_equilibrium(mu, rg, nu):
    m = small_model(mu, rg, nu)
    g = 0.2
    r = m.residual(m.flat_state(g), g)
    scale = np.abs(m.evaluate(np.zeros(m.ndof), g)["residual"]).max()
    assert np.abs(r).max() < 1e-11 * scale


def test_newton_from_zero_converges_quadratically_to_flat_state():
    m = small_model()
    g = 0.1
    u, hist = newton(m, np.zeros(m.ndof), g, tol=1e-13)
    np.testing.assert_allclose(u, m.flat_state(g), atol=1e-10)
    rates = [
        np.log(hist[i + 1] / hist[0]) / np.log(hist[i] / hist[0]) for i in range(1, len(hist) - 2)
    ]
    assert max(rates) > 1.8  # quadratic once close


def test_growth_derivative_of_residual():
    m = small_model(rg=2.0)
    rng = np.random.default_rng(2)
    g = 0.15
    u = m.flat_state(g) + 1e-2 * rng.standard_normal(m.ndof)
    h = 1e-6
    fd = (m.residual(u, g + h) - m.residual(u, g - h)) / (2 * h)
    assert np.abs(m.dresidual_dg(u, g) - fd).max() < 1e-6 * np.abs(fd).max()
    # the tangent assembly computes it too (one pass for the continuation's converged point)
    fused = m.evaluate(u, g)["dresidual_dg"]
    assert np.abs(fused - m.dresidual_dg(u, g)).max() < 1e-12 * np.abs(fd).max()


@pytest.mark.parametrize("g", [0.05, 0.12, 0.135, 0.2, 0.3])
@pytest.mark.parametrize("solver", [factorise, superlu])
def test_inertia_matches_dense_eigenvalues(g, solver):
    m = small_model()
    K = m.tangent(m.flat_state(g), g)
    assert solver(K).negative == int((np.linalg.eigvalsh(K.toarray()) < 0).sum())


@pytest.mark.skipif(not pardiso.available(), reason="MKL PARDISO not installed")
def test_pardiso_solves_like_superlu_and_refuses_a_singular_matrix():
    m = small_model()
    K = m.tangent(m.flat_state(0.2), 0.2)  # indefinite
    f = pardiso.factorise(K)
    assert f is not None and f.negative > 0 and f.negative + f.positive == K.shape[0]
    b = np.random.default_rng(0).standard_normal(K.shape[0])
    x = f.solve(b)
    assert np.linalg.norm(K @ x - b) <= 1e-10 * np.linalg.norm(b)
    assert np.linalg.norm(x - superlu(K).solve(b)) <= 1e-8 * np.linalg.norm(x)
    g = f.solve(np.column_stack([b, 2 * b]))
    assert np.allclose(g[:, 1], 2 * x, rtol=0, atol=1e-12 * np.abs(x).max())
    # handles are pooled: a second factorisation of the same structure while f lives
    assert pardiso.factorise(K).negative == f.negative
    # exactly singular: PARDISO would perturb a pivot, so it refuses and SuperLU reports it
    S = sp.csr_matrix(np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 2.0]]))
    assert pardiso.factorise(S) is None
    with pytest.raises(FactorisationError):
        factorise(S)


def test_finite_depth_reference_tends_to_half_space():
    loc = local_minimum(Bilayer(10.0, 1.0, NU))
    L = 2 * math.pi / loc.kh
    g = modal_growths(2, L, 200 * L, Bilayer(10.0, 1.0, NU))[0]
    assert g == pytest.approx(lowest_root(loc.kh, Bilayer(10.0, 1.0, NU)), rel=1e-12)
    # a shallow substrate stiffens the model
    assert modal_growths(2, L, 0.5 * L, Bilayer(10.0, 1.0, NU))[0] > g


def test_fe_eigenvalues_converge_from_above():
    errs = []
    for level in (1, 2, 3):
        m = small_model(mu=2.5, rg=1.0, L=4 * 9.853, D=30 * 9.853, level=level, wavelength=9.853)
        modes = flat_bifurcations(m, 3)
        errs.append([p.g_f / p.g_ref - 1 for p in modes])
    errs = np.array(errs)
    assert np.all(errs > 0)
    assert np.all(errs[1] < errs[0]) and np.all(errs[2] < errs[1])


def test_table2_first_row(paper_values):
    row = paper_values["table2"][0]
    L = row["L_over_hf"]
    m = BilayerModel(Bilayer(2.5, row["growth_ratio"], NU), L, 7.5 * L, L / 4)
    modes = flat_bifurcations(m, 5)
    ours = [p.waves for p in modes]
    assert sorted(ours[1:3]) == [3.5, 4.5] and ours[0] == 4 and ours[3:] == [3, 5]
    assert modes[0].g_f == pytest.approx(row["g_f_cr"], abs=0.002)
    assert max(p.g_f / p.g_ref - 1 for p in modes) < 2e-4
    ref = flat_path_spectrum(L, 7.5 * L, Bilayer(2.5, row["growth_ratio"], NU), 5)
    assert [n / 2 for _, n in ref][0] == 4


def test_no_locking_near_incompressibility():
    nu = 0.499
    loc = local_minimum(Bilayer(10.0, 1.0, nu))
    L = 2 * math.pi / loc.kh
    m = BilayerModel(Bilayer(10.0, 1.0, nu), 4 * L, 30 * L, L)
    g_ref = modal_growths(8, 4 * L, 30 * L, Bilayer(10.0, 1.0, nu))[0]
    g, _ = locate(m, 8, g_ref)
    assert 0 < g / g_ref - 1 < 1e-3


def test_width_minimisation_recovers_exact_critical_state():
    out = fe_width(Bilayer(10.0, 1.0, NU))
    assert out["L_crw_over_hf"] == pytest.approx(out["L_crw_exact"], rel=1e-3)
    assert 0 < out["g_f_cr"] / out["g_f_cr_exact"] - 1 < 2e-4


def test_bad_model_input():
    with pytest.raises(ValueError, match="mu_ratio"):
        BilayerModel(Bilayer(-1.0, 1.0), 10.0, 10.0)
    with pytest.raises(ValueError, match="positive"):
        bilayer_mesh(-1.0, 10.0, 1.0)
