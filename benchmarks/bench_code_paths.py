"""One exploration under several MKL code paths and with SuperLU (run on demand; figures go
into the README): does the observable path, its bifurcation points and their verdicts depend on
the CPU's kernels?

    python benchmarks/bench_code_paths.py                 # mu_f/mu_s = 10, level 3 (~4 min)
    python benchmarks/bench_code_paths.py --mu-ratio 50 --mesh 2

Each setting runs ``wrinkle path`` in a fresh process (``MKL_CBWR`` and ``WRINKLE_SOLVER`` are
read when MKL and the solver load). Reported: per setting the run time and the points found;
across settings, whether the labels, modes, wave numbers and stability verdicts are identical,
and the largest relative difference of the points' ``g_f`` from MKL's default.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SETTINGS = {
    "default": {},
    "MKL_CBWR=SSE4_2": {"MKL_CBWR": "SSE4_2"},
    "MKL_CBWR=AVX2": {"MKL_CBWR": "AVX2"},
    "MKL_CBWR=AVX512": {"MKL_CBWR": "AVX512"},
    "superlu": {"WRINKLE_SOLVER": "superlu"},
}


def _has_avx512():
    try:
        return "avx512f" in Path("/proc/cpuinfo").read_text()
    except OSError:
        return False


def run(setting, args, tmp):
    env = {k: v for k, v in os.environ.items() if k not in ("MKL_CBWR", "WRINKLE_SOLVER")}
    env.update(SETTINGS[setting])
    env.setdefault("NUMBA_NUM_THREADS", "1")
    env.setdefault("MKL_NUM_THREADS", "1")
    out = Path(tmp) / f"{setting.replace('=', '_')}.nc"
    cmd = [
        sys.executable,
        "-m",
        "wrinkle.cli",
        "path",
        "--mu-ratio",
        str(args.mu_ratio),
        "--growth-ratio",
        str(args.growth_ratio),
        "--width-over-lcrw",
        "4",
        "--nu",
        "0.49",
        "--mesh",
        str(args.mesh),
        "--max-steps",
        "150",
        "--max-depth",
        "6",
        "--out",
        str(out),
        "--json",
    ]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if res.returncode != 0:
        return {"error": res.stderr.strip().splitlines()[-1:]}
    text = res.stdout
    return json.loads(text[text.index("{") :])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mu-ratio", type=float, default=10.0)
    ap.add_argument("--growth-ratio", type=float, default=1.0)
    ap.add_argument("--mesh", type=int, default=3)
    ap.add_argument("--settings", nargs="+", choices=list(SETTINGS), default=list(SETTINGS))
    args = ap.parse_args()
    names = [s for s in args.settings if s != "MKL_CBWR=AVX512" or _has_avx512()]
    if "default" not in names:
        names.insert(0, "default")
    with tempfile.TemporaryDirectory() as tmp:
        out = {s: run(s, args, tmp) for s in names}
    ref = out["default"]

    def key(p):
        return (p["label"], p["mode"], p["waves"], p["stable_branch"])

    print(f"mu_f/mu_s = {args.mu_ratio:g}, g_s/g_f = {args.growth_ratio:g}, level {args.mesh}")
    print("| setting | run time [s] | points | same labels/modes/waves/verdicts | max rel. dg_f |")
    print("|---|---|---|---|---|")
    for s in names:
        r = out[s]
        if "error" in r:
            print(f"| {s} | - | - | FAILED: {r['error']} | - |")
            continue
        pts, pts0 = r["bifurcation_points"], ref["bifurcation_points"]
        same = [key(p) for p in pts] == [key(p) for p in pts0]
        dg = (
            max(abs(p["g_f"] / q["g_f"] - 1) for p, q in zip(pts, pts0, strict=True))
            if same
            else float("nan")
        )
        print(f"| {s} | {r['runtime_s']:.1f} | {len(pts)} | {'yes' if same else 'NO'} | {dg:.1e} |")
    print("\npoints (label, mode, g_f under MKL's default; relative difference per setting):")
    for k, q in enumerate(ref["bifurcation_points"]):
        diffs = []
        for s in names[1:]:
            pts = out[s].get("bifurcation_points", [])
            if k < len(pts) and key(pts[k]) == key(q):
                diffs.append(f"{s} {pts[k]['g_f'] / q['g_f'] - 1:+.1e}")
        print(f"  {q['label']} {q['mode']} {q['g_f']:.10f}: " + ", ".join(diffs))


if __name__ == "__main__":
    main()
