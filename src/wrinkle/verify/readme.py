"""The verification counts of a scene, generated from its report (never typed): the
``verification-counts:S`` block of the README and docs (:mod:`wrinkle.docgen`)."""

from __future__ import annotations

from wrinkle.verify.report import STATUSES


def count_block(ds, scene):
    """Markdown of a report dataset's counts: rows per status and the defects."""
    n = ds.sizes["row"]
    c = {s: int(ds.attrs[f"count_{s.replace(' ', '_')}"]) for s in STATUSES}
    parts = ", ".join(f"{c[s]} {s}" for s in STATUSES)
    defects = int(ds.attrs["count_defects"])
    return (
        f"`results/{scene}/verification.md`: {n} rows: {parts}; {defects} defects (a row "
        "against a closed form, exact solution or second method that is not reproduced); "
        "written by `wrinkle docs` from the report."
    )
