"""Path following, independent of the bilayer: it sees a residual, a Jacobian and a parameter.

:mod:`wrinkle.path.problem` (the problem interface), :mod:`wrinkle.path.continuation`
(pseudo-arclength with inertia-based event detection, pinpointing and branch switching).
"""
