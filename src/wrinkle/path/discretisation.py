"""Error against run time of the post-critical stage's FE discretisations: which one is the
cheapest whose error is within a target at the decisive points (``wrinkle
discretisation-study``).

Input: refinement-family studies (:func:`wrinkle.path.convergence.study`, their JSON) at
each point of the study, one family the reference (``p6``: p = 4, 5, 6 on level 3 by default,
the finest the project defines). Quantities, where the reference extrapolates them: the
observable points' growths (``B1``, ``B2``, ``B3``, ...), the folds and restabilisations of
subcritical children (``B2 fold_g_f``, ...) and the onset and range end of the states a tie's
other child meets (``B1 other child``, ``B1 other child's states' end``: Fig 9's states, where
the members followed them). Every member of every family is a candidate. Its error at a
quantity is ``(g - g_ref) / g_ref`` against the reference's extrapolated value, whose bar
``b_ref`` (relative) is stored beside it. A member that names another mode there than the
reference has no error: another instability, not a number to compare. Its cost is its
exploration's run time at the point.

:func:`choose` picks the cheapest candidate (largest run time over the points) whose
``|error| + b_ref`` is at most ``target`` at every quantity of every point; a candidate that
misses a quantity the reference has (another mode, or not reached) is not chosen. A quantity
whose reference bar alone exceeds the target cannot certify any candidate: then nothing is
chosen, and the candidate that would be on the other quantities is reported beside the
quantities that do not decide.

:func:`bar_check` tests a per-point error bar out of sample: a family of three degrees
``p - 1, p, p + 1`` on one mesh (``w6p``: the chosen mesh), whose middle member is the
candidate. Two bars of the middle member's value, each against the reference's value:

- the cheap bar ``|g_p - g_{p-1}|`` (one extra run, one degree down, on the same mesh);
- the family's own bar (its extrapolation's, :mod:`wrinkle.refinement`) of its extrapolated
  value (two extra runs).

A bar covers a quantity where the error it bounds is within it plus the reference's bar
(``|g - g_ref| <= bar + b_ref``, all relative): a bar that does not is not conservative there.
"""

from __future__ import annotations

import math

import numpy as np

from wrinkle.datasets import variable

#: the default reference family (the finest degrees on the finest level defined)
REFERENCE = "p6"
#: the default target of the choice: relative error bar at every quantity
TARGET = 1e-3


def point_label(d) -> str:
    """``mu10_rg1_L4`` of a family study ``d``."""
    return "mu{}_rg{}_L{}".format(
        *(f"{d[k]:g}" for k in ("mu_ratio", "growth_ratio", "width_over_lcrw"))
    )


def quantities(d) -> dict:
    """``{name: entry}`` of a family study's quantities: each entry has per member ``g_f``
    (None where absent), ``mode`` (None for a quantity without one), the extrapolated value
    and its relative bar (``g_f_extrapolated``, ``error_bar``: None where not extrapolated)."""
    out = {p["name"]: p for p in d.get("points", [])}
    for f in d.get("folds", []):
        out[f"{f['origin']} {f['quantity']}"] = {**f, "mode": None}
    for o in d.get("other_children", []):
        out[o["name"]] = o
        if o.get("range_end"):
            out[f"{o['name']}'s states' end"] = o["range_end"]
    return out


def _mode(entry, i):
    modes = entry.get("mode")
    return None if modes is None else modes[i]


