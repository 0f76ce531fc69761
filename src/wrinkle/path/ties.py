"""Every near-tie of a scene's results as a table (``python -m wrinkle.path.ties results/paper``).

Reads the ``ties`` of every ``wrinkle path / multistability --json`` summary and of every
member of a ``wrinkle convergence --json`` summary under a directory (not the members' own
``--member`` runs, whose ties a family re-decides)
(:class:`wrinkle.path.patterns.Tie`): the run, the point with two stable children and the
point the tie decides, the relative gap of the two children's losses of stability, the
tolerance it was decided with, both fates (mode, waves, outcome) and the choice (in a family
also the member's own).
"""

from __future__ import annotations

from pathlib import Path

from wrinkle.io import load_summary
from wrinkle.path.patterns import ties_of


def _fate(f):
    return "-" if not f else f"{f.get('mode')} {f.get('waves')} {f.get('outcome')}"


def tie_rows(root) -> list[dict]:
    """One dict per tie under ``root`` (sorted by file): ``run``, ``at``, ``gap``,
    ``tolerance``, ``kept``, ``other``, ``choice``, ``choice_in_member``."""
    root = Path(root)
    out = []
    for p in sorted(root.rglob("*.json")):
        try:
            d = load_summary(p)
        except ValueError:
            continue
        if not isinstance(d, dict) or ("member" in d and "members" not in d):
            continue  # a family member's own run: its ties are listed with its family's
        runs = [(str(p.relative_to(root)), ties_of(d))]
        members = d.get("members")
        if isinstance(members, list):
            runs += [
                (f"{p.relative_to(root)}:{m.get('label')}", ties_of(m))
                for m in members
                if isinstance(m, dict)
            ]
        for name, ties in runs:
            for t in ties:
                out.append(
                    {
                        "run": name,
                        "at": f"{t.origin}->{t.decides}",
                        "gap": t.gap,
                        "tolerance": t.tolerance,
                        "kept": _fate(t.kept),
                        "other": _fate(t.other),
                        "choice": t.choice,
                        "choice_in_member": t.choice_in_member or "",
                    }
                )
    return out


def markdown_table(rows) -> str:
    def num(x):
        return "-" if x is None else f"{x:.2e}"

    lines = [
        "| run | at | gap | tolerance | kept | other | choice | member's |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['run']} | {r['at']} | {num(r['gap'])} | {num(r['tolerance'])} | {r['kept']} | "
        f"{r['other']} | {r['choice']} | {r['choice_in_member']} |"
        for r in rows
    ]
    return "\n".join(lines)


if __name__ == "__main__":  # python -m wrinkle.path.ties results/paper
    import sys

    print(markdown_table(tie_rows(sys.argv[1] if len(sys.argv) > 1 else "results/paper")))
