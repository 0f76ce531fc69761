"""Phase diagrams: the observable pattern as a function of ``g_f`` for each (mu_f/mu_s, r_g).

Each parameter point is one exploration (``wrinkle path``, L = 4 L_crw): its observable path
gives intervals of ``g_f`` bounded by the observable bifurcation points, with the pattern
followed on each; after the last one the system jumps and (if the unstable pathway reaches
self-contact) creases. Above the Biot threshold the paper uses the analytic model: flat up to
the Biot growth ``g_B/r_g``, then the Biot mode (a surface instability of the substrate that
creases). Patterns are mapped to the paper's phases:

    flat, sinusoidal, period doubling, period quadrupling, crease,

plus ``anti-symmetric`` (a stable branch whose eigenmode at its bifurcation point is odd about
the mid-width: after period doubling it is the 3.5/4.5-wave side-band modulation, i.e. a
one-hump amplitude modulation over the 4 waves, which the paper calls period quadrupling; see
README, "Naming of the modes"), ``jump`` (unstable beyond the last observable point, no
crease reached by the pathway) and ``unresolved`` (beyond a point whose verdict hangs on
which of two near-tied children is followed, :data:`wrinkle.path.patterns.TIED`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wrinkle.datasets import variable
from wrinkle.path.bars import BAR_TARGET, unresolved_from, verdict_of
from wrinkle.path.patterns import TIED_PATTERN

PHASES = [
    "flat",
    "sinusoidal",
    "period doubling",
    "period quadrupling",
    "anti-symmetric",
    "crease",
    "jump",
    "unresolved",
]

_PATTERN_TO_PHASE = {
    "flat": "flat",
    "sinusoidal": "sinusoidal",
    "period-doubling": "period doubling",
    "period-quadrupling": "period quadrupling",
    "anti-symmetric": "anti-symmetric",
    "crease": "crease",
    "unstable: jump": "jump",
    TIED_PATTERN: "unresolved",
}


def phase_of(pattern):
    """The phase name of an observable-path pattern (unknown patterns are kept verbatim)."""
    return _PATTERN_TO_PHASE.get(pattern, pattern)


def read_run(json_path):
    """(mu_ratio, growth_ratio, width, summary) of a ``wrinkle path --json`` output whose
    name follows ``.../mu_ratio~M/growth_ratio~G/width~W.json``."""
    p = Path(json_path)
    text = p.read_text()
    d = json.loads(text[text.index("{") :])
    parts = dict(q.split("~") for q in p.with_suffix("").parts[-3:])
    return float(parts["mu_ratio"]), float(parts["growth_ratio"]), float(parts["width"]), d


def intervals(summary, g_top):
    """``[(g_from, g_to, phase)]`` of one run, the last interval extended to ``g_top`` and a
    first flat interval down to ``g_f = 0``.

    An exploration starts on the flat state at a fraction of the exact critical growth
    (:func:`wrinkle.path.span.growth_span`); below that growth the flat state is stable by the
    linear analysis (no wave number of the infinite bilayer is critical, so none of the finite
    model's is), so the flat phase starts at 0, as the analytic points' does.

    A ``summary`` with bars (``wrinkle path --bar``, :func:`wrinkle.path.bars.pair_bars`):
    its observable path with the near-ties re-decided against the bars, and from the first
    observable point whose branch the two members do not decide alike (other modes, other
    verdicts) the phases ``unresolved``."""
    bars = summary.get("bars")
    out = []
    for o in (bars or summary)["observable_path"]:
        out.append([float(o["g_f_from"]), float(o["g_f_to"]), phase_of(o["pattern"])])
    g = unresolved_from(bars) if bars else None
    if g is not None:  # the phases from the first point the bar member does not confirm
        for x in out:
            if x[1] > g * (1 + 1e-12):
                x[2] = "unresolved"
    if out:
        out[-1][1] = max(out[-1][1], g_top)
        if out[0][2] == "flat":
            out[0][0] = 0.0
    return [tuple(x) for x in out]


def analytic_intervals(growth_ratio, g_top, nu=0.49):
    """Above the Biot threshold: flat up to ``g_B/r_g`` (exact), then crease."""
    from wrinkle.analytic.critical import biot_growth

    gb = biot_growth(growth_ratio, nu)
    return [(0.0, gb, "flat"), (gb, max(g_top, gb), "crease")]


def phase_dataset(runs, analytic=(), g_top=None, nu=0.49, kink_mu_ratios=()):
    """Dataset over ``case`` (one parameter point) and ``interval``.

    ``runs``: JSON files of ``wrinkle path``; ``analytic``: ``(mu_ratio, growth_ratio)`` points
    above the Biot threshold, filled from the exact Biot growth (an error below it);
    ``kink_mu_ratios``: stiffness ratios whose Biot threshold (the kink) is stored."""
    import xarray as xr

    from wrinkle.analytic.critical import biot_threshold

    kinks = {m: biot_threshold(m, nu) for m in kink_mu_ratios}
    for m, rg in analytic:
        k = kinks.get(m) or biot_threshold(m, nu)
        if k is None or rg <= k:
            raise ValueError(
                f"analytic point mu_ratio={m:g}, growth_ratio={rg:g} is not above the Biot "
                f"threshold ({k}): the FE explorations cover it"
            )

    rows = []
    for f in runs:
        m, rg, w, d = read_run(f)
        rows.append((m, rg, w, "FE", d))
    g_max = g_top or max([o["g_f_to"] for *_, d in rows for o in d["observable_path"]] + [0.0])
    cases = []
    for m, rg, w, src, d in rows:
        pts = [p for p in d["bifurcation_points"] if p.get("on_observable_path", True)]
        rt = d.get("runtime_s", np.nan) + (d.get("bars") or {}).get("bar_member_runtime_s", 0.0)
        cases.append((m, rg, w, src, intervals(d, g_max), pts, rt, d))
    for m, rg in analytic:
        cases.append((m, rg, np.nan, "analytic", analytic_intervals(rg, g_max, nu), [], 0.0))
    cases.sort(key=lambda c: (c[0], c[1]))
    summaries = [c[7] if len(c) > 7 else None for c in cases]
    ni = max(len(c[4]) for c in cases)
    nb = max([len(c[5]) for c in cases] + [1])
    n = len(cases)
    g0, g1 = np.full((n, ni), np.nan), np.full((n, ni), np.nan)
    ph = np.full((n, ni), "", dtype=object)
    bg, bm = np.full((n, nb), np.nan), np.full((n, nb), "", dtype=object)
    bfold, bre = np.full((n, nb), np.nan), np.full((n, nb), np.nan)
    bbar, bver = np.full((n, nb), np.nan), np.full((n, nb), "", dtype=object)
    has_bars = np.zeros(n, dtype=bool)
    for i, (_, _, _, _, iv, pts, *_) in enumerate(cases):
        for j, (a, b, p) in enumerate(iv):
            g0[i, j], g1[i, j], ph[i, j] = a, b, p
        for j, p in enumerate(pts):
            bg[i, j], bm[i, j] = p["g_f"], p["mode"]
            if p.get("restabilises_g_f") is not None:
                bfold[i, j], bre[i, j] = p["fold_g_f"], p["restabilises_g_f"]
        bars = {q["name"]: q for q in (summaries[i] or {}).get("bars", {}).get("points", [])}
        has_bars[i] = bool(bars)
        for j, p in enumerate(pts):
            q = bars.get(p["label"])
            if q is None:
                if bars:
                    bver[i, j] = "unresolved"  # the bar member did not reach it
                continue
            bbar[i, j] = np.nan if q["error_bar"] is None else q["error_bar"]
            bver[i, j] = verdict_of(q)

    return xr.Dataset(
        {
            "mu_ratio": variable(("case",), [c[0] for c in cases], "1", "mu_f/mu_s"),
            "growth_ratio": variable(("case",), [c[1] for c in cases], "1", "r_g = g_s/g_f"),
            "width_over_lcrw": variable(("case",), [c[2] for c in cases], "1", "L / L_crw"),
            "source": variable(
                ("case",),
                np.array([c[3] for c in cases], dtype=object),
                "1",
                "FE exploration | analytic (above the Biot threshold)",
            ),
            "runtime": variable(
                ("case",), [c[6] for c in cases], "s", "exploration run time (and its bar member's)"
            ),
            "g_from": variable(("case", "interval"), g0, "1", "g_f at the start of the phase"),
            "g_to": variable(("case", "interval"), g1, "1", "g_f at the end of the phase"),
            "phase": variable(("case", "interval"), ph, "1", "observed phase"),
            "bif_g_f": variable(("case", "point"), bg, "1", "observable bifurcation points"),
            "bif_mode": variable(("case", "point"), bm, "1", "their eigenmodes"),
            "bif_fold_g_f": variable(
                ("case", "point"),
                bfold,
                "1",
                "subcritical point: g_f of the fold of its followed branch (nan: none)",
            ),
            "bif_restabilises_g_f": variable(
                ("case", "point"),
                bre,
                "1",
                "subcritical point: g_f where its followed branch turns stable (nan: never)",
            ),
            "bif_error_bar": variable(
                ("case", "point"),
                bbar,
                "1",
                "relative error bar of bif_g_f, |g_p - g_(p-1)| / |g_p| (nan: none, the "
                "members' modes differ, or no bar member)",
            ),
            "bif_verdict": variable(
                ("case", "point"),
                bver,
                "1",
                "stability of the branch born there as the two members decide it "
                "(stable | unstable | unresolved | not probed; empty: no bar member)",
            ),
            "has_bars": variable(
                ("case",), has_bars, "1", "the case carries its bar member's bars"
            ),
            "kink_mu_ratio": variable(("kink",), list(kinks), "1", "mu_f/mu_s of the Biot kink"),
            "kink_growth_ratio": variable(
                ("kink",),
                [np.nan if k is None else k for k in kinks.values()],
                "1",
                "Biot threshold growth ratio (exact)",
            ),
        },
        attrs={
            "title": "phase diagram (observable pattern vs g_f)",
            "phases": ", ".join(PHASES),
            "bar_target": BAR_TARGET,
        },
    )


def stable_range(ds, phase, mu_ratio=None):
    """Growth ratios (FE cases) at which ``phase`` is observed (optionally at one mu)."""
    out = []
    for i in range(ds.sizes["case"]):
        if mu_ratio is not None and not np.isclose(float(ds.mu_ratio[i]), mu_ratio):
            continue
        if str(ds.source.values[i]) != "FE":
            continue
        if phase in [str(p) for p in ds.phase.values[i]]:
            out.append(float(ds.growth_ratio[i]))
    return out
