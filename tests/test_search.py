"""The imperfection-homotopy search: dent/block naming, the load imperfection, the homotopy."""

from types import SimpleNamespace as NS

import numpy as np
import pytest

from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Event
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.multistability import stable_stretch_ends
from wrinkle.path.patterns import block_name, dent_patterns, dents_of_profile, shape_label
from wrinkle.path.search import (
    Imperfect,
    dent_load,
    load_imperfect,
    remove_imperfection,
)

X = np.linspace(0.0, 7.0, 1401)  # 7 wavelengths of unit length, troughs at 0.5, 1.5, ...


def dent(at, depth=0.6, width=0.25):
    return -depth * np.exp(-(((X - at) / width) ** 2))


def test_uniform_wrinkle_is_sinusoidal():
    pos, blocks = dents_of_profile(X, np.cos(2 * np.pi * X), 7.0, 1.0)
    assert pos == pytest.approx(np.arange(7) + 0.5, abs=1e-3)
    assert block_name(blocks) == "sinusoidal"


def test_alternating_troughs_are_period_doubling():
    # troughs at the sliding ends and every integer (as the FE wrinkle at L = 7 L_crw), the odd
    # ones deeper: dents at 1, 3, 5, 7, blocks of 2 (the dent at X = 7 is its own mirror image)
    w = -np.cos(2 * np.pi * X) + 0.3 * np.cos(np.pi * X)
    pos, blocks = dents_of_profile(X, w, 7.0, 1.0)
    assert pos == pytest.approx([1, 3, 5, 7], abs=0.02)
    assert block_name(blocks) == "period-doubling"


def test_one_dent_and_mixed_blocks():
    w0 = np.cos(2 * np.pi * X)
    pos, blocks = dents_of_profile(X, w0 + dent(3.5), 7.0, 1.0)
    assert blocks == pytest.approx([7.0, 7.0], abs=0.02)  # the dent and its mirror images
    assert block_name(blocks) == "period-septupling"
    pos, blocks = dents_of_profile(X, w0 + dent(1.5) + dent(4.5), 7.0, 1.0)
    assert blocks == pytest.approx([3.0, 3.0, 5.0], abs=0.02)
    assert block_name(blocks) == "blocks 5+3"


def test_dent_patterns_of_the_search():
    pats = dent_patterns(6, (3, 6), offsets=(0.5, 0.0))
    assert pats == [(3, [1.5, 4.5]), (3, [0.0, 3.0, 6.0]), (6, [3.0]), (6, [0.0, 6.0])]
    # default: dents centred in their blocks; one dent per model always included
    assert dent_patterns(7, (3, 4, 8)) == [(3, [1.5, 4.5]), (4, [2.0, 6.0]), (7, [3.5])]
    # a further layout (the paper's adjacent 4 + 3 blocks), not duplicated, and checked
    pats = dent_patterns(7, (7,), layouts=([7, 0, 4], [3.5]))
    assert pats == [(7, [3.5]), (None, [0.0, 4.0, 7.0])]
    assert shape_label(*pats[1]) == "dents at 0, 4, 7"
    with pytest.raises(ValueError, match="not inside"):
        dent_patterns(7, (3,), layouts=([0, 8],))


def test_half_wavelength_blocks_are_not_rounded_to_integers():
    # the L = 7 state with dents at both ends and at mid-width, located on the surface nodes
    # at 3.52: two blocks of 3.5 wavelengths (rounding them to 4 + 3 named it wrongly)
    w = dent(0.0) + dent(3.52) + dent(7.0)
    pos, blocks = dents_of_profile(X, w, 7.0, 1.0)
    assert pos == pytest.approx([0.0, 3.52, 7.0], abs=0.02)
    assert block_name(blocks) == "blocks 3.5"
    assert block_name([4.1, 2.9]) == "blocks 4+3"
    assert block_name([2.96, 3.04, 2.96]) == "period-tripling"


@pytest.fixture(scope="module")
def small():
    return BilayerProblem(
        BilayerModel(Bilayer(10.0, 1.0), length=20.0, depth=60.0, wavelength=10.0, level=1)
    )


