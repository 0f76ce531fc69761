"""Which report rows belong to which figure: the paper's figures and tables in its order,
then the studies beyond it. One catalogue for the README's results at a glance
(:mod:`wrinkle.docgen`) and the per-figure pages of the HTML report (:mod:`.html`)."""

from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass


@dataclass(frozen=True)
class Figure:
    """One line of the results at a glance: a paper figure or table, or a study beyond it,
    its report rows (fnmatch patterns over row ids) and its figure in the recorded run."""

    key: str
    title: str
    patterns: tuple
    figure: str | None = None


#: the paper's figures and tables in its order, then the studies beyond it; a row belongs to
#: the first entry one of whose patterns matches its id (the rest: accuracy studies, limits)
FIGURES = (
    Figure(
        "Fig 3",
        "critical strain and width against mu_f/mu_s, uniform growth",
        ("critical.eps_cr.*", "critical.argmin_L_crw.*", "fe.width.*.rg1"),
        "fig3",
    ),
    Figure(
        "Fig 4",
        "critical growth against r_g, Biot threshold",
        ("critical.biot_threshold.*", "fe.width.*"),
        "fig4",
    ),
    Figure(
        "Fig 5",
        "critical growth against kh: the local minimum",
        ("critical.local_minimum.*",),
        "fig5",
    ),
    Figure("Fig 6", "super/subcritical boundary (c1 = 0)", ("c1.*", "fe.verdict.*"), "fig6"),
    Figure("Table 2", "FE flat-path bifurcations at mu_f/mu_s = 2.5", ("fe.table2.*",), None),
    Figure("Fig 7", "phase diagram, uniform growth", ("phase.uniform.*", "path.mu*"), "fig7"),
    Figure("Fig 8", "phase diagram, differential growth", ("phase.differential.*",), "fig8"),
    Figure("Fig 9", "multistability at L = 5, 6, 7 L_crw", ("multistability.*",), "fig9"),
    Figure("Bloch", "beyond the paper: the infinite bilayer beyond B1", ("bloch.*",), "bloch"),
    Figure(
        "Families",
        "beyond the paper: converged post-critical numbers, mesh checks",
        ("path.convergence.*", "path.level_check.*"),
        None,
    ),
)

#: the order in which a group's rows are worst
WORST = ("differs", "not reproduced", "unresolved", "claim", "reproduced")


def slug(key: str) -> str:
    """A file name for an entry: ``Fig 7`` -> ``fig-7``."""
    return re.sub(r"[^a-z0-9]+", "-", key.lower()).strip("-")


def matches(row, fig: Figure) -> bool:
    return any(fnmatch.fnmatchcase(row["id"], p) for p in fig.patterns)


def by_figure(rows) -> dict:
    """``{key: [rows]}`` for every entry of :data:`FIGURES` (first match wins) and ``None``
    for the rows of none."""
    out = {fig.key: [] for fig in FIGURES}
    out[None] = []
    for r in rows:
        fig = next((f for f in FIGURES if matches(r, f)), None)
        out[fig.key if fig else None].append(r)
    return out


def worst_row(rows):
    """The first of ``rows`` with the worst status (None for no rows)."""
    return min(rows, key=lambda r: WORST.index(r["status"])) if rows else None
