"""The generated blocks of the README and ``docs/`` (``wrinkle docs --write`` / ``--check``):
every measured number of the documentation comes from a stored output, never typed.

A block is the text between the marker lines ``<!-- KEY -->`` and ``<!-- /KEY -->``, ``KEY``
a generator's name with its arguments after colons:

- ``layout``: the package map (:func:`wrinkle.layout.package_map`);
- ``cli``: the command-line reference, from the verb declarations of :mod:`wrinkle.cli`;
- ``verification-counts:SCENE``: the report's rows per status and its defects;
- ``glance:SCENE``: results at a glance, one row per paper figure or table and per study
  beyond the paper (:data:`wrinkle.verify.figures.FIGURES`): the status counts of its report
  rows, the finding of its worst row, and links to its figure and its rows in the recorded
  run;
- ``report-rows:SCENE:GLOB``: the report rows whose id matches ``GLOB`` (fnmatch), with
  quantity, reference, ours, error bar and status;
- ``run-cost:SCENE``: the scene's run record (:mod:`wrinkle.runrecord`): commit, CPU, cores,
  wall time, jobs, job seconds per group;
- ``benchmarks``: the stored benchmark outputs ``benchmarks/results/*.json``;
- ``discretisation``: the recorded discretisation study (``wrinkle docs --record-study
  discretisation``, :data:`STUDIES`): the candidates' error against run time and the choice.

A scene's outputs are read from the recorded run ``docs/results/SCENE/`` where one is
committed, else from ``results/SCENE/`` (the quick scene, built by CI before the check).
"""

from __future__ import annotations

import fnmatch
import json
import math
import re
from pathlib import Path

from wrinkle.verify.figures import FIGURES, by_figure, worst_row
from wrinkle.verify.report import rows_of

ROOT = Path(__file__).resolve().parents[2]
BLOCK = re.compile(
    r"<!-- (?P<key>[a-z][a-z0-9-]*(?::[^\s>]+)*) -->\n(?P<body>.*?)<!-- /(?P=key) -->", re.S
)
RECORDED = "docs/results"


class DocsError(ValueError):
    """A block that cannot be generated (its source is missing) or is stale."""


def scene_dir(scene: str, root: Path = ROOT) -> Path:
    """Where a scene's outputs are read: the recorded run if committed, else ``results/``."""
    recorded = root / RECORDED / scene
    return recorded if recorded.is_dir() else root / "results" / scene


def _report(scene, root):
    import xarray as xr

    path = scene_dir(scene, root) / "verification.nc"
    if not path.is_file():
        raise DocsError(f"{path.relative_to(root)} is missing: run the {scene} scene first")
    with xr.open_dataset(path) as ds:
        return ds.load()


def _cell(x) -> str:
    if isinstance(x, float):
        return "" if math.isnan(x) else f"{x:.3g}"
    return str(x).replace("|", "/").replace("\n", " ")


# --- generators ------------------------------------------------------------------------


def gen_layout(root: Path) -> str:
    from wrinkle.layout import package_map

    return package_map()


def gen_cli(root: Path, parser=None) -> str:
    """Every verb of ``parser`` (:func:`wrinkle.cli.build_parser`, passed in by the ``docs``
    verb) with its help and options (flags, help with range, default)."""
    import argparse

    if parser is None:
        raise DocsError("the cli block needs the command line's parser: run wrinkle docs")
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    lines = [
        "Generated from the verb declarations of `wrinkle/cli/` (`wrinkle VERB --help` prints "
        "the same). Every verb takes `--json` (JSON on stdout), `-q` / `-v` before the verb.",
        "",
    ]
    for name, sp in sub.choices.items():
        lines += [f"### `wrinkle {name}`", "", sp.description or "", ""]
        opts = [a for a in sp._actions if a.option_strings and a.dest not in ("help", "json")]
        if not opts:
            continue
        lines += ["| option | meaning | default |", "|---|---|---|"]
        for a in opts:
            flags = ", ".join(f"`{s}`" for s in a.option_strings)
            if a.required:
                default = "required"
            elif a.default is None or a.default is False or a.default is argparse.SUPPRESS:
                default = ""
            else:
                d = a.default.tolist() if hasattr(a.default, "tolist") else a.default
                default = f"`{d}`"
            lines.append(f"| {flags} | {_cell(a.help or '')} | {default} |")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def gen_verification_counts(root: Path, scene: str) -> str:
    from wrinkle.verify.readme import count_block

    return count_block(_report(scene, root), scene) + "\n"


