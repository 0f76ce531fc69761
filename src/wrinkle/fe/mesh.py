"""Structured, graded mesh of Lagrange quadrilaterals of degree ``p`` (``(p + 1)^2`` nodes,
default the 16-node bicubic) for the bilayer (lengths in h_f).

Width ``L`` (X1 in [0, L]), film ``0 < X2 < 1``, substrate ``-D < X2 < 0``. Element columns
are uniform in X1; the film has ``n_film`` uniform rows; the substrate rows grow geometrically
from the interface (first row ``h0``, ratio ``q``) down to the bottom, so the mesh is densest
at the interface and the free surface and coarsens with depth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wrinkle.fe.element import DEFAULT_DEGREE, check_degree


@dataclass(frozen=True)
class MeshLevel:
    """Density knob: elements per wavelength in X1, film rows, first substrate row as a
    fraction of the wavelength, substrate grading ratio; the first substrate row is at most
    ``h0_max`` (in h_f; None: one film row, ``1 / n_film``)."""

    per_wave: float
    n_film: int
    h0_per_wave: float
    grading: float
    h0_max: float | None = None

    def first_substrate_row(self, wavelength):
        """The first substrate row's height (h_f) for waves of length ``wavelength``."""
        cap = 1.0 / self.n_film if self.h0_max is None else self.h0_max
        return min(self.h0_per_wave * wavelength, cap)


#: mesh levels of the convergence study (the default is chosen from it, see README)
LEVELS = {
    0: MeshLevel(per_wave=3, n_film=1, h0_per_wave=0.25, grading=1.6),
    1: MeshLevel(per_wave=4, n_film=1, h0_per_wave=0.16, grading=1.45),
    2: MeshLevel(per_wave=6, n_film=1, h0_per_wave=0.10, grading=1.32),
    3: MeshLevel(per_wave=8, n_film=2, h0_per_wave=0.07, grading=1.25),
    4: MeshLevel(per_wave=11, n_film=2, h0_per_wave=0.05, grading=1.18),
}
DEFAULT_LEVEL = 3  # first level with every Table-2 eigenvalue within 2e-4 of the exact reference

#: the largest model built: about 11x the largest one a rule builds (Fig 9, L = 7 L_crw at
#: level 4: 45k dofs); beyond it the factorisations' fill and time are outside what this
#: project sizes for a 2-core, 24 GiB machine
MAX_DOFS = 500_000


@dataclass
class Mesh:
    x: np.ndarray  # node columns (p nx + 1)
    y: np.ndarray  # node rows (p ny + 1), bottom first
    conn: np.ndarray  # (n_el, (p + 1)^2) node numbers
    film: np.ndarray  # (n_el,) bool
    hx: np.ndarray  # (n_el,) element widths
    hy: np.ndarray  # (n_el,) element heights
    origin: np.ndarray  # (n_el, 2) lower-left corner

    @property
    def n_nodes(self):
        return self.x.size * self.y.size

    def coords(self):
        X, Y = np.meshgrid(self.x, self.y)
        return np.column_stack([X.ravel(), Y.ravel()])

    def node(self, ix, iy):
        return iy * self.x.size + ix


def _element_nodes(edges, p):
    """Element edges -> node coordinates with ``p - 1`` equispaced interior nodes each."""
    pts = [edges[0]]
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        pts += [a + k * (b - a) / p for k in range(1, p)] + [b]
    return np.array(pts)


def substrate_rows(depth, h0, q):
    """Row edges from the interface down to ``-depth``: sizes h0, h0 q, ... (last one
    stretched so the rows end exactly at the bottom)."""
    edges = [0.0]
    h = h0
    while -edges[-1] + h < depth:
        edges.append(edges[-1] - h)
        h *= q
    if depth + edges[-1] < 0.3 * h / q and len(edges) > 1:
        edges[-1] = -depth  # merge a sliver into the last row
    else:
        edges.append(-depth)
    return np.array(edges[::-1])


def bilayer_mesh(length, depth, wavelength, level=DEFAULT_LEVEL, degree=DEFAULT_DEGREE) -> Mesh:
    """Mesh for a model of width ``length`` and substrate depth ``depth``, resolving waves of
    length ``wavelength`` (all in h_f) at density ``level`` (see :data:`LEVELS`) with
    elements of degree ``degree``."""
    p = check_degree(degree)
    if not (length > 0 and depth > 0 and wavelength > 0):
        raise ValueError("length, depth and wavelength must be positive")
    lv = LEVELS[level] if isinstance(level, int) else level
    nx = max(2, math.ceil(lv.per_wave * length / wavelength))
    xe = np.linspace(0.0, length, nx + 1)
    h0 = lv.first_substrate_row(wavelength)
    ye = np.concatenate(
        [substrate_rows(depth, h0, lv.grading), np.linspace(0.0, 1.0, lv.n_film + 1)[1:]]
    )
    ny = ye.size - 1
    dofs = 2 * (p * nx + 1) * (p * ny + 1)
    if dofs > MAX_DOFS:
        from wrinkle.errors import InputError

        raise InputError(
            f"model too large: width {length:g} h_f, depth {depth:g} h_f at mesh level {level} "
            f"give {dofs:.3g} dofs (limit {MAX_DOFS:.0e}): use a narrower model or a coarser level"
        )
    x, y = _element_nodes(xe, p), _element_nodes(ye, p)
    ex, ey = np.meshgrid(np.arange(nx), np.arange(ny))
    ex, ey = ex.ravel(), ey.ravel()
    i = np.arange(p + 1)
    ix = p * ex[:, None, None] + i[None, None, :]
    iy = p * ey[:, None, None] + i[None, :, None]
    conn = (iy * x.size + ix).reshape(-1, (p + 1) ** 2)  # local a = i + (p + 1) j
    film = ye[ey] >= 0.0
    return Mesh(
        x=x,
        y=y,
        conn=conn,
        film=film,
        hx=np.diff(xe)[ex],
        hy=np.diff(ye)[ey],
        origin=np.column_stack([xe[ex], ye[ey]]),
    )
