"""Compare two result trees variable by variable (``python -m wrinkle.compare A B``).

For every netCDF file under both roots (same relative path): each data variable's largest
difference, relative to the variable's largest magnitude in ``A`` (``max |b - a| / max |a|``
over the finite entries, absolute where ``a`` is all zero); text variables must be equal, and
a shape change or a change of where the NaN and infinite entries are counts as a difference
of 1. Run times (units ``s`` or a name containing ``runtime``) are skipped: they are not
results. Files under one root only are listed. The output is one line per file with its
largest difference and the variables above ``--tol``; the exit status is 1 if any variable
exceeds it (a refactor that keeps behaviour passes at round-off; a change of algorithm shows
where and how far the numbers moved).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np


def _is_timing(name, var):
    return var.attrs.get("units") == "s" or "runtime" in name


def variable_difference(a, b) -> float:
    """``max |b - a| / max |a|`` of two arrays (1 for a shape, NaN-pattern or text change)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return 1.0
    if a.dtype.kind in "OSUb" or b.dtype.kind in "OSUb":
        return 0.0 if np.array_equal(a, b) else 1.0
    a, b = a.astype(float), b.astype(float)
    fa, fb = np.isfinite(a), np.isfinite(b)
    if not np.array_equal(fa, fb) or not np.array_equal(
        np.nan_to_num(a[~fa], nan=0.0), np.nan_to_num(b[~fb], nan=0.0)
    ):  # NaN and +-inf where they were, with the same signs
        return 1.0
    if not fa.any():
        return 0.0
    d = float(np.max(np.abs(b[fa] - a[fa])))
    scale = float(np.max(np.abs(a[fa])))
    return d / scale if scale > 0 else d


def compare_files(pa: Path, pb: Path) -> dict:
    """``{variable: difference}`` of two netCDF files (timings skipped)."""
    import xarray as xr

    out = {}
    with xr.open_dataset(pa) as a, xr.open_dataset(pb) as b:
        for name in sorted(set(a.variables) | set(b.variables)):
            if name not in a.variables or name not in b.variables:
                out[name] = 1.0
                continue
            if _is_timing(name, a[name]):
                continue
            out[name] = variable_difference(a[name].values, b[name].values)
    return out


def compare_trees(root_a, root_b, tol=1e-9):
    """``(rows, only_a, only_b)``: per common file ``(path, largest difference, variables
    above tol)``, largest first."""
    ra, rb = Path(root_a), Path(root_b)
    fa = {p.relative_to(ra) for p in ra.rglob("*.nc")}
    fb = {p.relative_to(rb) for p in rb.rglob("*.nc")}
    rows = []
    for rel in sorted(fa & fb):
        diffs = compare_files(ra / rel, rb / rel)
        worst = max(diffs.values(), default=0.0)
        over = {k: v for k, v in diffs.items() if v > tol}
        rows.append((str(rel), worst, over))
    rows.sort(key=lambda r: -r[1])
    return rows, sorted(map(str, fa - fb)), sorted(map(str, fb - fa))


def _number(text):
    try:
        return float(str(text))
    except ValueError:
        return math.nan


def compare_reports(path_a, path_b) -> list[str]:
    """The rows of two verification reports (``verification.nc``) that differ: a status that
    changed, a value that moved beyond the larger of the two error bars (a value without an
    error bar: any change of its printed text), a row in one report only. One line each."""
    import xarray as xr

    from wrinkle.verify.report import rows_of

    with xr.open_dataset(path_a) as da, xr.open_dataset(path_b) as db:
        ra = {r["id"]: r for r in rows_of(da.load())}
        rb = {r["id"]: r for r in rows_of(db.load())}
    out = []
    for rid, a in ra.items():
        b = rb.get(rid)
        if b is None:
            out.append(f"only in {path_a}: row {rid}")
            continue
        if a["status"] != b["status"]:
            out.append(f"status  {rid}: {a['status']} -> {b['status']}")
        va, vb = _number(a["ours"]), _number(b["ours"])
        bar = max(a["error_bar"], b["error_bar"])
        if math.isfinite(va) and math.isfinite(vb) and math.isfinite(bar):
            if abs(vb - va) > bar:
                out.append(
                    f"value   {rid}: {a['ours']} -> {b['ours']} (moved {abs(vb - va):.3g}, "
                    f"error bar {bar:.3g})"
                )
        elif a["ours"] != b["ours"]:
            out.append(f"value   {rid}: {a['ours']} -> {b['ours']} (no error bar)")
    out += [f"only in {path_b}: row {rid}" for rid in rb if rid not in ra]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m wrinkle.compare", description=__doc__)
    ap.add_argument("a", help="the reference result tree (e.g. results/paper before a change)")
    ap.add_argument("b", help="the tree to compare with it")
    ap.add_argument("--tol", type=float, default=1e-9, help="relative difference allowed")
    ap.add_argument(
        "--report",
        action="store_true",
        help="compare only the two trees' verification reports, row by row (e.g. the recorded "
        "run docs/results/paper against your results/paper)",
    )
    args = ap.parse_args(argv)
    for root in (args.a, args.b):
        if not Path(root).is_dir():
            print(f"wrinkle.compare: error: {root}: not a directory", file=sys.stderr)
            return 2
    if args.report:
        paths = [Path(r) / "verification.nc" for r in (args.a, args.b)]
        for p in paths:
            if not p.is_file():
                print(f"wrinkle.compare: error: {p}: no verification report", file=sys.stderr)
                return 2
        lines = compare_reports(*paths)
        print(
            "\n".join(
                lines + [f"{len(lines)} rows differ (status, value beyond its bar, or missing)"]
            )
        )
        return 1 if lines else 0
    rows, only_a, only_b = compare_trees(args.a, args.b, args.tol)
    for rel, worst, over in rows:
        detail = ", ".join(f"{k} {v:.1e}" for k, v in sorted(over.items(), key=lambda x: -x[1]))
        print(f"{worst:9.2e}  {rel}" + (f"  [{detail}]" if detail else ""))
    for rel in only_a:
        print(f"only in {args.a}: {rel}")
    for rel in only_b:
        print(f"only in {args.b}: {rel}")
    n_over = sum(1 for r in rows if r[2])
    print(f"{len(rows)} files compared, {n_over} with a variable above {args.tol:g}")
    return 1 if n_over or only_a or only_b else 0


if __name__ == "__main__":
    sys.exit(main())
