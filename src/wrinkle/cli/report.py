"""Verbs that turn stored results into figures, phase tables, the study summary, the
verification report and the docs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wrinkle.cli.core import (
    CONFIG,
    MESH,
    NU,
    OUT,
    OUT_MD,
    OUT_NC,
    PAPER_VALUES,
    STEM,
    _save,
    build_parser,
    verb,
)
from wrinkle.figures import FIGURES
from wrinkle.options import option


@verb(
    "plot",
    "draw a figure (PDF + PNG) from netCDF inputs",
    option("figure", choices=FIGURES),  # wrinkle.figures.FIGURES
    option("--modes", help="fig7: exploration whose eigenmodes form panel (c)"),
    option("inputs", nargs="+"),
    option("--fe", nargs="*", default=[], help="FE point files (Figs 3, 4)"),
    option(
        "--states",
        nargs="*",
        default=[],
        help="fig9: the search states' p-family studies (wrinkle search-states --out)",
    ),
    option(
        "--ties",
        nargs="*",
        default=[],
        help="fig9: the widths' p families with the ties' states (wrinkle convergence --out)",
    ),
    STEM.but(help="output path without extension"),
)
def cmd_plot(args):
    from wrinkle.figures import draw

    out = draw(args.figure, args.inputs, args.stem, args.fe, args.modes, args.states, args.ties)
    return {"figures": [str(p) for p in out]}


def _mu_rg(item):
    """``MU:RG`` of ``--analytic`` as ``(mu_f/mu_s, r_g)``; one line where it is not."""
    try:
        m, r = (float(x) for x in item.split(":"))
    except ValueError:
        raise SystemExit(
            f"wrinkle phase: error: --analytic {item!r}: expected MU_RATIO:GROWTH_RATIO"
        ) from None
    return m, r


@verb(
    "phase",
    "phase intervals from explorations -> netCDF",
    option("inputs", nargs="+", help="JSON summaries of `wrinkle path`"),
    option("--analytic", nargs="*", default=[], help="MU:RG points above the Biot threshold"),
    option(
        "--kink-mu-ratios",
        "mu_ratio",
        nargs="*",
        default=[],
        help="store their Biot thresholds",
    ),
    NU,
    OUT,
    CONFIG,
)
def cmd_phase(args):
    from wrinkle.phase import phase_dataset

    analytic = [_mu_rg(item) for item in args.analytic]
    try:
        ds = phase_dataset(args.inputs, analytic, nu=args.nu, kink_mu_ratios=args.kink_mu_ratios)
    except ValueError as exc:
        raise SystemExit(f"wrinkle phase: error: {exc}") from None
    _save(ds, args, runtime_s=float(np.nansum(ds.runtime.values)))
    return {
        "cases": int(ds.sizes["case"]),
        "phases": sorted({str(p) for p in ds.phase.values.ravel() if p}),
        "out": args.out,
    }


@verb(
    "summary",
    "study summary: error vs run time per stage, cost per figure",
    option("--critical"),
    option("--c1"),
    option("--fe"),
    option("--path"),
    option("--fe-level", "mesh_level", default=3),
    MESH.but(help="16-node mesh level of the explorations (none: another discretisation)"),
    option(
        "--phases",
        nargs="*",
        default=[],
        help="phase datasets (wrinkle phase) whose explorations carry bars: their worst bar "
        "against run time",
    ),
    option(
        "--bloch",
        nargs="*",
        default=[],
        help="Bloch points (wrinkle bloch): the converged B2 of the path's accuracy point",
    ),
    option("--benchmarks", required=True, help="the scene's benchmarks directory"),
    option("--scene", default="?"),
    OUT_MD,
    STEM,
)
def cmd_summary(args):
    from wrinkle import summary
    from wrinkle.io import open_dataset

    studies = [open_dataset(f) if f else None for f in (args.critical, args.c1, args.fe, args.path)]
    phases = [open_dataset(f) for f in args.phases]
    stages = summary.stage_rows(
        *studies, fe_level=args.fe_level, mesh=args.mesh, bloch=args.bloch, phases=phases
    )
    bench = summary.benchmark_table(args.benchmarks)
    total = summary.write(stages, bench, args.out_md, args.scene)
    figs = summary.plot(stages, args.stem)
    return {
        "stages": len(stages),
        "jobs": len(bench),
        "total_cpu_s": total,
        "figures": [str(f) for f in figs],
    }


@verb(
    "verify",
    "verification report (markdown + netCDF)",
    PAPER_VALUES,
    option("--inputs", nargs="+", required=True, help="netCDF results, key=path"),
    OUT_MD,
    OUT_NC,
    CONFIG,
)
def cmd_verify(args):
    from wrinkle import verify

    cfg = json.loads(args.config) if args.config else {}
    rows = verify.build(args.paper_values, args.inputs, cfg)
    c = verify.write(rows, args.out_md, args.out_nc, cfg)
    defects = [f"{r.id}: {r.quantity}" for r in rows if r.defect]
    return {"rows": len(rows), "counts": c, "defects": defects, "out": args.out_md}


@verb(
    "verification-html",
    "the verification report as HTML (the reviewer's entry in snakemake --report): the whole "
    "report, and one page of rows per paper figure and study",
    option("--report", required=True, help="results/<scene>/verification.nc"),
    option("--out", help="output HTML file: the whole report"),
    option(
        "--figures-dir",
        help="output directory: one page per paper figure and study with its rows",
    ),
)
def cmd_verification_html(args):

    from wrinkle import io
    from wrinkle.verify.html import figure_pages, page

    if not (args.out or args.figures_dir):
        raise SystemExit("wrinkle verification-html: error: give --out, --figures-dir or both")
    ds = io.open_dataset(args.report)
    scene = json.loads(ds.attrs.get("config", "{}")).get("scene", "?")
    written = []
    if args.out:
        io.write_text(page(ds, scene), args.out)
        written.append(args.out)
    if args.figures_dir:
        for name, text in figure_pages(ds, scene).items():
            target = Path(args.figures_dir) / name
            io.write_text(text, target)
            written.append(str(target))
    return {"out": written, "rows": int(ds.sizes["row"])}


@verb(
    "docs",
    "regenerate every generated block of the README and docs/ from the stored outputs "
    "(wrinkle.docgen), or --check that none is stale",
    option("--check", action="store_true", help="exit 1 if a block differs, writing nothing"),
    option(
        "--record",
        metavar="SCENE",
        help="first copy the finished run results/SCENE to the recorded run docs/results/SCENE",
    ),
    option(
        "--record-study",
        metavar="NAME",
        help="first copy an on-demand study's outputs (discretisation) from results/paper to "
        "docs/results/studies/NAME",
    ),
)
def cmd_docs(args):
    from wrinkle import docgen

    if (args.record or args.record_study) and args.check:
        raise ValueError("--record / --record-study write; they cannot go with --check")
    if args.record:
        docgen.record(args.record)
    if args.record_study:
        docgen.record_study(args.record_study)
    stale, missing = docgen.run(write=not args.check, parser=build_parser())
    if missing:
        raise ValueError("cannot generate: " + "; ".join(missing))
    if args.check and stale:
        raise ValueError("generated blocks are stale in " + ", ".join(stale) + ": run wrinkle docs")
    return {"stale" if args.check else "rewritten": stale}
