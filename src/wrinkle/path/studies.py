"""Parameter studies on the path stage: the FE super/subcritical verdicts around the
analytic c1 = 0 boundary (Fig 6's FE points)."""

from __future__ import annotations

import time

import numpy as np
import xarray as xr

from wrinkle.bilayer import Bilayer
from wrinkle.datasets import (
    single_threaded_pool,
    variable,
)


def _verdict_pair(args):
    from wrinkle.analytic import weakly_nonlinear as wn
    from wrinkle.path.verdict import fe_verdict

    m, nu, delta = args
    rc = wn.c1_boundary(m, nu)
    lo = fe_verdict(Bilayer(m, rc * (1 - delta), nu))
    hi = fe_verdict(Bilayer(m, rc * (1 + delta), nu))
    return rc, lo, hi


def fe_verdicts(mu_ratios, nu=0.49, delta=0.02, workers=2) -> xr.Dataset:
    """FE super/subcritical verdicts (L = 0.5 L_crw) at ``(1 -+ delta)`` times the analytic
    c1 = 0 growth ratio of each stiffness ratio (Fig 6 FE points)."""
    import os

    t0 = time.perf_counter()
    jobs = [(float(m), nu, delta) for m in mu_ratios]
    if workers > 1:
        os.environ["NUMBA_NUM_THREADS"] = "1"
        with single_threaded_pool(workers) as ex:
            out = list(ex.map(_verdict_pair, jobs))
    else:
        out = [_verdict_pair(j) for j in jobs]
    mu = np.asarray(mu_ratios, float)

    def col(side, key):
        return [o[1 if side == "lo" else 2][key] for o in out]

    v = {
        "growth_ratio_c1": variable(
            ("mu_ratio",), [o[0] for o in out], "1", "analytic c1 = 0 growth ratio"
        )
    }
    for side, word in (("lo", "below"), ("hi", "above")):
        v[f"growth_ratio_{side}"] = variable(
            ("mu_ratio",),
            col(side, "growth_ratio"),
            "1",
            f"growth ratio {word} the analytic boundary",
        )
        v[f"c1_fe_{side}"] = variable(
            ("mu_ratio",),
            col(side, "c1_fe"),
            "1",
            f"FE slope dg/dA_s^2 of the bifurcated branch ({word})",
        )
        v[f"supercritical_{side}"] = variable(
            ("mu_ratio",),
            np.array(col(side, "supercritical"), int),
            "1",
            f"FE verdict {word}: 1 supercritical, 0 sub",
        )
        v[f"stable_{side}"] = variable(
            ("mu_ratio",),
            np.array(col(side, "branch_stable"), int),
            "1",
            f"bifurcated branch stable ({word})",
        )
    ds = xr.Dataset(
        v, coords={"mu_ratio": ("mu_ratio", mu, {"units": "1", "long_name": "mu_f/mu_s"})}
    )
    ds.attrs.update(
        nu=float(nu),
        delta=float(delta),
        width_over_lcrw=0.5,
        depth_over_lcrw=30.0,
        title="FE super/subcritical verdicts (Fig 6)",
        runtime_s=time.perf_counter() - t0,
    )
    return ds