def study(families: dict, reference=REFERENCE):
    """Dataset over ``(point, candidate, quantity)`` from ``families`` (``{(point label,
    family name): family study}``): every member's ``g_f``, relative error against the
    reference family's extrapolated value (``nan`` where the member lacks the quantity or
    names another mode), the reference's value and bar per ``(point, quantity)``, and per
    ``(point, candidate)`` the run time and dofs; per candidate its family, degree, elements
    per wavelength and film rows."""
    import xarray as xr

    points = sorted({p for p, _ in families})
    missing = [p for p in points if (p, reference) not in families]
    if missing:
        raise ValueError(f"--reference: no {reference!r} family at {', '.join(missing)}")
    refs = {p: quantities(families[(p, reference)]) for p in points}
    names = []
    for p in points:
        names += [q for q, e in refs[p].items() if e.get("g_f_extrapolated") and q not in names]
    cands, meta = [], {}
    for (_, fam), d in sorted(families.items()):
        for m in d["members"]:
            if m["label"] not in meta:
                cands.append(m["label"])
                meta[m["label"]] = (fam, m["degree"], m["per_wave"], m["film_rows"])
    shape = (len(points), len(cands), len(names))
    G, E = np.full(shape, np.nan), np.full(shape, np.nan)
    T, N = np.full(shape[:2], np.nan), np.full(shape[:2], np.nan)
    R, B = np.full((len(points), len(names)), np.nan), np.full((len(points), len(names)), np.nan)
    for i, p in enumerate(points):
        for k, q in enumerate(names):
            e = refs[p].get(q)
            if e and e.get("g_f_extrapolated"):
                R[i, k], B[i, k] = e["g_f_extrapolated"], e["error_bar"]
        for (pp, _), d in families.items():
            if pp != p:
                continue
            qs = quantities(d)
            for mi, m in enumerate(d["members"]):
                j = cands.index(m["label"])
                T[i, j], N[i, j] = m["runtime_s"], m["dofs"]
                for k, q in enumerate(names):
                    e, ref = qs.get(q), refs[p].get(q)
                    g = None if e is None else e["g_f"][mi]
                    if g is None or ref is None or not math.isfinite(R[i, k]):
                        continue
                    G[i, j, k] = g
                    if _mode(e, mi) == _mode(ref, -1):
                        E[i, j, k] = (g - R[i, k]) / R[i, k]
    f = [meta[c] for c in cands]
    dims = ("point", "candidate", "quantity")
    return xr.Dataset(
        {
            "g_f": variable(dims, G, "1", "the candidate's growth g_f of the quantity"),
            "rel_error": variable(
                dims, E, "1", "relative error against the reference's extrapolated value"
            ),
            "reference_g_f": variable(
                ("point", "quantity"), R, "1", "the reference family's extrapolated g_f"
            ),
            "reference_error_bar": variable(
                ("point", "quantity"), B, "1", "the reference's relative error bar"
            ),
            "runtime": variable(("point", "candidate"), T, "s", "the exploration's run time"),
            "dofs": variable(("point", "candidate"), N, "1", "degrees of freedom"),
            "family": variable(("candidate",), [x[0] for x in f], "1", "refinement family"),
            "degree": variable(("candidate",), [x[1] for x in f], "1", "element degree p"),
            "per_wave": variable(("candidate",), [x[2] for x in f], "1", "elements per wavelength"),
            "film_rows": variable(("candidate",), [x[3] for x in f], "1", "film element rows"),
        },
        coords={
            "point": (
                "point",
                points,
                {"units": "1", "long_name": "bilayer point (mu_f/mu_s, r_g, L/L_crw)"},
            ),
            "candidate": (
                "candidate",
                cands,
                {"units": "1", "long_name": "discretisation (member label)"},
            ),
            "quantity": ("quantity", names, {"units": "1", "long_name": "post-critical quantity"}),
        },
        attrs={
            "title": "post-critical FE discretisations: error against run time",
            "reference": reference,
        },
    )


