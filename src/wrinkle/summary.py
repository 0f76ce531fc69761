"""Study-level summary: error against run time of every stage at the scene's settings, and the
cost of the scene per figure (from Snakemake's benchmark files).

Stages and their error measures (all relative):

* asymptotic (higher order): ``|eps_cr - exact| / exact`` over the accuracy sweep (max);
* exact (Stroh) critical state: root/minimiser error vs the tightest solve (max over points);
* c1 (Koiter, Lagrange degree p): difference to the finest degree (max over points);
* FE flat-path eigenvalues: vs the exact finite-model (finite-depth Stroh) reference;
* path following: B1 vs the exact finite-model eigenvalue, B2 vs the infinite bilayer's
  converged value where a Bloch point is there, else vs the finest mesh.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

#: benchmark directory (rule) -> what it is for; paths of uniform growth (r_g = 1) feed Fig 7,
#: the others Fig 8 (the two shared points feed both)
FIGURE_OF_RULE = {
    "critical_uniform": "Fig 3",
    "fig3": "Fig 3",
    "critical_growth": "Fig 4",
    "fig4": "Fig 4",
    "fe_width": "Figs 3-4 (FE points)",
    "kh_curve": "Fig 5",
    "fig5": "Fig 5",
    "c1": "Fig 6",
    "fe_verdicts": "Fig 6",
    "fig6": "Fig 6",
    "table2": "Table 2",
    "phase_uniform": "Fig 7",
    "fig7": "Fig 7",
    "phase_differential": "Fig 8",
    "fig8": "Fig 8",
    "phase3d": "3-D phase diagram",
    "multistability": "Fig 9",
    "fig9": "Fig 9",
    "convergence": "Fig 7 (p families at the decisive points)",
    "verify": "verification report",
    "summary": "this summary",
}


def _figure(rel: Path):
    rule = rel.parts[0].removesuffix(".tsv")
    if rule == "path":
        rg = rel.parts[2].split("~")[1]
        return "Fig 7" if float(rg) == 1.0 else "Fig 8"
    if rule.startswith("accuracy"):
        return "accuracy studies"
    return FIGURE_OF_RULE.get(rule, rule)


def benchmark_table(bench_dir):
    """``[(rule, job, seconds, max RSS MB, figure)]`` from ``benchmarks/**.tsv``."""
    rows = []
    root = Path(bench_dir)
    for f in sorted(root.rglob("*.tsv")):
        rel = f.relative_to(root)
        with f.open() as fh:
            rec = list(csv.DictReader(fh, delimiter="\t"))
        if not rec:
            continue
        r = rec[-1]
        rows.append(
            (
                rel.parts[0].removesuffix(".tsv"),
                str(rel.with_suffix("")),
                float(r["s"]),
                float(r["max_rss"]) if r.get("max_rss") not in (None, "", "NA") else np.nan,
                _figure(rel),
            )
        )
    return rows


def stage_rows(
    critical=None,
    c1=None,
    fe=None,
    path=None,
    fe_level=3,
    c1_degree=7,
    mesh=2,
    bloch=(),
    phases=(),
):
    """``[(stage, setting, error, error measure, run time per evaluation [s], curve)]`` with
    ``curve = (runtimes, errors)`` of the stage's sweep. ``bloch``: Bloch points; where one
    is at the path study's point, B2's error is against the infinite bilayer's converged
    period doubling (:func:`wrinkle.verify.bloch.converged_b2`), not the sweep's finest
    member (which understates it). ``mesh``: the 16-node level of the explorations (None: they
    run another discretisation, no path study row); ``phases``: phase datasets whose cases
    carry their bars (:mod:`wrinkle.path.bars`): one row of the explorations' worst bar beyond
    B1, against their run time per exploration."""
    out = []
    if critical is not None:
        ex = critical.eps_exact.values
        rt = float(np.median(critical.runtime_higher.values))
        err_h = critical.err_eps_higher.values / ex
        err_1 = critical.err_eps_first.values / ex
        out.append(
            (
                "asymptotic, first order",
                "first-order expansion of the critical strain in r_m",
                float(np.max(err_1)),
                "vs exact, max over the sweep",
                float(np.median(critical.runtime_first)),
                (critical.runtime_first.values, err_1),
            )
        )
        out.append(
            (
                "asymptotic, higher order",
                "higher-order expansion of the critical strain in r_m",
                float(np.max(err_h)),
                "vs exact, max over the sweep",
                rt,
                (critical.runtime_higher.values, err_h),
            )
        )
        e = np.abs(critical.solver_rel_err_g.values).max(axis=1)
        t = critical.solver_runtime.values.mean(axis=1)
        i = int(np.argmin(np.abs(np.log10(critical.xtol.values) + 12)))
        out.append(
            (
                "exact critical state (Stroh)",
                f"xtol {critical.xtol.values[i]:g}",
                float(e[i]),
                "vs the tightest solve",
                float(t[i]),
                (t, e),
            )
        )
    if c1 is not None:
        e = np.abs(c1.c1_rel_err.values).max(axis=1)
        t = c1.runtime.values.mean(axis=1)
        i = int(np.flatnonzero(c1.p.values == c1_degree)[0])
        out.append(
            (
                "c1 (weakly nonlinear)",
                f"degree p = {c1_degree}",
                float(e[i]),
                "vs the finest degree",
                float(t[i]),
                (t[:-1], e[:-1]),
            )
        )
    if fe is not None:
        e = np.abs(fe.rel_err.values).max(axis=1)
        t = fe.runtime.values / fe.sizes["point"]
        out.append(
            (
                "FE flat-path eigenvalues",
                f"16-node level {fe_level}",
                float(e[fe_level]),
                "vs exact finite-model (Stroh)",
                float(t[fe_level]),
                (t, e),
            )
        )
    if path is not None:
        lev, fac = path.level.values, path.ds_factor.values
        sel = np.flatnonzero(np.isclose(fac, 1.0))
        i = int(sel[np.flatnonzero(lev[sel] == mesh)[0]]) if np.any(lev[sel] == mesh) else None
        t = path.runtime.values[sel]
        e1 = np.abs(path.rel_err_b1_exact.values[sel])
        if i is not None:
            out.append(
                (
                    "path: B1 (continuation)",
                    f"mesh level {mesh}",
                    float(abs(path.rel_err_b1_exact.values[i])),
                    "vs exact finite-model (Stroh)",
                    float(path.runtime.values[i]),
                    (t, e1),
                )
            )
            if path.sizes["point"] > 1:
                from wrinkle.verify.bloch import converged_b2

                conv = converged_b2(bloch, path.attrs["mu_ratio"], path.attrs["growth_ratio"])
                if conv is None:
                    e2, e2_i = path.rel_err.values[sel, 1], path.rel_err.values[i, 1]
                    measure = "vs the finest mesh"
                else:
                    e2 = path.g_f.values[sel, 1] / conv[0] - 1.0
                    e2_i = path.g_f.values[i, 1] / conv[0] - 1.0
                    measure = "vs the converged value (the infinite bilayer's, Bloch)"
                out.append(
                    (
                        "path: B2 (period doubling)",
                        f"mesh level {mesh}",
                        float(abs(e2_i)),
                        measure,
                        float(path.runtime.values[i]),
                        (t, np.abs(e2)),
                    )
                )
    bars = _exploration_bars(phases)
    if bars is not None:
        out.append(bars)
    return out


def _exploration_bars(phases):
    """The explorations' row: per case with bars its largest relative bar beyond B1 (a point
    without one counts as infinite) against its run time; None without such cases."""
    t, e = [], []
    for ds in phases:
        if "has_bars" not in ds:
            continue
        for i in np.flatnonzero(ds.has_bars.values.astype(bool)):
            b = ds.bif_error_bar.values[i, 1:]
            g = ds.bif_g_f.values[i, 1:]
            b = b[np.isfinite(g)]
            if not b.size:
                continue  # no point beyond B1 (flat until the Biot mode)
            t.append(float(ds.runtime.values[i]))
            e.append(float(np.max(np.where(np.isfinite(b), b, np.inf))))
    if not t:
        return None
    order = np.argsort(t)
    t, e = np.array(t)[order], np.array(e)[order]
    finite = e[np.isfinite(e)]
    return (
        "explorations (Figs 6-8): post-critical growths",
        "the production discretisation, its bar p - 1 on the same mesh",
        float(np.median(finite)) if finite.size else np.nan,
        f"own bar, median over the explorations of each one's worst beyond B1 (largest "
        f"{float(finite.max()) if finite.size else np.nan:.1e}; {int((~np.isfinite(e)).sum())} "
        "with a point without a bar)",
        float(np.median(t)),
        (t, np.where(np.isfinite(e), e, np.nan)),
    )


def write(stages, bench, out_md, scene):
    lines = [
        f"# Study summary (scene `{scene}`)",
        "",
        "## Error against run time, per stage, at the scene's settings",
        "",
        "| stage | setting | relative error | measured against | run time [s] |",
        "|---|---|---|---|---|",
    ]
    for s in stages:
        lines.append(f"| {s[0]} | {s[1]} | {s[2]:.2e} | {s[3]} | {s[4]:.3g} |")
    lines += [
        "",
        "## Cost of the scene per figure (sum of the rules' benchmark times)",
        "",
        "| output | jobs | run time [s] | max RSS [MB] |",
        "|---|---|---|---|",
    ]
    figs = {}
    for _rule, _job, sec, rss, fig in bench:
        f = figs.setdefault(fig, [0, 0.0, 0.0])
        f[0] += 1
        f[1] += sec
        f[2] = max(f[2], 0.0 if not np.isfinite(rss) else rss)
    total = sum(v[1] for v in figs.values())
    for fig, (n, sec, rss) in sorted(figs.items(), key=lambda kv: -kv[1][1]):
        lines.append(f"| {fig} | {n} | {sec:.0f} | {rss:.0f} |")
    lines += [
        f"| **total (CPU-serial)** | {len(bench)} | {total:.0f} | |",
        "",
        "## Per-rule benchmark table",
        "",
        "| job | run time [s] | max RSS [MB] |",
        "|---|---|---|",
    ]
    for _rule, job, sec, rss, _fig in sorted(bench, key=lambda r: -r[2]):
        lines.append(f"| {job} | {sec:.1f} | {rss:.0f} |")
    from wrinkle.io import write_text

    write_text("\n".join(lines) + "\n", out_md)
    return total


def plot(stages, stem):
    from wrinkle.plots import new_figure, save

    fig, ax = new_figure(height=5.0)
    a = ax[0, 0]
    for s in stages:
        t, e = (np.asarray(x, float) for x in s[5])
        ok = (e > 0) & np.isfinite(e) & (t > 0)
        line = a.loglog(t[ok], e[ok], "o-", ms=2.5, lw=0.7, alpha=0.7)[0]
        a.loglog(
            s[4], max(s[2], 1e-16), "*", ms=11, color=line.get_color(), label=f"{s[0]} ({s[1]})"
        )
    a.set(
        xlabel="run time per evaluation [s]",
        ylabel="relative error",
        title="every stage: error vs cost (stars: the scene's settings)",
    )
    # outside the axes: inside it hid the stars of the cheapest stages
    fig.legend(loc="outside lower center", ncol=2)
    return save(fig, stem)
