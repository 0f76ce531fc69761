"""The bilayer's explorations on the continuation engine (:mod:`wrinkle.continuation`):
:mod:`~wrinkle.path.bilayer` (the FE model as a continuation problem, the adapter that turns
the FE model's failures into the engine's ``SolveError``), :mod:`~wrinkle.path.explore`
(observable path and branch tree), :mod:`~wrinkle.path.follow` (the step settings of every
follow, and the one follow of a stable stretch), :mod:`~wrinkle.path.patterns` (the names of
patterns, ties and verdicts), :mod:`~wrinkle.path.search` (stable states off the path:
imperfection homotopy, deflation), :mod:`~wrinkle.path.multistability` (Fig 9's study at one
width, with nudging), the refinement families (catalogue :mod:`wrinkle.fe.families`, studies
:mod:`~wrinkle.path.convergence`, :mod:`~wrinkle.path.state_family`, their datasets
:mod:`~wrinkle.path.family_dataset` and tables :mod:`~wrinkle.path.budget`), the results'
formats (:mod:`~wrinkle.path.formats`), :mod:`~wrinkle.path.span` (the growth span an
exploration covers), :mod:`~wrinkle.path.criticality` (super/subcritical from the FE: Fig 6's
FE points), and :mod:`~wrinkle.path.accuracy`.
"""
