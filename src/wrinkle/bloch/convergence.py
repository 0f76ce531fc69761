r"""Refinement of the Bloch reference and the analysis behind ``wrinkle bloch``.

The period-doubling growth B2 is computed at a reference resolution and again with each of
three resolutions coarsened on its own (harmonics ``N`` in X1, degree ``p`` of the X2
elements, depth ``q_min H``), each family three members with the reference as the finest. Per
family: the differences ``d1 = x1 - x0``, ``d2 = x2 - x1``, the contraction ``rho = d2/d1``,
the observed algebraic order ``log|d1/d2| / log(r2/r1)`` in the family's parameter ``r``, the
Aitken extrapolation ``x2 - d2^2/(d2 - d1)`` (for ``0 < rho < 1``, the geometric convergence
of a spectral/p family) and an error bar ``3 |x2 - x_extrapolated|`` (the safety factor of
Roache's grid convergence index for an order not confirmed by a fourth member); outside the
asymptotic range (``rho`` outside ``(0, 1)``) the bar is ``max(|d1|, |d2|)``. The reference's
relative error estimate is the sum of the three bars over ``x2``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.bloch.cell import Cell, Resolution
from wrinkle.bloch.wrinkle import (
    BlochError,
    WrinkleBranch,
    bloch_crossing,
    mode_name,
    period_doubling,
    q_grid,
    small_amplitude_c1,
    stability_map,
)
from wrinkle.continuation.engine import Params
from wrinkle.refinement import SAFETY, FamilyResult, study_family  # noqa: F401 (re-exported)

#: the reference resolution: B2 converged to < 1e-4 relative at the issue's points (see the
#: README's Bloch section and ``results/<scene>/bloch/*.nc``)
REFERENCE = Resolution(harmonics=12, degree=6, film_elements=2, substrate_elements=10, depth=20.0)

#: each family coarsens one resolution of the reference (the last member is the reference)
FAMILIES = {
    "harmonics": (8, 10, 12),
    "degree": (4, 5, 6),
    "depth": (12.0, 16.0, 20.0),
}
#: the map's resolution: the coarsest member of the families within 1e-4 of the
#: extrapolated B2 at every point of the paper scene (harmonics 10 is the largest error,
#: 2.8e-5 at mu_f/mu_s = 10; degree 6 and depth 12 add < 1e-6); a Bloch block has
#: ``2 (2N + 1)`` functions per node and its banded Cholesky costs ``~ N^3``, so the map
#: does not run at the reference's N = 12. Its error is measured where both exist: the
#: columns q = k/2 (against B2) and q = k/4 (against the pinpointed crossing).
MAP_REFERENCE = Resolution(
    harmonics=10, degree=6, film_elements=2, substrate_elements=10, depth=12.0
)


TOLERANCE = 1e-4  # the convergence target for B2 (relative)


def _member(ref: Resolution, family: str, value) -> Resolution:
    return replace(ref, **{family: value})


def _dofs(cell: Cell) -> int:
    return (cell.n_nodes - 1) * (2 * cell.res.harmonics + 1)


@dataclass
class BlochAnalysis:
    """Everything ``wrinkle bloch`` reports (lengths in h_f)."""

    mu_ratio: float
    growth_ratio: float
    nu: float
    kh_cr: float
    g_f_cr_exact: float
    g_f_cr: float  # the reference cell's discrete B1
    period_doubling_g_f: float
    period_doubling_centre: str
    period_doubling_g_f_classes: dict
    period_doubling_stable_to: dict  # a class without a crossing: the g_f it stays stable to
    period_doubling_amplitude: float
    error_estimate: float
    converged: bool
    families: list
    resolution: dict
    first_instability_g_f: float | None = None
    first_instability_q_over_k: float | None = None
    first_instability_mode: str | None = None
    map_error_at_half: float | None = None  # the map's q = k/2 boundary against B2, relative
    map_error_refined: dict = field(default_factory=dict)  # q/k -> against the pinpointed
    quadrupling_g_f: float | None = None  # the map's boundary at q = k/4 (if on the grid)
    side_band_g_f: float | None = None  # the map's boundary at its smallest q
    side_band_q_over_k: float | None = None
    map_resolution: dict | None = None
    #: boundaries pinpointed at the reference resolution on B2's branch: {q/k: g_f or None}
    refined_boundary: dict = field(default_factory=dict)
    c1_branch: float | None = None  # (g_f - g_f,cr)/A_s^2 as A_s -> 0 on the branch
    c1_branch_spread: float | None = None
    map: object = field(repr=False, default=None)
    runtime_s: float = 0.0

    def to_dict(self):
        out = {k: v for k, v in self.__dict__.items() if k not in ("map", "families")}
        out["families"] = [f.to_dict() for f in self.families]
        return out

    def summary(self) -> dict:
        """The JSON summary of ``wrinkle bloch`` (:data:`SUMMARY_KEYS`, then the refinement
        families)."""
        d = self.to_dict()
        return {**{k: d[k] for k in SUMMARY_KEYS}, "families": d["families"]}


#: the keys of :meth:`BlochAnalysis.summary`, in its order
SUMMARY_KEYS = (
    "mu_ratio",
    "growth_ratio",
    "nu",
    "g_f_cr",
    "g_f_cr_exact",
    "kh_cr",
    "period_doubling_g_f",
    "period_doubling_centre",
    "period_doubling_g_f_classes",
    "period_doubling_stable_to",
    "period_doubling_amplitude",
    "first_instability_g_f",
    "first_instability_q_over_k",
    "first_instability_mode",
    "quadrupling_g_f",
    "side_band_g_f",
    "side_band_q_over_k",
    "map_error_at_half",
    "map_error_refined",
    "map_resolution",
    "refined_boundary",
    "c1_branch",
    "c1_branch_spread",
    "error_estimate",
    "converged",
    "resolution",
    "runtime_s",
)


def analyse(
    bilayer: Bilayer,
    q_points=32,
    reference: Resolution = REFERENCE,
    families=FAMILIES,
    g_end_factor=1.5,
    map_reference: Resolution = MAP_REFERENCE,
    refined_q=(0.25,),
):
    """B2 with its refinement study and (``q_points > 0``) the stability map to
    ``g_end_factor`` times B2 on ``q/k = j / (2 q_points)``."""
    from wrinkle.analytic.critical import sinusoidal_minimum  # the wave number only

    t0 = time.perf_counter()
    loc, _ = sinusoidal_minimum(bilayer, purpose="the periodic wrinkle")
    kh, g_exact = loc.kh, loc.g_f
    ref_cell = Cell(bilayer, kh, reference, 0.5 * kh)
    tr = time.perf_counter()
    ref = period_doubling(ref_cell, g_exact)
    ref_time = time.perf_counter() - tr
    centre = ref.centre
    results = []
    for fam, values in families.items():
        if values[-1] != getattr(reference, fam):
            raise ValueError(f"family {fam!r} must end at the reference's {fam}")
        xs, dofs, times = [], [], []
        for v in values[:-1]:
            cell = Cell(bilayer, kh, _member(reference, fam, v), 0.5 * kh)
            tm = time.perf_counter()
            r = period_doubling(cell, g_exact, centres=(centre,))
            times.append(time.perf_counter() - tm)
            xs.append(r.classes[centre].g_f)
            dofs.append(_dofs(cell))
        xs.append(ref.classes[centre].g_f)
        dofs.append(_dofs(ref_cell))
        times.append(ref_time)
        results.append(study_family(fam, values, xs, dofs, times))
    b2 = ref.g_f
    err = sum(f.error_bar for f in results) / b2
    out = BlochAnalysis(
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        nu=bilayer.nu,
        kh_cr=float(kh),
        g_f_cr_exact=float(g_exact),
        g_f_cr=ref.g_f_cr,
        period_doubling_g_f=b2,
        period_doubling_centre=centre,
        period_doubling_g_f_classes={c: x.g_f for c, x in ref.classes.items()},
        period_doubling_stable_to=ref.stable_to,
        period_doubling_amplitude=ref.classes[centre].amplitude,
        error_estimate=err,
        converged=bool(err < TOLERANCE),
        families=results,
        resolution=reference.to_dict(),
    )
    if q_points:
        qk = q_grid(q_points)
        out.map = bloch_map(bilayer, kh, g_exact, qk, g_end_factor * b2, map_reference)
        out.map_resolution = out.map.branch.cell.res.to_dict()
        mb = out.map.boundary_g_f
        bg = mb.copy()
        if math.isclose(qk[-1], 0.5):
            bg[-1] = b2  # the pinpointed class crossing (the map's column is its check)
            if np.isfinite(mb[-1]):
                out.map_error_at_half = float(mb[-1] / b2 - 1)
        for j, x in enumerate(qk):
            if math.isclose(x, 0.25):
                out.quadrupling_g_f = _finite(mb[j])
        out.side_band_q_over_k = float(qk[0])
        out.side_band_g_f = _finite(mb[0])
        if np.any(np.isfinite(bg)):
            j = int(np.nanargmin(bg))
            out.first_instability_g_f = float(bg[j])
            out.first_instability_q_over_k = float(qk[j])
            out.first_instability_mode = mode_name(qk[j], centre if j == len(qk) - 1 else None)
    for x in refined_q:  # e.g. the quadrupling, the FE widths' lowest threshold where not B2
        c = bloch_crossing(ref.branch, x * kh)
        out.refined_boundary[float(x)] = None if c is None else c.g_f
        j = np.flatnonzero(np.isclose(out.map.q_over_k, x)) if out.map is not None else []
        if c is not None and len(j) and np.isfinite(out.map.boundary_g_f[j[0]]):
            out.map_error_refined[float(x)] = float(out.map.boundary_g_f[j[0]] / c.g_f - 1)
    out.c1_branch, out.c1_branch_spread = small_amplitude_c1(ref_cell, g_exact)
    out.runtime_s = time.perf_counter() - t0
    return out


def _finite(x):
    return float(x) if np.isfinite(x) else None


def map_resolution(reference: Resolution, kh: float, q_min: float) -> Resolution:
    """``reference`` with as many substrate elements as keep the reference B2 cell's
    geometric grading ratio down to the deeper ``reference.depth / q_min``: the interface
    region is resolved as in the B2 cell, the extra elements go below it."""
    top = 1.0 / reference.film_elements
    d0 = reference.depth / (0.5 * kh)
    n0 = reference.substrate_elements
    if n0 * top >= d0:
        return reference
    lo, hi = 1.0 + 1e-12, 4.0
    for _ in range(200):  # the B2 cell's ratio: top (r^n0 - 1)/(r - 1) = d0
        r = 0.5 * (lo + hi)
        lo, hi = (r, hi) if top * (r**n0 - 1) / (r - 1) < d0 else (lo, r)
    d = reference.depth / q_min
    n = max(n0, int(math.ceil(math.log(1 + d * (r - 1) / top) / math.log(r))))
    return replace(reference, substrate_elements=n)


def bloch_map(bilayer: Bilayer, kh, g_guess, q_over_k, g_end, reference=None):
    """The stability map on a cell deep enough for the smallest ``q`` (default resolution
    :data:`MAP_REFERENCE`)."""
    reference = reference or MAP_REFERENCE
    q_min = float(np.min(q_over_k)) * kh
    cell = Cell(bilayer, kh, map_resolution(reference, kh, q_min), q_min)
    prm = Params(ds=0.05, ds_max=0.25, corrector_ratio=0.3, newton_tol=1e-11, pin_tol=1e-12)
    branch = WrinkleBranch(cell, g_guess, prm)  # the map samples the branch: longer steps
    return stability_map(branch, q_over_k, g_end)


__all__ = ["BlochError", "FAMILIES", "REFERENCE", "analyse", "bloch_map", "study_family"]
