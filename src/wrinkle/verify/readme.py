"""The README's verification counts, generated from a report (never typed).

The block of scene ``S`` sits between ``<!-- verification-counts:S -->`` and
``<!-- /verification-counts:S -->``; ``wrinkle readme-counts`` rewrites it from
``results/S/verification.nc`` and ``--check`` fails when it is stale.
"""

from __future__ import annotations

from wrinkle.verify.report import STATUSES


def _marks(scene):
    return f"<!-- verification-counts:{scene} -->", f"<!-- /verification-counts:{scene} -->"


def count_block(ds, scene):
    """Markdown of a report dataset's counts: rows per status and the defects."""
    n = ds.sizes["row"]
    c = {s: int(ds.attrs[f"count_{s.replace(' ', '_')}"]) for s in STATUSES}
    parts = ", ".join(f"{c[s]} {s}" for s in STATUSES)
    defects = int(ds.attrs["count_defects"])
    return (
        f"`results/{scene}/verification.md`: {n} rows: {parts}; {defects} defects (a row "
        "against a closed form, exact solution or second method that is not reproduced); "
        "written by `wrinkle readme-counts` from the report."
    )


def replace_block(text, scene, block):
    """``text`` with the marked block of ``scene`` replaced by ``block``; ValueError if the
    markers are missing."""
    start, end = _marks(scene)
    i, j = text.find(start), text.find(end)
    if i < 0 or j < i:
        raise ValueError(f"no '{start}' ... '{end}' block")
    return text[: i + len(start)] + "\n" + block + "\n" + text[j:]
