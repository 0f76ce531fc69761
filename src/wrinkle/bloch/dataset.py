"""The Bloch analysis as an xarray Dataset (CF attributes; written by :mod:`wrinkle.io`)."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from wrinkle.datasets import optional, variable


def to_dataset(a) -> xr.Dataset:
    """Branch, eigenvalue map ``lambda_min(q, g_f)``, stability boundary ``g_f(q)``, B2 of both
    classes and the refinement families of :func:`wrinkle.bloch.convergence.analyse`."""
    fams = a.families
    members = len(fams[0].g_f)
    data = {
        "family_g_f": variable(
            ("family", "member"),
            [f.g_f for f in fams],
            "1",
            "period-doubling growth g_f of the refinement family's members (coarse to fine)",
        ),
        "family_resolution": variable(
            ("family", "member"),
            [[float(v) for v in f.values] for f in fams],
            "1",
            "the family's varied resolution (harmonics N, degree p, depth q_min H)",
        ),
        "family_dofs": variable(("family", "member"), [f.dofs for f in fams], "1", "unknowns"),
        "family_runtime": variable(
            ("family", "member"), [f.runtime_s for f in fams], "s", "wall time of the member"
        ),
        "family_extrapolated": variable(
            ("family",), [f.extrapolated for f in fams], "1", "Aitken-extrapolated g_f of B2"
        ),
        "family_error_bar": variable(
            ("family",), [f.error_bar for f in fams], "1", "error bar of the reference's B2"
        ),
        "family_ratio": variable(
            ("family",), [f.ratio for f in fams], "1", "contraction d2/d1 of the family"
        ),
        "family_observed_order": variable(
            ("family",),
            [f.observed_order for f in fams],
            "1",
            "observed algebraic order log|d1/d2|/log(r2/r1)",
        ),
        "period_doubling_g_f_class": variable(
            ("centre",),
            list(a.period_doubling_g_f_classes.values()),
            "1",
            "period-doubling growth g_f of the class centred on a crest / trough",
        ),
    }
    coords = {
        "family": [f.family for f in fams],
        "member": np.arange(members),
        "centre": list(a.period_doubling_g_f_classes),
    }
    m = a.map
    if m is not None:
        data.update(
            {
                "g_f": variable(("point",), m.g_f, "1", "film growth g_f along the branch"),
                "amplitude": variable(
                    ("point",), m.amplitude, "1", "surface amplitude U2^1(h_f)/h_f of the wrinkle"
                ),
                "lambda_min": variable(
                    ("point", "q_over_k"),
                    m.lambda_min,
                    "1",
                    "smallest eigenvalue of the Bloch block H(q) (stiffness in units of mu_f; "
                    "its sign is the stability)",
                ),
                "boundary_g_f": variable(
                    ("q_over_k",),
                    m.boundary_g_f,
                    "1",
                    "growth g_f where the Bloch block q first loses positive definiteness",
                ),
                "boundary_amplitude": variable(
                    ("q_over_k",), m.boundary_amplitude, "1", "surface amplitude there"
                ),
            }
        )
        coords["q_over_k"] = ("q_over_k", m.q_over_k, {"units": "1", "long_name": "q/k"})
        coords["point"] = np.arange(len(m.g_f))
    ds = xr.Dataset(data, coords=coords)
    for c in ("family", "member", "centre", "point"):
        if c in ds.coords:
            ds[c].attrs.update(units="1", long_name=c)
    scalars = a.to_dict()
    scalars.pop("families")
    ds.attrs.update(
        title="Bloch-Floquet stability of the periodic wrinkle (infinite bilayer)",
        bloch=json.dumps(scalars, default=str),
        period_doubling_g_f=a.period_doubling_g_f,
        error_estimate=a.error_estimate,
        first_instability_g_f=optional(a.first_instability_g_f),
        first_instability_q_over_k=optional(a.first_instability_q_over_k),
    )
    return ds
