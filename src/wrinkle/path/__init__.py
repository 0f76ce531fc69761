"""The bilayer's explorations on the continuation engine (:mod:`wrinkle.continuation`):
:mod:`~wrinkle.path.bilayer` (the FE model as a continuation problem, the adapter that turns
the FE model's failures into the engine's ``SolveError``), :mod:`~wrinkle.path.explore`
(observable path and branch tree), :mod:`~wrinkle.path.search` (stable states off the path,
nudging), :mod:`~wrinkle.path.span` (the growth span an exploration covers),
:mod:`~wrinkle.path.verdict` (super/subcritical from the FE), and
:mod:`~wrinkle.path.accuracy`.
"""
