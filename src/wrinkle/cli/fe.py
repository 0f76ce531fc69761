"""Verbs of the finite-element stage: flat-path eigenvalues, width minimisation, Table 2 and
the FE accuracy study."""

from __future__ import annotations

import time

from wrinkle.cli.core import (
    BILAYER,
    CONFIG,
    DEGREE,
    DEPTH,
    DISCRETISATION,
    FE_DISCRETISATION,
    LEVELS,
    MESH,
    NU,
    OUT,
    OUT_MD,
    OUT_NC,
    OUT_OPTIONAL,
    PAPER_VALUES,
    _config_arg,
    _save,
    fe_discretisation,
    production_unless_named,
    verb,
)
from wrinkle.options import option


@verb(
    "fe-eigen",
    "FE flat-path bifurcation points of a finite model (default: the production discretisation)",
    BILAYER,
    option("--length", "length", required=True, help="L/h_f"),
    option("--depth", "depth", required=True, help="h_s/h_f"),
    option("--modes", "modes", default=5),
    *FE_DISCRETISATION,
)
def cmd_fe_eigen(args):
    from wrinkle.fe.eigen import fe_eigen

    level, degree = fe_discretisation(production_unless_named(args))
    return fe_eigen(args.bilayer, args.length, args.depth, args.modes, level, degree=degree)


@verb(
    "fe-width",
    "FE width minimisation: L_crw and the critical state (default: the production discretisation)",
    BILAYER,
    *FE_DISCRETISATION,
    OUT_OPTIONAL,
    CONFIG,
)
def cmd_fe_width(args):
    from wrinkle.fe import studies

    ds = studies.fe_width_point(args.bilayer, *fe_discretisation(production_unless_named(args)))
    if args.out:
        _save(ds, args)
    out = {"mu_ratio": args.mu_ratio, "growth_ratio": args.growth_ratio, "nu": args.nu}
    out.update({k: float(ds[k]) for k in ("L_crw_over_hf", "g_f_cr", "eps_f_cr", "eps_s_cr")})
    out["runtime_s"] = ds.attrs["runtime_s"]
    return out


@verb(
    "table2",
    "Table 2 (FE) beside the paper -> markdown + netCDF",
    PAPER_VALUES,
    NU,
    DEPTH,
    MESH.but(help=None),
    DEGREE,
    DISCRETISATION,
    OUT_MD,
    OUT_NC,
    CONFIG,
)
def cmd_table2(args):
    from wrinkle import io
    from wrinkle.fe import studies
    from wrinkle.verify.report import load_paper_values

    pv = load_paper_values(args.paper_values)
    paper = pv["table2"]
    t = time.perf_counter()
    level, degree = fe_discretisation(production_unless_named(args))
    ds = studies.table2(
        2.5,
        [r["growth_ratio"] for r in paper],
        [r["L_over_hf"] for r in paper],
        args.nu,
        level,
        depth_over_lcrw=args.depth_over_lcrw,
        degree=degree,
    )
    io.write_dataset(ds, args.out_nc, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    io.write_text(table2_markdown(ds, paper), args.out_md)
    return {"out": args.out_md, "runtime_s": time.perf_counter() - t}


def table2_markdown(ds, paper_rows):
    lines = [
        "# Table 2: first five flat-path bifurcation points (mu_f/mu_s = 2.5)",
        "",
        f"FE (discretisation {ds.attrs['discretisation']}) beside the paper, on our width "
        "L = 4 L_crw (L_crw from our exact local minimum) and on the paper's width; `exact` is "
        "the finite-depth Stroh value of the same finite model (depth 30 L_crw).",
        "",
        "| g_s/g_f | width | L/h_f | | g_f,cr | eps_f,cr | eps_s,cr | waves (1st..5th) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for i, p in enumerate(paper_rows):
        lines.append(
            f"| {p['growth_ratio']} | paper | {p['L_over_hf']} | paper | {p['g_f_cr']:.4f} | "
            f"{p['eps_f_cr']:.4f} | {p['eps_s_cr']:.4f} | "
            f"{' '.join(f'{x:g}' for x in p['waves'])} |"
        )
        for sfx, word, L in (
            ("", "ours", ds.L_over_hf.values[i]),
            ("_paper_width", "paper's", ds.L_over_hf_paper.values[i]),
        ):
            g, w = ds["g_f" + sfx].values[i], ds["waves" + sfx].values[i]
            lines.append(
                f"| | {word} | {L:.4f} | FE | {g[0]:.4f} | {ds['eps_f' + sfx].values[i, 0]:.4f}"
                f" | {ds['eps_s' + sfx].values[i, 0]:.4f} | {' '.join(f'{x:g}' for x in w)} |"
            )
            lines.append(
                f"| | | | exact | {ds['g_f_exact' + sfx].values[i, 0]:.4f} | | | all five g_f "
                "(FE): " + ", ".join(f"{x:.5f}" for x in g) + " |"
            )
    return "\n".join(lines) + "\n"


@verb(
    "accuracy-fe",
    "FE eigenvalue error vs DOFs -> netCDF",
    NU,
    LEVELS.but(default=[0, 1, 2, 3, 4]),
    OUT,
    CONFIG,
)
def cmd_accuracy_fe(args):
    from wrinkle import io
    from wrinkle.fe import studies

    t = time.perf_counter()
    ds = studies.fe_accuracy(studies.FE_ACCURACY_BILAYER.but(nu=args.nu), levels=tuple(args.levels))
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    return {
        "out": args.out,
        "rate_vs_dofs": ds.attrs["rate_vs_dofs"],
        "runtime_s": time.perf_counter() - t,
    }
