"""Verbs of the analytic stages: the exact linear analysis and its sweeps (Figs 3-5), the
weakly nonlinear ``c1`` (Fig 6) and the Bloch-Floquet analysis of the infinite bilayer."""

from __future__ import annotations

import time

import numpy as np

from wrinkle.cli.core import (
    BILAYER,
    CONFIG,
    GROWTH_RATIO,
    MU_MAX,
    MU_MIN,
    MU_RATIO,
    NU,
    NUM,
    OUT,
    OUT_OPTIONAL,
    RG_MAX,
    RG_MIN,
    WORKERS,
    _clean,
    _config_arg,
    _floats,
    _range_spec,
    _save,
    verb,
)
from wrinkle.options import option


@verb("critical", "exact critical state of the infinite bilayer", BILAYER)
def cmd_critical(args):
    from wrinkle.analytic.critical import critical_state

    return _clean(critical_state(args.bilayer).to_dict())


@verb(
    "biot-threshold",
    "growth ratio at which the Biot mode becomes critical (null if none in [0, 50])",
    MU_RATIO,
    NU,
)
def cmd_biot_threshold(args):
    from wrinkle.analytic.critical import biot_threshold

    t = time.perf_counter()
    r = biot_threshold(args.mu_ratio, args.nu)
    return {
        "mu_ratio": args.mu_ratio,
        "nu": args.nu,
        "growth_ratio": r,
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "asymptotic",
    "asymptotic critical state (paper Sec. 2.2)",
    BILAYER,
    option("--order", choices=("first", "higher"), default="higher"),
)
def cmd_asymptotic(args):
    from wrinkle.analytic.asymptotic import critical_asymptotic

    out = critical_asymptotic(args.bilayer, args.order)
    return {"mu_ratio": args.mu_ratio, "growth_ratio": args.growth_ratio, "nu": args.nu, **out}


@verb(
    "curve",
    "g_f(kh_f) on a kh grid -> netCDF (Fig 5 data)",
    BILAYER,
    option("--kh", type=_range_spec, default=np.linspace(0.01, 3, 200), help="start:stop:num"),
    OUT,
    CONFIG.but(help="resolved config (JSON) stored as provenance"),
)
def cmd_curve(args):
    from wrinkle.analytic import studies

    ds = studies.kh_curve(args.bilayer, args.kh)
    _save(ds, args)
    return {"out": args.out, "points": int(ds.sizes["kh"]), "runtime_s": ds.attrs["runtime_s"]}


@verb(
    "sweep-mu",
    "critical states vs mu_f/mu_s -> netCDF (Fig 3 data)",
    GROWTH_RATIO.but(required=False, default=1.0, help=None),
    NU,
    MU_MIN.but(required=True),
    MU_MAX.but(required=True),
    NUM.but(required=True),
    OUT,
    CONFIG,
)
def cmd_sweep_mu(args):
    from wrinkle.analytic import studies

    mus = np.geomspace(args.mu_min, args.mu_max, args.num)
    ds = studies.critical_vs_mu_ratio(mus, args.growth_ratio, args.nu)
    _save(ds, args)
    return {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}


@verb(
    "sweep-growth",
    "critical states vs g_s/g_f -> netCDF (Fig 4)",
    MU_RATIO,
    NU,
    RG_MIN.but(default=0.0),
    RG_MAX.but(required=True),
    NUM.but(required=True),
    OUT,
    CONFIG,
)
def cmd_sweep_growth(args):
    from wrinkle.analytic import studies

    rgs = np.linspace(args.rg_min, args.rg_max, args.num)
    ds = studies.critical_vs_growth_ratio(args.mu_ratio, rgs, args.nu)
    _save(ds, args)
    return {
        "out": args.out,
        "biot_threshold": float(ds.biot_threshold),
        "runtime_s": ds.attrs["runtime_s"],
    }


@verb(
    "accuracy-critical",
    "error against run time of the analytic stage -> netCDF",
    NU,
    MU_MIN.but(default=1.5),
    MU_MAX.but(default=1000.0),
    NUM.but(default=24),
    OUT,
    CONFIG,
)
def cmd_accuracy_critical(args):
    from wrinkle import io
    from wrinkle.analytic import studies

    t = time.perf_counter()
    ds = studies.critical_accuracy(np.geomspace(args.mu_min, args.mu_max, args.num), args.nu)
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    return {"out": args.out, **{k: v for k, v in ds.attrs.items() if k.startswith("order")}}


