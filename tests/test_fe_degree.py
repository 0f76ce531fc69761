"""Lagrange quadrilaterals of degree p = 2..6 (wrinkle.fe.element): the Q16 element's tests
for every degree (interpolation, patch test, exact flat state, derivatives, inertia) and the
convergence of B1 in p against the exact finite-model reference."""

from __future__ import annotations

import numpy as np
import pytest

from wrinkle.bilayer import Bilayer
from wrinkle.fe.eigen import bracket_root, flat_path_spectrum
from wrinkle.fe.element import DEGREES, check_degree, lagrange_1d, nodes_1d, reference_element
from wrinkle.fe.kernels import element_blocks
from wrinkle.fe.linalg import factorise
from wrinkle.fe.mesh import bilayer_mesh
from wrinkle.fe.model import BilayerModel

NU = 0.49


def model(p, mu=10.0, rg=1.0, nu=NU, level=0):
    return BilayerModel(Bilayer(mu, rg, nu), 11.4, 30.0, 11.4, level, degree=p)


@pytest.mark.parametrize("p", DEGREES)
def test_reference_element_interpolates_its_degree_and_integrates_2p_plus_1(p):
    N, dN, w = reference_element(p)
    n = p + 1
    assert N.shape == (n * n, n * n) and dN.shape == (n * n, n * n, 2)
    np.testing.assert_allclose(N.sum(axis=1), 1.0, atol=1e-13)
    np.testing.assert_allclose(dN.sum(axis=1), 0.0, atol=1e-11)
    x1 = nodes_1d(p)
    xn, yn = x1[np.arange(n * n) % n], x1[np.arange(n * n) // n]
    g = np.polynomial.legendre.leggauss(n)[0]
    xq, yq = g[np.arange(n * n) % n], g[np.arange(n * n) // n]
    f = xn**p * yn ** (p - 1) + 0.3 * xn * yn
    np.testing.assert_allclose(N @ f, xq**p * yq ** (p - 1) + 0.3 * xq * yq, atol=1e-12)
    np.testing.assert_allclose(
        dN[:, :, 0] @ f, p * xq ** (p - 1) * yq ** (p - 1) + 0.3 * yq, atol=1e-10
    )

    # the Gauss rule: exact for every polynomial of degree 2p + 1 in each direction, not for
    # 2p + 2 (shifted monomials, so the odd part does not vanish by symmetry)
    def integral(deg):
        return ((1.3) ** (deg + 1) - (-0.7) ** (deg + 1)) / (deg + 1)

    for deg in (2 * p, 2 * p + 1):
        f2 = (xq + 0.3) ** deg * (yq + 0.3) ** (2 * p + 1)
        assert w @ f2 == pytest.approx(integral(deg) * integral(2 * p + 1), rel=1e-12)
    f2 = (xq + 0.3) ** (2 * p + 2) * (yq + 0.3) ** (2 * p + 1)
    assert abs(w @ f2 / (integral(2 * p + 2) * integral(2 * p + 1)) - 1) > 1e-6
    L, dL = lagrange_1d(x1, p)
    np.testing.assert_allclose(L, np.eye(n), atol=1e-13)


def test_degree_three_is_the_sixteen_node_element():
    N, dN, w = reference_element(3)
    assert N.shape == (16, 16)
    np.testing.assert_array_equal(nodes_1d(3), [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0])


@pytest.mark.parametrize("bad", [1, 7, 2.5, 0])
def test_unsupported_degree_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="element degree"):
        check_degree(bad)
    with pytest.raises(ValueError, match="element degree"):
        BilayerModel(Bilayer(10.0, 1.0), 10.0, 10.0, degree=bad)


@pytest.mark.parametrize("p", DEGREES)
def test_mesh_of_degree_p_has_p_minus_one_interior_nodes(p):
    m = bilayer_mesh(20.0, 40.0, 10.0, level=1, degree=p)
    nx, ny = round(len(m.hx) / len(set(m.origin[:, 1]))), len(set(m.origin[:, 1]))
    assert m.x.size == p * nx + 1 and m.y.size == p * ny + 1
    assert m.conn.shape[1] == (p + 1) ** 2
    X = m.coords()[m.conn]  # (e, a, 2): node a = i + (p + 1) j at origin + (i, j) h / p
    i, j = np.arange((p + 1) ** 2) % (p + 1), np.arange((p + 1) ** 2) // (p + 1)
    np.testing.assert_allclose(X[..., 0], m.origin[:, :1] + i * m.hx[:, None] / p, atol=1e-12)
    np.testing.assert_allclose(X[..., 1], m.origin[:, 1:] + j * m.hy[:, None] / p, atol=1e-9)


@pytest.mark.parametrize("p", DEGREES)
def test_patch_test_affine_field_is_interior_equilibrium(p):
    """One material (mu_f = mu_s, equal growth) and an affine displacement on every node (no
    boundary conditions: the element kernel assembled by hand): uniform stress, so the nodal
    residual vanishes off the boundary, and ``det F`` is that of the affine gradient."""
    m = BilayerModel(Bilayer(1.0, 1.0, NU), 7.0, 5.0, 7.0, 0, degree=p)
    G = np.array([[0.02, -0.01], [0.015, -0.03]])
    U = m.X @ G.T
    mesh = m.mesh
    g = 0.05
    _, R, _, _, jmin = element_blocks(
        np.ascontiguousarray(U[mesh.conn]),
        mesh.hx,
        mesh.hy,
        m.gfac_el * g,
        m.mu_el,
        m.lam_el,
        m.dNr,
        m.wq,
        False,
    )
    nodal = np.zeros((mesh.n_nodes, 2))
    np.add.at(nodal, mesh.conn, R.reshape(len(mesh.conn), -1, 2))
    X = m.X
    inner = (X[:, 0] > 1e-9) & (X[:, 0] < 7 - 1e-9) & (X[:, 1] > -5 + 1e-9) & (X[:, 1] < 1 - 1e-9)
    scale = np.abs(R).max()
    assert np.abs(nodal[inner]).max() < 1e-12 * scale
    assert np.abs(nodal[~inner]).max() > 1e-3 * scale  # the boundary carries the tractions
    np.testing.assert_allclose(jmin, np.linalg.det(np.eye(2) + G), rtol=1e-12)


@pytest.mark.parametrize("p", DEGREES)
def test_flat_state_is_exact_equilibrium_for_every_degree(p):
    m = model(p, mu=10.0, rg=2.0)
    g = 0.2
    r = m.residual(m.flat_state(g), g)
    scale = np.abs(m.evaluate(np.zeros(m.ndof), g)["residual"]).max()
    assert np.abs(r).max() < 1e-11 * scale


@pytest.mark.parametrize("p", DEGREES)
def test_tangent_residual_and_growth_derivative_are_derivatives(p):
    """The 16-node element's derivative test (p = 3: the same model and tolerances) for every
    degree, with the analytic ``dR/dg``."""
    m = model(p, rg=2.0)
    rng = np.random.default_rng(p)
    g = 0.15
    u = m.flat_state(g) + 1e-2 * rng.standard_normal(m.ndof)
    d = rng.standard_normal(m.ndof)
    h = 1e-6
    out = m.evaluate(u, g)
    fd_r = (m.residual(u + h * d, g) - m.residual(u - h * d, g)) / (2 * h)
    assert np.abs(out["tangent"] @ d - fd_r).max() < 1e-7 * np.abs(fd_r).max()
    fd_e = (m.energy(u + h * d, g) - m.energy(u - h * d, g)) / (2 * h)
    assert out["residual"] @ d == pytest.approx(fd_e, rel=1e-7)
    K = out["tangent"]
    assert abs(K - K.T).max() < 1e-12 * abs(K).max()
    fd_g = (m.residual(u, g + h) - m.residual(u, g - h)) / (2 * h)
    assert np.abs(m.dresidual_dg(u, g) - fd_g).max() < 1e-6 * np.abs(fd_g).max()


@pytest.mark.parametrize("p", DEGREES)
@pytest.mark.parametrize("g", [0.1, 0.2, 0.3])
def test_inertia_matches_dense_eigenvalues_for_every_degree(p, g):
    m = model(p)
    K = m.tangent(m.flat_state(g), g)
    assert factorise(K).negative == int((np.linalg.eigvalsh(K.toarray()) < 0).sum())


def test_b1_converges_exponentially_in_the_degree():
    """B1 of one wavelength on mesh level 2 against the exact finite-model reference: from
    above, each degree at least 20x closer than the one before (measured: 1.5e-2, 5.4e-4,
    5.1e-7, 3.5e-9 for p = 2..5), and p = 6 on the reference within the resolution of the
    root in this arithmetic (``FlatRoot.noise``, 4e-10 relative; its sign and size below that
    are rounding: 1.5e-12 and -1.7e-11 with two orders of summation in the kernel)."""
    errs, noise = [], []
    for p in DEGREES:
        m = model(p, level=2)
        g_ref, n = min(flat_path_spectrum(m.length, m.depth, m.bilayer, count=4))
        r = bracket_root(m, n, g_ref)
        errs.append(r.g / g_ref - 1)
        noise.append(r.noise / g_ref)
    errs, noise = np.array(errs), np.array(noise)
    assert np.all(errs[:-1] > noise[:-1])
    assert np.all(np.abs(errs[1:]) < errs[:-1] / 20)
    assert abs(errs[-1]) <= 2 * noise[-1] < 1e-9
