"""The catalogue of the FE refinement families (``wrinkle convergence --family``): each a
description and its members coarse to fine, a member one discretisation (mesh density, element
degree) and the family's refinement parameter at it. Names only, no model: the config schema
and the command line read the family names from here."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, replace

from wrinkle.fe.mesh import LEVELS, MeshLevel


@dataclass(frozen=True)
class Member:
    """One discretisation: a mesh density, an element degree, and the family's refinement
    parameter at it (the abscissa of the observed order)."""

    label: str
    level: MeshLevel
    degree: int
    value: float

    def to_dict(self):
        return {
            "label": self.label,
            "mesh_level": next((k for k, v in LEVELS.items() if v == self.level), None),
            "degree": self.degree,
            "value": self.value,
            "per_wave": self.level.per_wave,
            "film_rows": self.level.n_film,
            "first_substrate_row_per_wave": self.level.h0_per_wave,
            "grading": self.level.grading,
        }


def _on_level3(**changes) -> MeshLevel:
    return replace(LEVELS[3], **changes)


def _family(what, members):
    return what, tuple(Member(*m) for m in members)


#: name -> (what it refines, members coarse to fine). The separated families refine one
#: density of level 3 at p = 4 by a factor 2 per member (so the Aitken value is Richardson's
#: with the observed order); their middle member is level 3 at p = 4 (the first substrate
#: row fixed at level 3's 0.5 h_f for L_crw >= 7.2 h_f, which holds at every point of the
#: scenes), which is also the p family's middle member.
FAMILIES = {
    "p": _family(
        "element degree p = 3, 4, 5 on mesh level 3",
        [("3p3", LEVELS[3], 3, 3), ("3p4", LEVELS[3], 4, 4), ("3p5", LEVELS[3], 5, 5)],
    ),
    "p6": _family(
        "element degree p = 4, 5, 6 on mesh level 3 (the p family one degree up: checks its bar)",
        [("3p4", LEVELS[3], 4, 4), ("3p5", LEVELS[3], 5, 5), ("3p6", LEVELS[3], 6, 6)],
    ),
    "h": _family(
        "mesh levels 2, 3, 4 (all densities together), p = 3",
        [(f"{lv}p3", LEVELS[lv], 3, LEVELS[lv].per_wave) for lv in (2, 3, 4)],
    ),
    "film": _family(
        "film element rows 1, 2, 4 (first substrate row 0.5 h_f, level 3 otherwise), p = 4",
        [(f"film{n}", _on_level3(n_film=n, h0_max=0.5), 4, n) for n in (1, 2, 4)],
    ),
    "wave": _family(
        "elements per wavelength 4, 8, 16 (level 3 otherwise), p = 4",
        [(f"wave{n}", _on_level3(per_wave=n), 4, n) for n in (4, 8, 16)],
    ),
    # the discretisation study's candidates (wrinkle.path.discretisation): degree 4 and 5 on
    # coarser levels, and degree 5 with fewer elements per wavelength at level 3's two film rows
    "p4h": _family(
        "mesh levels 1, 2, 3 (all densities together), p = 4",
        [(f"{lv}p4", LEVELS[lv], 4, LEVELS[lv].per_wave) for lv in (1, 2, 3)],
    ),
    "p5h": _family(
        "mesh levels 0, 1, 2 (all densities together), p = 5",
        [(f"{lv}p5", LEVELS[lv], 5, LEVELS[lv].per_wave) for lv in (0, 1, 2)],
    ),
    "p5wave": _family(
        "elements per wavelength 4, 5, 6 (level 3 otherwise: two film rows), p = 5",
        [(f"wave{n}p5", _on_level3(per_wave=n), 5, n) for n in (4, 5, 6)],
    ),
    # the production mesh of the post-critical stage (the discretisation study's choice at
    # p = 5) with p - 1 and p + 1 on it: the cheap per-point bar and its out-of-sample check
    "w6p": _family(
        "element degree p = 4, 5, 6 at 6 elements per wavelength (level 3 otherwise: two film "
        "rows)",
        [(f"wave6p{p}", _on_level3(per_wave=6), p, p) for p in (4, 5, 6)],
    ),
    "depth": _family(
        "substrate rows: first row 1, 0.5, 0.25 h_f growing by 1.5625, 1.25, 1.118 "
        "(about twice the rows per member; level 3 otherwise), p = 4",
        [
            (f"rows{i}", _on_level3(h0_per_wave=1.0, h0_max=h0, grading=q), 4, 1.0 / h0)
            for i, (h0, q) in enumerate(((1.0, 1.25**2), (0.5, 1.25), (0.25, 1.25**0.5)))
        ],
    ),
}


#: the production discretisation of the post-critical stage (``wrinkle path`` without
#: ``--mesh`` / ``--degree``, the scene's explorations): the discretisation study's choice, the
#: cheapest member whose error after B1 is within 1e-3 at its points
#: (``docs/results/studies/discretisation``), and its bar member, p - 1 on the same mesh
#: (:mod:`wrinkle.path.bars`; the study's ``bar_check`` tests that bar against p = 6)
PRODUCTION = "wave6p5"
PRODUCTION_BAR = "wave6p4"
#: the production and its bar member as a two-member family (``wrinkle search-states --family
#: bar``: Fig 9's states on both, each end of a stable range with the production's value and
#: their difference as its bar; two members show no convergence and extrapolate nothing)
FAMILIES["bar"] = (
    "the production discretisation and its bar member (p - 1 on its mesh): "
    f"{PRODUCTION_BAR}, {PRODUCTION}",
    tuple(
        next(m for _, ms in FAMILIES.values() for m in ms if m.label == x)
        for x in (PRODUCTION_BAR, PRODUCTION)
    ),
)


def family(name):
    """``(description, members)`` of a family name (a one-line refusal for an unknown one)."""
    try:
        return FAMILIES[name]
    except KeyError:
        raise ValueError(
            f"--family: unknown refinement family {name!r} (known: {', '.join(FAMILIES)})"
        ) from None


def _members_by_label():
    """Every family's members by label, and each label's canonical one: the first label of
    the same discretisation (mesh and degree; ``wave8`` is ``3p4``)."""
    out, canon = {}, {}
    for _, members in FAMILIES.values():
        for m in members:
            first = out.setdefault(m.label, m)
            assert (first.level, first.degree) == (m.level, m.degree), f"{m.label}: two meshes"
            same = next(k for k, v in out.items() if (v.level, v.degree) == (m.level, m.degree))
            canon[m.label] = same
    return out, canon


#: every family's members by label (p and p6 share 3p4 and 3p5; p and h share 3p3, with
#: another refinement parameter), and :data:`CANONICAL` label per label: one run of a
#: discretisation at a point serves every family that has it
MEMBERS, CANONICAL = _members_by_label()


def discretisation(name) -> Member:
    """The catalogue's discretisation ``name`` (a member label, e.g. ``3p3``, ``wave6p5``);
    a one-line refusal for an unknown one."""
    try:
        return MEMBERS[name]
    except KeyError:
        raise ValueError(
            f"--discretisation: unknown discretisation {name!r} (known: {', '.join(MEMBERS)})"
        ) from None


def identity(level, degree) -> dict:
    """How datasets and summaries name a discretisation (mesh ``level``: a ladder level
    ``k`` of :data:`~wrinkle.fe.mesh.LEVELS` or a :class:`~wrinkle.fe.mesh.MeshLevel`, element
    ``degree``): ``discretisation``, the catalogue's label for this mesh and degree (its
    canonical one: ``wave8`` is ``3p4``), else ``<k>p<degree>`` for a ladder level, else
    ``""``; ``mesh_level``, the ladder level ``k`` or None for a mesh off the ladder (as
    ``wave6p5``'s 6 elements per wavelength); ``element_degree``."""
    on_ladder = isinstance(level, numbers.Integral)
    lv = LEVELS[int(level)] if on_ladder else level
    k = int(level) if on_ladder else next((j for j, v in LEVELS.items() if v == lv), None)
    label = next((k for k, m in MEMBERS.items() if (m.level, m.degree) == (lv, degree)), "")
    label = CANONICAL.get(label, label)
    if not label and k is not None:
        label = f"{k}p{degree}"
    return {"discretisation": label, "mesh_level": k, "element_degree": int(degree)}


def identity_attrs(level, degree) -> dict:
    """:func:`identity` for netCDF attributes: ``mesh_level`` left out where it is None."""
    return {k: v for k, v in identity(level, degree).items() if v is not None}