@verb(
    "landscape",
    "critical states on a (mu_f/mu_s, r_g) grid -> netCDF",
    NU,
    MU_MIN.but(default=1.01),
    MU_MAX.but(default=100.0),
    RG_MIN.but(default=0.0),
    RG_MAX.but(default=10.0),
    NUM.but(default=200),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_landscape(args):
    from wrinkle.analytic import studies

    ds = studies.landscape(
        np.geomspace(args.mu_min, args.mu_max, args.num),
        np.linspace(args.rg_min, args.rg_max, args.num),
        args.nu,
        workers=args.workers,
    )
    _save(ds, args)
    return {"out": args.out, "points": args.num**2, "runtime_s": ds.attrs["runtime_s"]}


@verb("c1", "weakly nonlinear coefficient c1 at the local minimum kh_f > 0", BILAYER)
def cmd_c1(args):
    """c1 of the sinusoidal branch at the local minimum, labelled with the globally critical
    mode (:func:`wrinkle.analytic.weakly_nonlinear.c1_summary`)."""
    from wrinkle.analytic.weakly_nonlinear import c1_summary

    return c1_summary(args.bilayer)


@verb("c1-boundary", "growth ratio where c1 = 0 (null if none)", MU_RATIO, NU)
def cmd_c1_boundary(args):
    from wrinkle.analytic.weakly_nonlinear import c1_boundary

    t = time.perf_counter()
    r = c1_boundary(args.mu_ratio, args.nu)
    return {
        "mu_ratio": args.mu_ratio,
        "nu": args.nu,
        "growth_ratio": r,
        "runtime_s": time.perf_counter() - t,
    }


@verb(
    "transition-point",
    "mu_f/mu_s where the c1 = 0 curve meets the Biot threshold",
    NU,
    option("--lo", "mu_ratio", default=2.0, help="bracket in mu_f/mu_s"),
    option("--hi", "mu_ratio", default=30.0, help="bracket in mu_f/mu_s"),
)
def cmd_transition_point(args):
    from wrinkle.analytic.weakly_nonlinear import transition_point

    t = time.perf_counter()
    m, r = transition_point(args.nu, bracket=(args.lo, args.hi))
    return {"nu": args.nu, "mu_ratio": m, "growth_ratio": r, "runtime_s": time.perf_counter() - t}


@verb(
    "c1-curve",
    "Fig 6 data: c1 = 0 and Biot curves -> netCDF",
    NU,
    MU_MIN.but(default=1.5),
    MU_MAX.but(default=50.0),
    NUM.but(default=40),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_c1_curve(args):
    from wrinkle.analytic import studies

    ds = studies.c1_boundary_curve(
        np.geomspace(args.mu_min, args.mu_max, args.num), args.nu, workers=args.workers
    )
    _save(ds, args)
    out = {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}
    if "transition_mu_ratio" in ds:
        out["transition_mu_ratio"] = float(ds.transition_mu_ratio)
    return out


@verb(
    "fe-verdicts",
    "FE super/subcritical verdicts around the c1 = 0 boundary -> netCDF (Fig 6)",
    option(
        "--mu-ratios",
        type=_floats("mu_ratio", "--mu-ratios"),
        required=True,
        help="comma-separated mu_f/mu_s",
    ),
    NU,
    option("--delta", "delta", default=0.02),
    WORKERS,
    OUT,
    CONFIG,
)
def cmd_fe_verdicts(args):
    from wrinkle.path.criticality import fe_verdicts

    ds = fe_verdicts(args.mu_ratios, args.nu, args.delta, args.workers)
    _save(ds, args)
    return {"out": args.out, "runtime_s": ds.attrs["runtime_s"]}


def c1_table(ds):
    """Markdown table of c1 against resolution (the finest level is the reference)."""
    pts = [
        f"{float(m):g}/{float(r):g}"
        for m, r in zip(ds.point_mu_ratio.values, ds.point_growth_ratio.values, strict=True)
    ]
    head = "| p | elements | kH | " + " | ".join(f"c1 ({p})" for p in pts) + " | max time [s] |"
    lines = [
        "# c1 against resolution (mu_f/mu_s / r_g per column; last row = reference)",
        "",
        head,
        "|" + "---|" * (4 + len(pts)),
    ]
    for i in range(ds.sizes["level"]):
        vals = " | ".join(f"{ds.c1.values[i, j]:.10f}" for j in range(len(pts)))
        mark = " (default)" if i == ds.attrs.get("default_level") else ""
        lines.append(
            f"| {int(ds.p[i])}{mark} | {int(ds.n_elements[i])} | "
            f"{float(ds.depth[i]):g} | {vals} | {ds.runtime.values[i].max():.3f} |"
        )
    return "\n".join(lines) + "\n"


@verb("accuracy-c1", "c1 error against resolution -> netCDF", NU, OUT, CONFIG)
def cmd_accuracy_c1(args):
    from wrinkle import io
    from wrinkle.analytic import studies

    t = time.perf_counter()
    ds = studies.c1_accuracy(nu=args.nu)
    io.write_dataset(ds, args.out, config=_config_arg(args), runtime_s=time.perf_counter() - t)
    io.write_text(c1_table(ds), str(args.out).rsplit(".", 1)[0] + ".md")
    return {"out": args.out, "runtime_s": time.perf_counter() - t}


@verb(
    "bloch",
    "Bloch-Floquet stability of the infinite bilayer's periodic wrinkle: period doubling B2 "
    "with its refinement study, the stability boundary g_f(q) (-> netCDF with --out)",
    BILAYER,
    option("--q-points", "q_points", default=32),
    OUT_OPTIONAL.but(help=None),
    CONFIG,
)
def cmd_bloch(args):
    """Period doubling of the infinite bilayer's periodic wrinkle (B2) with its refinement
    study, and the Bloch stability map over ``q/k`` in ``(0, 1/2]``."""
    from wrinkle.bloch.convergence import analyse
    from wrinkle.bloch.dataset import to_dataset

    a = analyse(args.bilayer, q_points=args.q_points)
    if args.out:
        _save(to_dataset(a), args, runtime_s=a.runtime_s)
    return {**a.summary(), **({"out": args.out} if args.out else {})}
