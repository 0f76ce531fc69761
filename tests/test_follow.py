"""The follow of a stable stretch at a turn in the parameter: a turn onto the branch's own
mirror image ends the stretch, a turn onto another sheet is crossed (wrinkle.path.follow)."""

import numpy as np
import pytest

from wrinkle.continuation.problem import FunctionProblem
from wrinkle.path.follow import Steps, stable_stretch


class _Pitchfork(FunctionProblem):
    """``R = (u1 (u1^2 - p), u2 - c)``: the gradient of ``u1^4 / 4 - p u1^2 / 2 +
    (u2 - c)^2 / 2``. Its branch ``u1^2 = p, u2 = c`` has a minimum of ``p`` at ``(0, c)``
    and is stable on both sides (``J = diag(2 p, 1)``), the exact vertex ``p = 0``. The
    declared mirror multiplies the state by ``image``: ``(-1, 1)`` is the symmetry
    ``u1 -> -u1`` (with ``c = 0``), so the branch beyond the turn is the image of the branch
    before it; ``(1, -1)`` flips ``u2``: with ``c = 1`` the state at the turn lies a distance
    2 from its image, with ``c = 0`` it is symmetric but so is the branch's tangent there
    (a fold within the symmetric states). Either way the branch beyond is another sheet."""

    def __init__(self, image, c=0.0):
        self.image = np.array(image, float)
        super().__init__(
            lambda u, p: [u[0] * (u[0] ** 2 - p), u[1] - c],
            lambda u, p: np.array([[3 * u[0] ** 2 - p, 0.0], [0.0, 1.0]]),
            lambda u, p: [-u[0], 0.0],
        )
        self.c = c

    def mirror(self, u):
        return self.image * np.asarray(u)


def _from(prob):
    return stable_stretch(prob, np.array([0.5, prob.c]), 0.25, Steps(-1.0, 1.0))


def test_a_turn_onto_the_mirror_image_ends_the_stretch_at_its_vertex():
    st = _from(_Pitchfork((-1, 1)))
    assert st.low.kind == "turn" and st.lowest is st.low
    # the vertex of the parabola p(s) through the refined steps: p(s) = s^2 + O(s^4)
    assert st.g_from == pytest.approx(0.0, abs=1e-6)
    assert not st.low.crossed
    # the stretch stops at the vertex: no point of the image (u1 < 0) in it
    assert min(q.u[0] for q in st.points) > -1e-3
    # the span's end, where the follow stops (its last step can overshoot it: at most 1 % of w)
    assert 1.0 <= st.g_to <= 1.02


@pytest.mark.parametrize("c", [1.0, 0.0], ids=["state far from its image", "symmetric fold"])
def test_a_turn_onto_another_sheet_is_crossed_and_its_vertex_is_the_stretchs_end(c):
    st = _from(_Pitchfork((1, -1), c))
    assert st.low.kind != "turn"  # the follow went on past the turn, to the span's end
    assert len(st.low.crossed) == 1
    assert st.lowest is st.low.crossed[0] and st.lowest.kind == "turn"
    assert st.g_from == pytest.approx(0.0, abs=1e-6)
    # both sheets are in the stretch: the other one (u1 < 0) up to the span's end
    assert min(q.u[0] for q in st.points) < -0.99
    assert 1.0 <= st.g_to <= 1.02


def test_without_a_mirror_every_turn_ends_the_stretch():
    prob = _Pitchfork((1, -1), 1.0)
    prob.mirror = None
    st = _from(prob)
    assert st.low.kind == "turn" and not st.low.crossed
