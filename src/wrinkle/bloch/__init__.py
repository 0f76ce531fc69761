"""The infinite bilayer beyond B1: Bloch-Floquet stability of the periodic sinusoidal wrinkle.

An independent second method for the first secondary bifurcation (docs/methods/bloch.md). It
shares only the material law (:mod:`wrinkle.material`) and the continuation engine
(:mod:`wrinkle.continuation`, which sees a problem and nothing else) with the rest of the
package; no FE mesh, element or pre-state code is reused.

:mod:`~wrinkle.bloch.cell` (one wavelength: Fourier series in X1 times Lagrange elements in X2,
the energy's gradient and Hessian on any trigonometric basis), :mod:`~wrinkle.bloch.wrinkle`
(the fully nonlinear periodic wrinkle followed in growth, its Bloch blocks, the period-doubling
point and the stability boundary ``g_f(q)``), :mod:`~wrinkle.bloch.convergence` (refinement of
harmonics, elements through X2 and depth; error against run time).
"""
