"""Branch-tree ingredients: symmetric duplicates, the bilayer's mirror map, the crease stop."""

import math

import numpy as np
import pytest
from test_continuation import pitchfork

from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Params, continuation, same_state, switch
from wrinkle.continuation.problem import FunctionProblem
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem, self_contact


class Mirrored(FunctionProblem):
    """The 2-DOF pitchfork of test_path with its Z2 symmetry x -> -x declared as the mirror."""

    def mirror(self, u):
        return np.array([-u[0], u[1]])


def _pitchfork_event(prob):
    br = continuation(prob, [0.0, 0.0], 0.0, Params(ds=0.05, p_max=2.0))
    return next(e for e in br.events if e.kind == "bifurcation")


def test_mirror_image_children_are_traced_once():
    base = pitchfork()
    prob = Mirrored(base._R, base._J, base._Rp)
    kids = switch(prob, _pitchfork_event(prob), Params(ds=0.01), max_steps=5)
    assert len(kids) == 1 and kids.skipped == ["mirror"]
    # without the symmetry both directions are followed (test_path)
    assert len(switch(base, _pitchfork_event(base), Params(ds=0.01), max_steps=5)) == 2


def test_energy_copies_are_traced_once():
    # E = 1/2 (1-p) x^2 + 1/2 K y^2 + a x^2 y + 1/4 b x^4 is even in x: +-x have equal energy
    prob = pitchfork()

    def energy(u, p):
        x, y = u
        return 0.5 * (1 - p) * x**2 + y**2 + 0.5 * x**2 * y + 0.25 * x**4

    kids = switch(prob, _pitchfork_event(prob), Params(ds=0.01), max_steps=5, energy=energy)
    assert len(kids) == 1 and kids.skipped[0].startswith("symmetric copy")


def test_transcritical_children_are_not_merged():
    # R = (1 - p) x - x^2 (+ y): the two directions have different growth at first order
    prob = FunctionProblem(
        lambda u, p: [(1 - p) * u[0] - u[0] ** 2, u[1]],
        lambda u, p: np.array([[1 - p - 2 * u[0], 0.0], [0.0, 1.0]]),
        lambda u, p: [-u[0], 0.0],
    )
    ev = _pitchfork_event(prob)
    kids = switch(prob, ev, Params(ds=0.01), max_steps=3, energy=lambda u, p: 0.0)
    assert len(kids) == 2 and not kids.skipped


@pytest.fixture(scope="module")
def small_model():
    return BilayerModel(Bilayer(10.0, 1.0), length=20.0, depth=60.0, wavelength=10.0, level=1)


def test_bilayer_mirror_is_a_symmetry(small_model):
    m = small_model
    prob = BilayerProblem(m)
    g = 0.1
    X1, X2 = m.X[:, 0], m.X[:, 1]
    # an asymmetric perturbation of the flat state
    U = (
        np.column_stack(
            [
                0.01 * np.sin(math.pi * X1 / m.length) * (1 + 0.3 * X1 / m.length),
                0.02 * np.cos(2.3 * X1),
            ]
        )
        * np.exp(X2 / 10)[:, None]
    )
    u = m.flat_state(g).copy()
    free = m.node_dof >= 0
    u[m.node_dof[free]] += U[free]
    x = prob.to_x(u)
    xm = prob.mirror(x)
    assert np.linalg.norm(xm - x) > 1e-3 * np.linalg.norm(x)  # not symmetric itself
    assert np.allclose(prob.mirror(xm), x)  # an involution
    r, rm = prob.residual(x, g), prob.residual(xm, g)
    assert np.allclose(prob.mirror(r), rm, atol=1e-10 * np.abs(r).max())
    e, em = m.energy(prob.to_u(x), g), m.energy(prob.to_u(xm), g)
    assert em == pytest.approx(e, rel=1e-12)
    assert same_state(prob, xm, x) == "mirror"


def test_self_contact_of_the_surface(small_model):
    m = small_model
    u = m.flat_state(0.1)
    assert self_contact(m, u) is None
    top = m.top_nodes()
    # fold the surface: the neighbours of a valley node pushed past it (a Z-shaped fold)
    k = top.size // 2
    dx = m.X[top[k + 1], 0] - m.X[top[k], 0]
    v = u.copy()
    for j, sx, sy in ((k - 1, 1.8, 0.2), (k, 0.0, -0.5), (k + 1, -1.8, 0.2)):
        v[m.node_dof[top[j], 0]] += sx * dx
        v[m.node_dof[top[j], 1]] += sy * dx
    assert "self-contact" in self_contact(m, v)
    # a surface node pushed through the sliding end meets its mirror image
    w = u.copy()
    w[m.node_dof[top[1], 0]] = -1.5 * (m.X[top[1], 0] - m.X[top[0], 0])
    assert "end X1 = " in self_contact(m, w)


def test_crease_is_a_reported_stop(small_model, monkeypatch):
    import wrinkle.path.bilayer as bl

    m = small_model
    prob = BilayerProblem(m)
    # the contact test itself is checked above; here: a contact found stops the branch, and
    # the stop reason says so (stand-in: contact once g_f > 0.105)
    monkeypatch.setattr(
        bl,
        "self_contact",
        lambda model, u: "self-contact (stand-in)" if prob._cache[1] > 0.105 else None,
    )
    br = continuation(prob, prob.to_x(m.flat_state(0.1)), 0.1, Params(ds=0.002, ds_max=0.002))
    assert br.stop == "self-contact (stand-in)"
    assert 0.105 < br.points[-1].p < 0.105 + 0.0021
