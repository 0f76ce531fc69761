"""The continuation engine, independent of the bilayer and of the FE model (numpy and scipy
only): it sees a :class:`~wrinkle.continuation.problem.Problem` (residual, Jacobian, parameter
derivative, and a factorisation with inertia) and nothing else.

:mod:`~wrinkle.continuation.problem` (the problem protocol, the dense factorisation and the
engine's :class:`~wrinkle.continuation.problem.SolveError`), :mod:`~wrinkle.continuation.engine`
(pseudo-arclength steps, inertia-based event detection, pinpointing, branch switching,
deduplication). The bilayer's adapter is :mod:`wrinkle.path.bilayer`.
"""
