"""The verification counts of a scene, generated from its report (never typed): the
``verification-counts:S`` block of the README and docs (:mod:`wrinkle.docgen`)."""

from __future__ import annotations

from wrinkle.verify.report import STATUSES


def count_block(ds, scene):
    """Markdown of a report dataset's counts: findings per status (the rows that are not
    evidence of another), the evidence rows and the defects."""
    c = {s: int(ds.attrs[f"count_{s.replace(' ', '_')}"]) for s in STATUSES}
    parts = ", ".join(f"{c[s]} {s}" for s in STATUSES)
    evidence = int(ds.attrs.get("count_evidence_rows", 0))
    defects = int(ds.attrs["count_defects"])
    return (
        f"`results/{scene}/verification.md`: {sum(c.values())} findings: {parts}"
        + (f" (and {evidence} rows of evidence of other findings)" if evidence else "")
        + f"; {defects} defects (a row against a closed form, exact solution or second method "
        "that is not reproduced); written by `wrinkle docs` from the report."
    )