def _slug(heading: str) -> str:
    """A Markdown heading's anchor (GitHub's rule: lower case, spaces to hyphens, other
    punctuation dropped)."""
    return re.sub(r"[^a-z0-9 _-]", "", heading.strip().lower()).replace(" ", "-")


def _finding_anchors(path: Path) -> list[tuple[str, str]]:
    """``(heading, anchor)`` of every section of the findings page (none without the page)."""
    if not path.is_file():
        return []
    return [(h, _slug(h)) for h in re.findall(r"^## (.+)$", path.read_text(), re.M)]


def anchors_beyond(anchors) -> str | None:
    """The findings' section on the studies beyond the paper, where a line has no figure's."""
    return next((a for h, a in anchors if h.lower().startswith("beyond")), None)


def gen_glance(root: Path, scene: str, doc_dir: Path | None = None) -> str:
    """The results at a glance of a scene (links relative to ``doc_dir``, default the root)."""
    import os

    from wrinkle.verify.report import STATUSES

    rows = rows_of(_report(scene, root))
    d = scene_dir(scene, root)
    rel = Path(os.path.relpath(d, doc_dir or root))
    findings = Path(os.path.relpath(root / "docs" / "findings.md", doc_dir or root))
    anchors = _finding_anchors(root / "docs" / "findings.md")
    lines = [
        "| | what | rows | " + " | ".join(STATUSES) + " | worst row | why |",
        "|---|---|---|" + "---|" * len(STATUSES) + "---|---|",
    ]
    grouped = by_figure(rows)
    for fig in FIGURES:
        mine = grouped[fig.key]
        png = d / "figures" / f"{fig.figure}.png" if fig.figure else None
        name = f"[{fig.key}]({rel}/figures/{fig.figure}.png)" if png and png.is_file() else fig.key
        counts = [sum(r["status"] == s for r in mine) for s in STATUSES]
        worst = worst_row(mine)
        note = f"`{worst['id']}`: {_cell(worst['quantity'])} ({worst['status']})" if worst else ""
        anchor = next((a for k, a in anchors if k.startswith(fig.key)), anchors_beyond(anchors))
        why = f"[findings]({findings}#{anchor})" if anchor else ""
        lines.append(
            f"| {name} | {fig.title} | {len(mine)} | "
            + " | ".join(str(c) for c in counts)
            + f" | {note} | {why} |"
        )
    rest = grouped[None]
    counts = [sum(r["status"] == s for r in rest) for s in STATUSES]
    lines.append(
        f"| other | accuracy studies, limits | {len(rest)} | "
        + " | ".join(str(c) for c in counts)
        + " | |"
    )
    lines.append(
        f"| **all** | [`verification.md`]({rel}/verification.md) | {len(rows)} | "
        + " | ".join(str(sum(r["status"] == s for r in rows)) for s in STATUSES)
        + " | |"
    )
    return "\n".join(lines) + "\n"


def gen_report_rows(root: Path, scene: str, pattern: str) -> str:
    rows = [r for r in rows_of(_report(scene, root)) if fnmatch.fnmatchcase(r["id"], pattern)]
    if not rows:  # rows of an on-demand study (config/scenes/paper-on-demand.yaml)
        return f"No row of the recorded `{scene}` report matches `{pattern}`.\n"
    lines = [
        "| # | id | quantity | reference | ours | error bar | status |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        cells = (
            r["row"],
            f"`{r['id']}`",
            r["quantity"],
            r["reference"],
            r["ours"],
            r["error_bar"],
            r["status"],
        )
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


