"""The growth span an exploration covers: ``g_f`` from ``0.8 g_f,cr`` (below B1, on the flat
path) to ``max(factor g_f,cr, g_max)`` (far enough past B1 for the secondary points of a stiff
film, whose ``g_f,cr`` is small). One definition for ``wrinkle path``, ``multistability``,
``convergence`` and the benchmarks."""

#: defaults of ``wrinkle path --growth-max-factor`` and ``--growth-max``
GROWTH_MAX_FACTOR = 3.0
GROWTH_MAX = 0.45
#: the start, below B1 as a fraction of ``g_f,cr``
GROWTH_START_FACTOR = 0.8


def growth_span(g_cr, factor=GROWTH_MAX_FACTOR, g_max=GROWTH_MAX):
    """``(g_start, g_end)`` of an exploration from the critical growth ``g_cr``."""
    return GROWTH_START_FACTOR * g_cr, max(factor * g_cr, g_max)