def test_dent_load_is_a_downward_surface_traction(small):
    m = small.model
    F = dent_load(small, [1.0])  # one Gaussian dent at X1 = 10 (one wavelength)
    top = m.top_nodes()
    assert np.count_nonzero(F) == np.count_nonzero(m.node_dof[top, 1] >= 0)  # u2 of the top
    # total force = integral of the Gaussian, sqrt(pi) * width * wavelength (to quadrature)
    assert -F.sum() == pytest.approx(np.sqrt(np.pi) * 0.25 * 10.0, rel=1e-3)
    x = small.to_x(m.flat_state(0.05))
    imp = Imperfect(small, F, 0.3)
    assert np.allclose(imp.residual(x, 0.05), small.residual(x, 0.05) - 0.3 * F)
    hom = Imperfect(small, F, g=0.05, parameter="delta")
    assert np.array_equal(hom.dp(x, 0.1), -F)


def test_removing_the_imperfection_returns_the_flat_state(small):
    # below the first bifurcation point the only perfect equilibrium is the flat state (known
    # exactly); under the dent load the state differs from it by O(delta)
    g, F = 0.05, dent_load(small, [1.0])
    x_imp, br = load_imperfect(small, F, 0.01, 0.02, g)
    assert all(p.stable for p in br.points)
    x_flat = small.to_x(small.model.flat_state(g))
    assert np.linalg.norm(x_imp - x_flat) > 1e-3 * np.linalg.norm(x_flat)
    x0, fold = remove_imperfection(small, F, 0.01, g, x_imp)
    assert fold is None
    assert np.linalg.norm(x0 - x_flat) < 1e-8 * np.linalg.norm(x_flat)


@pytest.fixture(scope="module")
def two_wave_path(small):
    """The 2-wavelength model's exploration to B2: the observable wrinkle and, from the
    branch switching at B1, its half-wavelength-shifted copy."""
    from wrinkle.path.explore import explore

    ex = explore(small, 0.05, 0.3, max_depth=2, log=None, crease_pathway=False)
    return {b.role: b.branch for b in ex.branches}