def _report_commit(path):
    """The commit that wrote a report dataset (its ``git_commit`` attribute; None if none)."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        return ds.attrs.get("git_commit")


def gen_run_cost(root: Path, scene: str, top: str | None = None) -> str:
    """The run record's headline and its job groups by job time (the ``top`` largest, the
    rest summed, where ``top`` is given)."""
    path = scene_dir(scene, root) / "run.json"
    if not path.is_file():
        raise DocsError(f"{path.relative_to(root)} is missing: it is written at the end of a run")
    rec = json.loads(path.read_text())
    head = (
        f"Scene `{rec['scene']}` at commit `{rec['git_commit'][:12]}`: {rec['jobs_run']} jobs, "
        f"{rec['wall_s'] / 60:.1f} min wall on {rec['cores']} cores ({rec['cpu_model']}), "
        f"{rec['job_s_in_scene'] / 60:.1f} min of job time; `{rec.get('command') or 'snakemake'}`."
    )
    report = scene_dir(scene, root) / "verification.nc"
    by = _report_commit(report) if report.is_file() else None
    if by and by != rec["git_commit"]:
        head += (
            f" Its report was built again from this run's outputs at commit `{by[:12]}` "
            "(`snakemake --forcerun verify`: the same computed results, the later rules of "
            "`wrinkle.verify`, CHANGELOG.md)."
        )
    lines = [head, "", "| jobs | count | job time [s] |", "|---|---|---|"]
    groups = sorted(rec["groups"].items(), key=lambda kv: -kv[1]["job_s"])
    shown = groups if top is None else groups[: int(top)]
    for g, v in shown:
        lines.append(f"| `{g}` | {v['jobs']} | {v['job_s']:.0f} |")
    rest = groups[len(shown) :]
    if rest:
        jobs, secs = sum(v["jobs"] for _, v in rest), sum(v["job_s"] for _, v in rest)
        lines.append(f"| {len(rest)} other groups | {jobs} | {secs:.0f} |")
    return "\n".join(lines) + "\n"


def gen_benchmarks(root: Path) -> str:
    """The stored benchmark figures (``benchmarks/results/*.json``, written by a benchmark run
    with ``--store``): each measure against its target, with the machine and the command."""
    files = sorted((root / "benchmarks" / "results").glob("*.json"))
    if not files:
        return "No benchmark figures are stored yet (run a benchmark with `--store`).\n"
    lines = [
        "| benchmark | measure | measured | target | met | machine |",
        "|---|---|---|---|---|---|",
    ]
    for f in files:
        rec = json.loads(f.read_text())
        machine = f"{rec['cpu_model']}, {rec['cores']} cores, commit `{rec['git_commit'][:12]}`"
        for m in rec["measures"]:
            value = "" if m["value"] is None else f"{m['value']:.3g} {m['unit']}".strip()
            met = {True: "yes", False: "**no**", None: ""}[m["met"]]
            target = f"{m['target']} {m['unit']}".strip() if m["target"] else ""
            cells = (f"`{rec['command']}`", m["what"], value, target, met, machine)
            lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


CLUSTER_RECORD = "docs/results/cluster/sacct.txt"


def _cluster_costs(root):
    from wrinkle import cluster

    path = root / CLUSTER_RECORD
    if not path.is_file():
        raise DocsError(f"{CLUSTER_RECORD} is missing: WRINKLE_SLURM_RECORD of tests/cluster")
    return cluster.parse_sacct(path.read_text())


def gen_cluster_resources(root: Path) -> str:
    """Per rule, what its jobs cost on the one-node SLURM cluster (the recorded accounting,
    ``docs/results/cluster/sacct.txt``) against what they asked for, and the check of the
    workflow profile's resources against it."""
    from wrinkle import cluster

    costs = _cluster_costs(root)
    failed = {r: c.failed for r, c in costs.items() if c.failed}
    bad = cluster.check(costs) + cluster.check(costs, cluster.profile_resources(root))
    verdict = (
        "every rule's resources cover its measured cost with the margins"
        if not bad
        else "below the margins: " + "; ".join(bad)
    )
    text = (
        f"{sum(c.jobs for c in costs.values())} completed jobs of {len(costs)} rules "
        f"(margins: memory x{cluster.MEM_MARGIN}, time x{cluster.TIME_MARGIN}): {verdict}. "
        + (
            "Jobs that did not complete (the faults): "
            + ", ".join(f"`{r}` {', '.join(sorted(set(f)))}" for r, f in failed.items())
            + ".\n\n"
            if failed
            else "\n\n"
        )
    )
    return text + cluster.table(costs)


def gen_dense_cost(root: Path) -> str:
    """What the dense scene's grid (``config/scenes/dense.yaml``) adds to the paper scene: its
    new explorations at the recorded paper run's mean cost per exploration."""
    import yaml

    dense = yaml.safe_load((root / "config/scenes/dense.yaml").read_text())["path"]["grid"]
    paper = yaml.safe_load((root / "config/config.yaml").read_text())["path"]
    have = {
        (float(m), float(paper["uniform"]["growth_ratio"])) for m in paper["uniform"]["mu_ratios"]
    }
    have |= {
        (float(d["mu_ratio"]), float(r)) for d in paper["differential"] for r in d["growth_ratios"]
    }
    grid = [(float(m), float(r)) for m in dense["mu_ratios"] for r in dense["growth_ratios"]]
    new = [p for p in grid if p not in have]
    rec = json.loads((scene_dir("paper", root) / "run.json").read_text())
    path = rec["groups"]["path"]
    mean = path["job_s"] / path["jobs"]
    line = (
        f"The grid has {len(grid)} points ({len(dense['mu_ratios'])} stiffness ratios x "
        f"{len(dense['growth_ratios'])} growth ratios); {len(grid) - len(new)} of them are "
        f"explorations of the paper scene already. The other {len(new)} cost "
        f"{len(new) * mean / 3600:.2f} core-hours at the recorded paper run's mean of "
        f"{mean:.0f} s per exploration ({path['jobs']} `path` jobs, one core each)"
    )
    cost = _cluster_costs(root).get("path") if (root / CLUSTER_RECORD).is_file() else None
    if cost and cost.jobs:
        at = cost.total_s / cost.jobs
        line += (
            f"; at the mean of the {cost.jobs} grid points run on the one-node cluster "
            f"({at:.0f} s, at most {cost.longest_s:.0f} s and {cost.peak_rss_mb:.0f} MB each) "
            f"{len(new) * at / 3600:.2f} core-hours"
        )
    return line + ".\n"


#: the on-demand studies a recorded study keeps (``docs/results/studies/NAME/``), read from
#: the paper scene's outputs: name -> files under ``results/paper/``
STUDIES = {
    "discretisation": (
        "accuracy/discretisation.json",
        "accuracy/discretisation.nc",
        "accuracy/discretisation.png",
    ),
}
STUDY_SCENE = "paper"
#: the discretisation of the scene's explorations (16-node, level 3): the comparison column
SCENE_EXPLORATIONS = "3p3"


def study_dir(name: str, root: Path = ROOT) -> Path:
    return root / RECORDED / "studies" / name


def gen_discretisation(root: Path) -> str:
    """The recorded discretisation study (:mod:`wrinkle.path.discretisation`): per candidate
    its family, degree, mesh, largest dofs and run time over the points and its worst
    ``|error| + reference bar``; the choice; per point and quantity the reference and the
    errors of the chosen candidate and of the scene's explorations' discretisation
    (:data:`SCENE_EXPLORATIONS`)."""
    import numpy as np
    import xarray as xr

    d = study_dir("discretisation", root)
    if not (d / "discretisation.json").is_file():
        raise DocsError("no recorded discretisation study (wrinkle docs --record-study)")
    pick = json.loads((d / "discretisation.json").read_text())
    with xr.open_dataset(d / "discretisation.nc") as ds:
        ds = ds.load()
    chosen = pick["chosen"]
    cands = [str(c) for c in ds.candidate.values]
    lines = [
        f"Target: relative error plus the reference's bar at most {pick['target']:g} at every "
        f"quantity of every point; reference family `{ds.attrs.get('reference', '')}`. Chosen: "
        + (f"**`{chosen}`**." if chosen else "none (" + _undecidable(pick) + ")."),
        "",
        "| candidate | family | p | elements per wavelength | film rows | dofs (largest) "
        "| run time (largest) [s] | worst error + bar |",
        "|---|---|---|---|---|---|---|---|",
    ]
    per = pick["per_candidate"]
    for c in sorted(per, key=lambda c: per[c]["cost_s"]):
        j = cands.index(c)
        w = per[c]["worst"]
        cells = (
            f"**`{c}`**" if c == chosen else f"`{c}`",
            str(ds.family.values[j]),
            f"{int(ds.degree.values[j])}",
            f"{int(ds.per_wave.values[j])}",
            f"{int(ds.film_rows.values[j])}",
            f"{int(np.nanmax(ds.dofs.values[:, j])):,}",
            f"{per[c]['cost_s']:.0f}",
            "misses a quantity" if not math.isfinite(w) else f"{w:.1e}",
        )
        lines.append("| " + " | ".join(cells) + " |")
    cols = [c for c in (chosen, SCENE_EXPLORATIONS) if c and c in cands]
    lines += [
        "",
        "| point | quantity | reference `g_f` | bar (rel.) | "
        + " | ".join(f"`{c}` error" for c in cols)
        + " |",
        "|---|---|---|---|" + "---|" * len(cols),
    ]
    for i, pt in enumerate(ds.point.values):
        for k, q in enumerate(ds.quantity.values):
            ref = float(ds.reference_g_f.values[i, k])
            if not math.isfinite(ref):
                continue
            errs = []
            for c in cols:
                e = float(ds.rel_error.values[i, cands.index(c), k])
                errs.append(f"{e:+.1e}" if math.isfinite(e) else "another mode / absent")
            cells = (str(pt), str(q), f"{ref:.6f}", f"{ds.reference_error_bar.values[i, k]:.1e}")
            lines.append("| " + " | ".join(cells + tuple(errs)) + " |")
    if pick.get("bar_check"):
        lines += ["", *_bar_check(pick["bar_check"])]
    return "\n".join(lines) + "\n"


def _bar_check(bc):
    """The per-point bars' check (:func:`wrinkle.path.discretisation.bar_check`) as lines."""

    def e(x):
        return "" if x is None else f"{x:+.1e}"

    def b(x):
        return "" if x is None else f"{x:.1e}"

    def yes(x):
        return {True: "yes", False: "**no**", None: ""}[x]

    c, f = bc["cheap_covers"], bc["family_covers"]
    out = [
        f"Per-point bars of `{bc['middle']}` from its family `{bc['family']}` against the "
        f"reference: the cheap bar (one degree down on the same mesh) covers {c[0]} of {c[1]} "
        f"quantities (worst error over bar {bc['worst_cheap_ratio']:.2f}), the family's own "
        f"extrapolation {f[0]} of {f[1]}.",
        "",
        "| point | quantity | error | cheap bar | covers | family's value: error | its bar "
        "| covers |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in bc["rows"]:
        cells = (
            r["point"],
            r["quantity"],
            e(r["mid_error"]),
            b(r["cheap_bar"]),
            yes(r["cheap_covers"]),
            e(r["family_error"]),
            b(r["family_bar"]),
            yes(r["family_covers"]),
        )
        out.append("| " + " | ".join(cells) + " |")
    return out


def _undecidable(pick):
    return "; ".join(f"{p} {q}" for p, q in pick["undecidable"]) or "no candidate within it"


def record_study(name: str, root: Path = ROOT) -> Path:
    """Copy an on-demand study's outputs (:data:`STUDIES`) from ``results/paper/`` to the
    recorded study ``docs/results/studies/NAME/`` (replacing it whole)."""
    import shutil

    if name not in STUDIES:
        raise DocsError(f"--record-study: {name!r} is not one of {', '.join(STUDIES)}")
    src, dst = root / "results" / STUDY_SCENE, study_dir(name, root)
    missing = [f for f in STUDIES[name] if not (src / f).is_file()]
    if missing:
        raise DocsError(
            f"results/{STUDY_SCENE} has no finished {name} study: {', '.join(missing)} missing "
            f"(snakemake -c2 {name})"
        )

    def fill(tmp):
        for f in STUDIES[name]:
            shutil.copy2(src / f, tmp / Path(f).name)

    _replace_whole(dst, fill)
    return dst


def _replace_whole(dst: Path, fill):
    """Replace the directory ``dst`` whole by what ``fill(tmp)`` writes into a fresh sibling
    ``tmp``, renamed into place once complete: no half-written record."""
    import shutil

    tmp = dst.with_name(f".{dst.name}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    fill(tmp)
    shutil.rmtree(dst, ignore_errors=True)
    tmp.rename(dst)


GENERATORS = {
    "cluster-resources": gen_cluster_resources,
    "dense-cost": gen_dense_cost,
    "layout": gen_layout,
    "cli": gen_cli,
    "verification-counts": gen_verification_counts,
    "glance": gen_glance,
    "report-rows": gen_report_rows,
    "run-cost": gen_run_cost,
    "benchmarks": gen_benchmarks,
    "discretisation": gen_discretisation,
}


#: what a recorded run keeps of ``results/SCENE/`` (figures at screen resolution: PNG only)
RECORD_FILES = ("verification.md", "verification.nc", "table2.md", "summary.md", "run.json")


def record(scene: str, root: Path = ROOT) -> Path:
    """Copy a finished run's figures (PNG), report, Table 2, summary and run record from
    ``results/SCENE/`` to the recorded run ``docs/results/SCENE/`` (replacing it whole), with
    a page naming the run (a generated block). Returns the recorded directory."""
    import shutil

    if not re.fullmatch(r"[A-Za-z0-9_-]+", scene):
        raise DocsError(f"--record: {scene!r} is not a scene name")
    src, dst = root / "results" / scene, root / RECORDED / scene
    missing = [f for f in RECORD_FILES if not (src / f).is_file()]
    if missing:
        raise DocsError(f"results/{scene} is not a finished run: {', '.join(missing)} missing")

    def fill(tmp):
        (tmp / "figures").mkdir()
        for f in RECORD_FILES:
            shutil.copy2(src / f, tmp / f)
        for png in sorted((src / "figures").glob("*.png")):
            shutil.copy2(png, tmp / "figures" / png.name)
        (tmp / "README.md").write_text(
            f"# Recorded run of the {scene} scene\n\n"
            f"A finished run from a fresh clone, committed so that its figures and report can "
            f"be\nread without running it (`wrinkle docs --record {scene}` refreshes it). "
            f"Compare your\nown run with it: `python -m wrinkle.compare --report "
            f"{RECORDED}/{scene} results/{scene}`.\n\n"
            f"[Verification report](verification.md), [Table 2](table2.md), "
            f"[error against run time](summary.md), [figures](figures/).\n\n"
            f"<!-- run-cost:{scene} -->\n<!-- /run-cost:{scene} -->\n"
        )

    _replace_whole(dst, fill)
    return dst


def documents(root: Path = ROOT) -> list[Path]:
    """The files whose blocks are generated: the README and every page under ``docs/``."""
    return [root / "README.md"] + sorted((root / "docs").rglob("*.md"))


def render(text: str, root: Path = ROOT, only=None, missing=None, doc_dir=None, parser=None) -> str:
    """``text`` with every block regenerated (``only``: a predicate on the key; ``doc_dir``:
    the document's folder, which links are relative to; ``parser``: the command line's, for
    the ``cli`` block). A block whose source is missing
    stays as it is; its message is appended to ``missing`` (a list), or raised where
    ``missing`` is None."""

    def one(m):
        key = m.group("key")
        if only is not None and not only(key):
            return m.group(0)
        name, *args = key.split(":")
        if name not in GENERATORS:
            raise DocsError(f"unknown generated block {key!r}")
        try:
            kw = {"doc_dir": doc_dir} if name == "glance" else {}
            if name == "cli":
                kw = {"parser": parser}
            body = GENERATORS[name](root, *args, **kw)
        except DocsError as exc:
            if missing is None:
                raise
            missing.append(str(exc))
            return m.group(0)
        return f"<!-- {key} -->\n{body}<!-- /{key} -->"

    return BLOCK.sub(one, text)


def run(write: bool, root: Path = ROOT, only=None, parser=None) -> tuple[list[str], list[str]]:
    """Regenerate every document: ``(stale, missing)``, the documents whose blocks changed
    (written if ``write``) and the blocks whose source is missing (left as they are)."""
    from wrinkle.io import write_text

    stale, missing = [], []
    for path in documents(root):
        if not path.is_file():
            continue
        text = path.read_text()
        new = render(text, root, only, missing, doc_dir=path.parent, parser=parser)
        if new != text:
            stale.append(str(path.relative_to(root)))
            if write:
                write_text(new, path)
    return stale, sorted(set(missing))
