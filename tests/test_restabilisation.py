"""Subcritical children: the fold and the first stable point of a followed branch."""

from types import SimpleNamespace as NS

from wrinkle.path.explore import restabilisation


def _branch(gs, negs):
    return NS(points=[NS(p=g, negative=n) for g, n in zip(gs, negs, strict=True)])


def test_fold_then_stable():
    # leaves the point downwards (unstable), turns at a fold, comes back stable
    br = _branch([0.24925, 0.24924, 0.249226, 0.249227, 0.2493], [1, 1, 1, 0, 0])
    assert restabilisation(br) == (0.249226, 0.249227)


def test_supercritical_and_never_stable():
    assert restabilisation(_branch([0.25, 0.26], [0, 0])) == (None, None)
    assert restabilisation(_branch([0.25, 0.24, 0.23], [1, 1, 2])) == (None, None)
    assert restabilisation(_branch([], [])) == (None, None)
