"""Material law: derivatives by finite differences, stress-free growth, pre-state."""

import numpy as np
import pytest

from wrinkle.material import (
    energy,
    energy_grown,
    grown_law_into,
    lame_lambda,
    moduli,
    moduli_diagonal,
    moduli_grown,
    piola,
    piola_grown,
)
from wrinkle.prestate import layer_prestate, vertical_elastic_stretch

RNG = np.random.default_rng(0)
MU, NU = 1.3, 0.45
LAM = lame_lambda(MU, NU)


def _rand_F():
    return np.eye(2) + 0.2 * RNG.standard_normal((2, 2))


def test_piola_is_energy_derivative():
    F = _rand_F()
    h = 1e-6
    P = piola(F, MU, LAM)
    for i in range(2):
        for a in range(2):
            dF = np.zeros((2, 2))
            dF[i, a] = h
            fd = (energy(F + dF, MU, LAM) - energy(F - dF, MU, LAM)) / (2 * h)
            assert P[i, a] == pytest.approx(fd, rel=1e-7, abs=1e-9)


def test_moduli_are_piola_derivative_and_symmetric():
    F = _rand_F()
    h = 1e-6
    A = moduli(F, MU, LAM)
    for j in range(2):
        for b in range(2):
            dF = np.zeros((2, 2))
            dF[j, b] = h
            fd = (piola(F + dF, MU, LAM) - piola(F - dF, MU, LAM)) / (2 * h)
            np.testing.assert_allclose(A[:, :, j, b], fd, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(A, A.transpose(2, 3, 0, 1), atol=1e-13)  # major symmetry


def test_grown_energy_chain_rule():
    F, g = _rand_F(), 0.3
    h = 1e-6
    P = piola_grown(F, g, MU, LAM)
    for i in range(2):
        for a in range(2):
            dF = np.zeros((2, 2))
            dF[i, a] = h
            fd = (energy_grown(F + dF, g, MU, LAM) - energy_grown(F - dF, g, MU, LAM)) / (2 * h)
            assert P[i, a] == pytest.approx(fd, rel=1e-7, abs=1e-9)
    A = moduli_grown(F, g, MU, LAM)
    np.testing.assert_allclose(A, moduli(F / (1 + g), MU, LAM))


@pytest.mark.parametrize("g", [0.0, 0.2, 1.5])
def test_pure_growth_is_stress_free(g):
    # the corrected energy (-mu ln J) makes F = Fg stress free; the paper's -2 ln J would not
    np.testing.assert_allclose(piola_grown((1 + g) * np.eye(2), g, MU, LAM), 0.0, atol=1e-13)


@pytest.mark.parametrize("g", [0.0, 0.3, -0.2])
def test_the_kernels_fused_law_is_the_law(g):
    """grown_law_into (no allocation, for the element kernels) gives the numbers of
    energy_grown, piola_grown and moduli_grown bit for bit, and +inf at det F <= 0."""
    for _ in range(5):
        F = (1 + g) * _rand_F()
        P, A = np.full((2, 2), np.nan), np.full((2, 2, 2, 2), np.nan)
        W = grown_law_into(F, g, MU, LAM, P, A, True)
        assert W == energy_grown(F, g, MU, LAM)
        assert np.array_equal(P, piola_grown(F, g, MU, LAM))
        assert np.array_equal(A, moduli_grown(F, g, MU, LAM))
        A[:] = np.nan
        assert grown_law_into(F, g, MU, LAM, P, A, False) == W and np.isnan(A).all()
    folded = np.array([[1.0, 0.0], [0.0, -0.5]])
    assert grown_law_into(folded, g, MU, LAM, P, A, True) == np.inf


def test_diagonal_moduli_match_general():
    a, b = 0.8, 1.17
    A = moduli(np.diag([a, b]), MU, LAM)
    got = moduli_diagonal(a, b, MU, LAM)
    idx = [(0, 0, 0, 0), (1, 0, 1, 0), (0, 1, 0, 1), (1, 1, 1, 1), (0, 0, 1, 1), (1, 0, 0, 1)]
    want = [A[i] for i in idx]
    np.testing.assert_allclose(got, want, rtol=1e-14)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.49, 0.4999])
@pytest.mark.parametrize("g", [0.05, 0.5, 3.0])
def test_prestate_traction_free(nu, g):
    lam = lame_lambda(MU, nu)
    st = layer_prestate(g, MU, lam)
    F = np.diag([1.0, st.lambda2])
    P = piola_grown(F, g, MU, lam)
    assert abs(P[1, 1]) < 1e-12 * (MU + lam)
    assert abs(P[0, 1]) == 0.0 and abs(P[1, 0]) == 0.0
    assert st.eps == pytest.approx(g / (1 + g))


def test_prestate_limits():
    # nu = 0: lambda = 0 -> b = 1 exactly; nu -> 0.5: J -> 1, b -> 1 + g
    assert vertical_elastic_stretch(0.7, 1.0, 0.0) == pytest.approx(1.0, abs=1e-15)
    b = vertical_elastic_stretch(0.7, 1.0, lame_lambda(1.0, 0.49999))
    assert b == pytest.approx(1.7, rel=2e-4)


def test_bad_material_input():
    with pytest.raises(ValueError, match="nu must lie"):
        lame_lambda(1.0, 0.5)
    with pytest.raises(ValueError, match="mu must be positive"):
        lame_lambda(0.0, 0.3)
    with pytest.raises(ValueError, match="growth factor"):
        layer_prestate(-1.0, 1.0, 1.0)