def test_deflation_finds_the_shifted_wrinkle_from_the_observable_one_alone(small, two_wave_path):
    """Deflated Newton from the observable wrinkle (deflated, with its mirror image) finds the
    half-wavelength-shifted wrinkle, a stable state the exploration reaches only by branch
    switching at B1; every state it returns is an equilibrium with its own inertia and none
    is known. With the shifted wrinkle deflated too, it is not returned again. Seeds: 4 soft
    modes x 2 shifts; which seed lands where depends on the rounding (on an AMD EPYC the 2
    modes at shift 1 alone, enough on an AVX-512 Xeon, end on other states)."""
    from wrinkle.path.patterns import same_pattern
    from wrinkle.path.search import deflation_search

    obs = [p for p in two_wave_path["observable"].points if p.stable]
    mid = obs[len(obs) // 2]
    g = mid.p
    shifted = min(two_wave_path["shifted copy"].points, key=lambda p: abs(p.p - g))
    assert abs(shifted.p - g) < 0.02  # the copy is traced over the same growths

    def search(known):
        return deflation_search(
            small,
            [g],
            lambda _: known,
            (0.05, 0.3),
            modes=4,
            amplitudes=(0.5,),
            shifts=(1.0, 5.0),
        )

    def is_shifted(f):
        from wrinkle.continuation.engine import Params, correct

        y = correct(small, shifted.u, g, np.append(np.zeros(len(shifted.u)), 1.0), Params())[0]
        return same_pattern(small, f.x, y, g, 1e-4) is not None

    finds = search([("observable", mid.u)])
    scale = max(1.0, float(np.linalg.norm(small.dp(mid.u, g))))
    for f in finds:
        assert f.method == "deflation" and f.new and f.g == g
        assert np.linalg.norm(small.residual(f.x, g)) <= 1e-9 * scale
        assert f.negative == small.factorise(small.jacobian(f.x, g)).negative
        assert same_pattern(small, f.x, mid.u, g, 1e-4) is None  # not the deflated state
    hit = [f for f in finds if is_shifted(f)]
    assert len(hit) == 1 and hit[0].negative == 0

    y = hit[0].x
    again = search([("observable", mid.u), ("shifted", y)])
    assert not any(is_shifted(f) for f in again)

    # the side by side: a homotopy state equal to the shifted wrinkle (here its mirror image,
    # at another growth of its stable stretch) is recognised as found by both searches
    from wrinkle.path.search import Found, cross_check

    pts = [p for p in two_wave_path["shifted copy"].points if p.stable]
    other = min(pts, key=lambda p: abs(p.p - (g + 0.005)))
    h = Found("dents ...", g=other.p, x=small.mirror(other.u), new=True, negative=0)
    h.g_from, h.g_to = min(p.p for p in pts), max(p.p for p in pts)
    h.stretch_states = [(p.p, small.mirror(p.u)) for p in pts]
    assert h.g_from <= g <= h.g_to and abs(h.g - g) > 1e-3
    cross_check(small, [h, *finds])
    assert hit[0].also_found_by == "homotopy" and h.also_found_by == "deflation"
    assert all(not f.also_found_by for f in finds if f is not hit[0])


def _branch(grid, g_loss, origin="B2"):
    """A branch starting at ``grid[0]`` (its origin point), stable up to ``g_loss``."""
    pts = [NS(p=g, stable=g < g_loss) for g in grid]
    ev = Event(kind="bifurcation", p=g_loss, u=None, negative_before=0, negative_after=1)
    return NS(origin=origin, branch=NS(points=pts, events=[ev]))


def test_g_star_is_the_middle_of_the_pinpointed_stretch_whatever_the_steps():
    """g* (Fig 9's search growth) is defined by value: two step sequences over the same
    stretch, B2 = 0.153947 to the loss of stability at 0.156522, give the same g*; by the
    stable points' index it moved with the steps (0.154474 vs 0.154326 on a rounding change)."""
    ex = NS(points=[NS(label="B1", g_f=0.1217), NS(label="B2", g_f=0.153947)])
    ends = []
    for grid in (np.linspace(0.153947, 0.1570, 8), np.geomspace(0.153947, 0.1571, 13)):
        br = _branch(grid, 0.156522)
        stab = [q for q in br.branch.points if q.stable]
        ends.append(stable_stretch_ends(ex, br, stab))
    assert ends[0] == ends[1] == (0.153947, 0.156522)


def test_a_stretch_that_starts_unstable_starts_at_its_first_stable_point():
    """A branch unstable at its origin (it restabilises, e.g. beyond a fold) has no
    pinpointed start: its stretch starts at its first stable point; one stable to its end
    ends at its last point."""
    ex = NS(points=[NS(label="B2", g_f=0.15)])
    br = _branch([0.15, 0.151, 0.152, 0.153], 0.1525)
    br.branch.points[0].stable = br.branch.points[1].stable = False
    stab = [q for q in br.branch.points if q.stable]
    assert stable_stretch_ends(ex, br, stab) == (0.152, 0.1525)
    br.branch.events, br.branch.points[-1].stable = [], True
    stab = [q for q in br.branch.points if q.stable]
    assert stable_stretch_ends(ex, br, stab) == (0.152, 0.153)


def test_the_point_past_a_turn_stays_on_the_sheet_past_it():
    """``beyond_turn``: the farthest stable point after the turn that ends a stretch and
    before the branch turns again (the chunk that met the turn ran on: a sheet can be a step
    long), none past an unstable point; no point for a turn that was not followed."""
    from wrinkle.path.follow import StretchEnd, beyond_turn

    def end(ps, stable=None):
        stable = stable or [True] * len(ps)
        pts = [NS(p=p, stable=s) for p, s in zip(ps, stable, strict=True)]
        return StretchEnd(0.3, "turn", 0.0, None, NS(points=pts))

    assert beyond_turn(None, end([0.5, 0.4, 0.3, 0.35, 0.4, 0.38, 0.36])).p == 0.35
    assert beyond_turn(None, end([0.5, 0.4, 0.3, 0.35, 0.4, 0.45])).p == 0.45
    unstable = [True, True, True, True, False, True]
    assert beyond_turn(None, end([0.5, 0.4, 0.3, 0.35, 0.4, 0.45], unstable)).p == 0.35
    assert beyond_turn(None, StretchEnd(0.3, "turn", 0.0)) is None
    assert beyond_turn(None, StretchEnd(0.3, "limit", float("nan"))) is None