def choose(ds, target=TARGET) -> dict:
    """The cheapest candidate of :func:`study`'s dataset ``ds`` whose ``|error| + b_ref`` is
    at most ``target`` at every quantity of every point (cost: its largest run time over the
    points): ``{target, chosen, cost_s, worst, on_decidable, undecidable, per_candidate}``.
    ``undecidable``: the ``(point, quantity)`` whose reference bar alone exceeds the target;
    ``on_decidable`` the cheapest candidate within the target on the other quantities, which
    is ``chosen`` only where every quantity decides (else ``chosen`` is None, as where none
    qualifies); ``per_candidate`` each candidate's worst ``|error| + b_ref`` over the
    decidable quantities (``inf`` where it misses one) and its cost."""
    bar = ds.reference_error_bar.values
    decidable = np.isfinite(bar) & (bar <= target)
    undecidable = [
        (str(ds.point.values[i]), str(ds.quantity.values[k]))
        for i, k in zip(*np.nonzero(np.isfinite(bar) & ~decidable), strict=True)
    ]
    per = {}
    for j, c in enumerate(ds.candidate.values):
        e = np.abs(ds.rel_error.values[:, j, :]) + bar
        worst = float(np.max(np.where(decidable, np.nan_to_num(e, nan=np.inf), 0.0)))
        per[str(c)] = {"worst": worst, "cost_s": float(np.nanmax(ds.runtime.values[:, j]))}
    ok = [(v["cost_s"], c) for c, v in per.items() if v["worst"] <= target]
    best = min(ok)[1] if ok else None
    chosen = None if undecidable else best
    return {
        "target": target,
        "chosen": chosen,
        "cost_s": per[chosen]["cost_s"] if chosen else None,
        "worst": per[chosen]["worst"] if chosen else None,
        "on_decidable": best,
        "undecidable": undecidable,
        "per_candidate": per,
    }


def bar_check(families: dict, family: str, reference=REFERENCE):
    """Per ``(point, quantity)`` of the reference where ``family`` (three members on one mesh,
    degrees ``p - 1, p, p + 1``) has the quantity: the middle member's relative error
    (``mid_error``) and cheap bar ``|g_p - g_{p-1}| / g_ref`` (``cheap_bar``), the family's
    extrapolated value's relative error (``family_error``) and bar (``family_bar``, None
    where it does not extrapolate), the reference's bar, and whether each bar covers
    (:mod:`module docstring <wrinkle.path.discretisation>`):
    ``{family, middle, rows: [...], cheap_covers, family_covers, worst_cheap_ratio}``
    (``*_covers``: covered / checked; ``worst_cheap_ratio``: the largest
    ``(|error| - b_ref) / cheap_bar``, above 1 where the cheap bar is not conservative)."""
    rows, middle = [], None
    for (p, fam), d in sorted(families.items()):
        if fam != family or (p, reference) not in families:
            continue
        if len(d["members"]) != 3:
            raise ValueError(f"--bar-family: {family!r} needs three members (p - 1, p, p + 1)")
        middle = d["members"][1]["label"]
        ref, own = quantities(families[(p, reference)]), quantities(d)
        for q, r in ref.items():
            e = own.get(q)
            g_ref, b_ref = r.get("g_f_extrapolated"), r.get("error_bar")
            if not g_ref or e is None or None in e["g_f"][:2]:
                continue
            if _mode(e, 1) != _mode(r, -1) or _mode(e, 0) != _mode(r, -1):
                continue  # another mode on the family: no bar to check
            lo, mid = e["g_f"][0], e["g_f"][1]
            ext, fbar = e.get("g_f_extrapolated"), e.get("error_bar")
            row = {
                "point": p,
                "quantity": q,
                "reference_error_bar": b_ref,
                "mid_error": (mid - g_ref) / g_ref,
                "cheap_bar": abs(mid - lo) / abs(g_ref),
                "family_error": None if ext is None else (ext - g_ref) / g_ref,
                "family_bar": fbar,
            }
            row["cheap_covers"] = abs(row["mid_error"]) <= row["cheap_bar"] + b_ref
            row["family_covers"] = (
                None if ext is None or fbar is None else abs(row["family_error"]) <= fbar + b_ref
            )
            rows.append(row)
    if not rows:
        raise ValueError(f"--bar-family: no {family!r} family beside the reference's points")
    fam = [r["family_covers"] for r in rows if r["family_covers"] is not None]
    ratios = [
        (abs(r["mid_error"]) - r["reference_error_bar"]) / r["cheap_bar"]
        for r in rows
        if r["cheap_bar"] > 0
    ]
    return {
        "family": family,
        "middle": middle,
        "rows": rows,
        "cheap_covers": [sum(r["cheap_covers"] for r in rows), len(rows)],
        "family_covers": [sum(fam), len(fam)],
        "worst_cheap_ratio": max(ratios) if ratios else math.inf,
    }
