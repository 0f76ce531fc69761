"""What an exploration and a multistability search write: their netCDF datasets and their
JSON summaries, one producer per format. The CLI (``wrinkle path``, ``wrinkle
multistability``) and the refinement families' members (:mod:`wrinkle.path.convergence`)
write through them, and :mod:`wrinkle.verify` reads the summaries' keys documented here.

- :func:`exploration_dataset`, :func:`exploration_summary`: every branch point, the branch
  tree, every bifurcation point and the observable path (``wrinkle path``);
- :func:`member_summary`: a refinement family member's observable path (its points by name,
  the path as the kept children left it, before ties are marked);
- :func:`multistability_dataset`, :func:`multistability_summary`: the exploration plus the
  searches off the observable path, the states they kept and the nudging table.
"""

from __future__ import annotations

import json
import logging
import math

import numpy as np

from wrinkle.datasets import variable
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import Exploration, surface_amplitude
from wrinkle.path.multistability import Multistability
from wrinkle.path.search import Found

logger = logging.getLogger(__name__)


def _intervals(observable):
    """``[(g_from, g_to, pattern)]`` as JSON objects."""
    return [{"g_f_from": a, "g_f_to": b, "pattern": c} for a, b, c in observable]


def exploration_summary(ex: Exploration, model, L_crw) -> dict:
    """The JSON summary of ``wrinkle path``: every bifurcation point
    (:meth:`~wrinkle.path.explore.BifurcationRecord.to_dict`), the near-ties, the observable
    path's intervals, why and whether it reached the crease, every branch of the tree, and
    the discretisation (``dofs`` and :attr:`~wrinkle.fe.model.BilayerModel.identity`:
    ``discretisation``, ``mesh_level``, ``element_degree``) with ``L_crw_over_hf``."""
    return {
        "bifurcation_points": [r.to_dict() for r in ex.points],
        "ties": [t.to_dict() for t in ex.ties],
        "observable_path": _intervals(ex.observable),
        "stop": ex.stop,
        "observable_stop": ex.observable_stop,
        "crease": ex.crease,
        "branches": [
            {
                "id": b.id,
                "parent": b.parent,
                "origin": b.origin,
                "role": b.role,
                "g_f_from": float(b.branch.points[0].p),
                "g_f_to": float(b.branch.points[-1].p),
                "steps": len(b.branch.points) - 1,
                "stop": b.stop,
                "runtime_s": b.runtime_s,
            }
            for b in ex.branches
        ],
        "dofs": model.ndof,
        **model.identity,
        "L_crw_over_hf": L_crw,
        "runtime_s": ex.runtime_s,
    }


def log_exploration(ex: Exploration):
    """The exploration's points and near-ties, one line each, on the module's logger."""
    logger.info(
        f"{'label':6s} {'g_f':>10s} {'eps_f':>8s} {'eps_s':>8s} {'kind':12s} {'mode':20s} "
        f"{'waves':>5s} stable branch"
    )
    for r in ex.points:
        logger.info(
            f"{r.label:6s} {r.g_f:10.6f} {r.eps_f:8.5f} {r.eps_s:8.5f} {r.kind:12s} "
            f"{r.mode:20s} {r.waves:5g} {r.stable_branch}"
        )
    for t in ex.ties:
        logger.info(
            f"{t.origin}: the two stable children lose stability at {t.kept_loses_at} / "
            f"{t.other_loses_at} (gap {t.gap}); at {t.decides}: kept "
            f"{(t.kept or {}).get('outcome')}, other {(t.other or {}).get('outcome')}: "
            f"{t.choice}"
        )


def member_summary(ex: Exploration, model, runtime_s) -> dict:
    """A refinement family member's run: its observable points by ``name`` with their
    branches' verdicts, the observable path (marked and as the kept children left it: a
    family re-decides ties), the ties, why it stopped, dofs and run time."""
    return {
        "dofs": model.ndof,
        "runtime_s": runtime_s,
        "stop": ex.stop,
        "observable_stop": ex.observable_stop,
        "ties": [t.to_dict() for t in ex.ties],
        "observable_path": _intervals(ex.observable),
        "observable_path_kept": _intervals(ex.observable_kept),
        "points": [
            {
                "name": r.label,
                "g_f": r.g_f,
                "mode": r.mode,
                "waves": r.waves,
                "kind": r.kind,
                "stable_branch": r.stable_branch,
                "fold_g_f": r.fold_g_f,
                "restabilises_g_f": r.restabilises_g_f,
            }
            for r in ex.points
            if r.on_observable_path
        ],
    }


def _find_summary(f: Found) -> dict:
    return {
        "shape": f.shape,
        "method": f.method,
        "also_found_by": f.also_found_by,
        "g_f": f.g,
        "factorisations": f.factorisations,
        "negative": f.negative,
        "new": f.new,
        "same_as": f.same_as,
        "pattern": f.name,
        "dents": [round(d, 3) for d in f.dents],
        "homotopy_fold_delta": f.delta_fold,
        "stable_pattern": f.stable_pattern,
        "g_f_from": f.g_from,
        "g_f_to": f.g_to,
        "ends": list(f.ends),
        "runtime_s": f.runtime_s,
    }


def multistability_summary(res: Multistability, runtime_s) -> dict:
    """The JSON summary of ``wrinkle multistability``: the search growth ``g_star``, the
    exploration's points and ties, every find of the searches (its state at ``g*``, whether
    new, its pattern and stable stretch), the new stable states off the observable path, the
    nudging table, the searches' costs and the observable path's stable patterns."""
    ex = res.exploration
    return {
        "g_star": res.g_star,
        "bifurcation_points": [p.to_dict() for p in ex.points],
        "ties": [t.to_dict() for t in ex.ties],
        "search": [_find_summary(f) for f in res.finds],
        "stable_off_observable_path": [
            {
                "shape": f.shape,
                "method": f.method,
                "also_found_by": f.also_found_by,
                "g_f_from": f.g_from,
                "g_f_to": f.g_to,
                "pattern": f.stable_pattern,
                "stable_at_g_star": f.negative == 0,
            }
            for f in res.finds
            if f.new and f.stable_pattern
        ],
        "nudging": res.nudging,
        "homotopy_runtime_s": res.homotopy_runtime_s,
        "deflation_runtime_s": res.deflation_runtime_s,
        "deflation_searches": res.deflation_cost.get("searches", 0),
        "deflation_factorisations": res.deflation_cost.get("factorisations", 0),
        "deflation_ends": res.deflation_cost.get("ends", {}),
        "observable_stable_patterns": [
            {"label": p.label, "pattern": p.mode, "g_f_from": p.g_f}
            for p in ex.points
            if p.on_observable_path and p.stable_branch
        ],
        "runtime_s": runtime_s,
    }


def exploration_dataset(ex: Exploration, prob: BilayerProblem):
    """netCDF-ready dataset: every branch point (branch id, g_f, arclength, amplitude, energy,
    negative eigenvalues), the branch tree (parent, origin point, role, stop reason, run time),
    every bifurcation point (growth, kind, mode, eigenvector surface profile, deformed
    surface), the observable path and the deformed surface at the end of every branch."""
    import xarray as xr

    m = prob.model
    top = m.top_nodes()
    X1 = m.X[top, 0]

    def deformed(x):
        U = m.full_displacement(prob.to_u(x))
        return m.X[top, 0] + U[top, 0], m.X[top, 1] + U[top, 1]

    bid, g, s, amp, energy, neg = [], [], [], [], [], []
    for b in ex.branches:
        arc = 0.0
        prev = None
        for pt in b.branch.points:
            if prev is not None:
                arc += math.sqrt(float((pt.u - prev.u) @ (pt.u - prev.u)) + (pt.p - prev.p) ** 2)
            prev = pt
            bid.append(b.id)
            g.append(pt.p)
            s.append(arc)
            amp.append(surface_amplitude(prob, pt.u, pt.p))
            energy.append(m.energy(prob.to_u(pt.u), pt.p))
            neg.append(pt.negative)
    P = ex.points
    B = ex.branches

    def text(seq):
        return np.array(list(seq), dtype=object)

    bif_phi = np.zeros((len(P), top.size))
    bif_x, bif_y = np.zeros((len(P), top.size)), np.zeros((len(P), top.size))
    for k, r in enumerate(P):
        _, w = m.surface_profile(prob.to_u(r.phi))
        bif_phi[k] = w / (np.abs(w).max() or 1.0)
        bif_x[k], bif_y[k] = deformed(r.u)
    end_x, end_y = np.zeros((len(B), top.size)), np.zeros((len(B), top.size))
    for k, b in enumerate(B):
        end_x[k], end_y[k] = deformed(b.branch.points[-1].u)
    ds = xr.Dataset(
        {
            "branch": variable("point", bid, "1", "branch id (0 = flat path)"),
            "g_f": variable("point", g, "1", "film growth factor"),
            "arclength": variable("point", s, "1", "arclength along the branch (scaled unknowns)"),
            "amplitude": variable("point", amp, "1", "half peak-to-peak surface deflection / h_f"),
            "energy": variable("point", energy, "1", "total energy per unit depth (mu_f h_f^2)"),
            "negative_eigenvalues": variable("point", neg, "1", "inertia of the tangent"),
            "branch_parent": variable("branch_id", [b.parent for b in B], "1", "parent branch id"),
            "branch_origin": variable(
                "branch_id", text(b.origin for b in B), "1", "bifurcation point it starts from"
            ),
            "branch_role": variable(
                "branch_id",
                text(b.role for b in B),
                "1",
                "flat | observable | crease-pathway | probe",
            ),
            "branch_stop": variable("branch_id", text(b.stop for b in B), "1", "why it ended"),
            "branch_runtime": variable("branch_id", [b.runtime_s for b in B], "s", "run time"),
            "branch_end_x": variable(
                ("branch_id", "surface_node"),
                end_x,
                "1",
                "deformed surface x at the branch end / h_f",
            ),
            "branch_end_y": variable(
                ("branch_id", "surface_node"),
                end_y,
                "1",
                "deformed surface y at the branch end / h_f",
            ),
            "bif_g_f": variable("bifurcation", [r.g_f for r in P], "1", "bifurcation growth"),
            "bif_eps_f": variable("bifurcation", [r.eps_f for r in P], "1", "film nominal strain"),
            "bif_eps_s": variable("bifurcation", [r.eps_s for r in P], "1", "substrate strain"),
            "bif_waves": variable("bifurcation", [r.waves for r in P], "1", "eigenmode waves"),
            "bif_kind": variable(
                "bifurcation", text(r.kind for r in P), "1", "bifurcation | limit"
            ),
            "bif_mode": variable("bifurcation", text(r.mode for r in P), "1", "eigenmode name"),
            "bif_label": variable("bifurcation", text(r.label for r in P), "1", "label"),
            "bif_branch": variable("bifurcation", [r.branch for r in P], "1", "branch it lies on"),
            "bif_observable": variable(
                "bifurcation",
                [bool(r.on_observable_path) for r in P],
                "1",
                "on the observable path",
            ),
            "bif_stable_child": variable(
                "bifurcation", [bool(r.stable_branch) for r in P], "1", "a child is stable"
            ),
            "bif_eigenmode": variable(
                ("bifurcation", "surface_node"),
                bif_phi,
                "1",
                "eigenvector surface deflection (max |.| = 1)",
            ),
            "bif_surface_x": variable(
                ("bifurcation", "surface_node"), bif_x, "1", "deformed surface x at the point / h_f"
            ),
            "bif_surface_y": variable(
                ("bifurcation", "surface_node"), bif_y, "1", "deformed surface y at the point / h_f"
            ),
            "surface_X1": variable(
                "surface_node", X1, "1", "reference X1 of the surface nodes / h_f"
            ),
            "obs_from": variable("interval", [o[0] for o in ex.observable], "1", "g_f from"),
            "obs_to": variable("interval", [o[1] for o in ex.observable], "1", "g_f to"),
            "obs_pattern": variable(
                "interval", text(o[2] for o in ex.observable), "1", "observed pattern"
            ),
        }
    )
    ds.attrs.update(
        stop=ex.stop,
        crease=int(ex.crease),
        runtime_s=ex.runtime_s,
        dofs=m.ndof,
        length=m.length,
        depth=m.depth,
        mu_ratio=m.mu_ratio,
        growth_ratio=m.growth_ratio,
        nu=m.nu,
        ties=json.dumps([t.to_dict() for t in ex.ties]),
        title="branch tree of the growing bilayer (continuation with branch switching)",
    )
    return ds


def multistability_dataset(res: Multistability, prob: BilayerProblem):
    """:func:`exploration_dataset` of the observable path plus the search: every
    imperfection shape's perfect state (stability, new or known, pattern, stable stretch,
    surface), the stretches' points, and the nudging table."""
    ds = exploration_dataset(res.exploration, prob)
    F = res.finds
    n_top = prob.model.top_nodes().size
    sx = np.full((len(F), n_top), np.nan)
    sy = np.full((len(F), n_top), np.nan)
    for k, f in enumerate(F):
        if f.surface[0] is not None:
            sx[k], sy[k] = f.surface
    sp = [(k, g, a) for k, f in enumerate(F) for g, a in f.stretch]
    N = res.nudging

    def s(data):
        return np.array([str(x) for x in data], dtype=object)

    ds = ds.assign(
        find_shape=variable(("find",), s(f.shape for f in F), "1", "imperfection (dent pattern)"),
        find_method=variable(("find",), s(f.method for f in F), "1", "search that found it"),
        find_also_found_by=variable(
            ("find",), s(f.also_found_by for f in F), "1", "the other search found it too"
        ),
        find_g=variable(("find",), [f.g for f in F], "1", "g_f of the search that found it"),
        find_dents_imposed=variable(
            ("find",), s(f.dents_imposed for f in F), "1", "imperfection dents / wavelength"
        ),
        find_loading_stable=variable(
            ("find",), [f.loaded_stable for f in F], "1", "imperfect loading stable throughout"
        ),
        find_negative=variable(
            ("find",), [f.negative for f in F], "1", "negative eigenvalues at g*"
        ),
        find_new=variable(
            ("find",), [f.new for f in F], "1", "not the observable state (or a mirror)"
        ),
        find_same_as=variable(("find",), s(f.same_as for f in F), "1", "known state it equals"),
        find_pattern=variable(("find",), s(f.name for f in F), "1", "pattern by building blocks"),
        find_dents=variable(
            ("find",),
            s(np.round(f.dents, 2).tolist() for f in F),
            "1",
            "dent positions / wavelength",
        ),
        find_fold_delta=variable(
            ("find",),
            [np.nan if f.delta_fold is None else f.delta_fold for f in F],
            "1",
            "homotopy fold (no perfect state)",
        ),
        find_stable_pattern=variable(
            ("find",), s(f.stable_pattern for f in F), "1", "pattern on the stable stretch"
        ),
        find_g_from=variable(("find",), [f.g_from for f in F], "1", "stable from g_f"),
        find_g_to=variable(("find",), [f.g_to for f in F], "1", "stable to g_f"),
        find_ends=variable(
            ("find",), s(" / ".join(f.ends) for f in F), "1", "why the stretch ends"
        ),
        find_surface_x=variable(
            ("find", "surface_node"), sx, "1", "deformed surface x / h_f at g*"
        ),
        find_surface_y=variable(
            ("find", "surface_node"), sy, "1", "deformed surface y / h_f at g*"
        ),
        stretch_find=variable(("stretch_point",), [p[0] for p in sp], "1", "find of the point"),
        stretch_g_f=variable(("stretch_point",), [p[1] for p in sp], "1", "g_f"),
        stretch_amplitude=variable(("stretch_point",), [p[2] for p in sp], "1", "amplitude / h_f"),
        nudge_shape=variable(("nudge",), s(n["shape"] for n in N), "1", "imperfection shape"),
        nudge_delta=variable(("nudge",), [n["delta"] for n in N], "1", "imperfection size"),
        nudge_lands=variable(
            ("nudge",), [n["lands"] for n in N], "1", "loading ends on the target"
        ),
        nudge_corr_target=variable(
            ("nudge",), [n["corr_target"] for n in N], "1", "corr. with target"
        ),
        nudge_corr_natural=variable(
            ("nudge",), [n["corr_natural"] for n in N], "1", "corr. with the natural pattern"
        ),
    )
    m = prob.model
    top = m.top_nodes()
    U = m.full_displacement(prob.to_u(res.natural))
    ds = ds.assign(
        natural_surface_x=variable(
            ("surface_node",),
            m.X[top, 0] + U[top, 0],
            "1",
            "observable state at g*: deformed surface x / h_f",
        ),
        natural_surface_y=variable(
            ("surface_node",),
            m.X[top, 1] + U[top, 1],
            "1",
            "observable state at g*: deformed surface y / h_f",
        ),
    )
    ds = ds.assign(_saved_states(F, prob, res.g_star))
    ds.attrs.update(g_star=res.g_star, title="multistability: searches off the observable path")
    return ds


def saved_state(f: Found, g_star):
    """``(g, x)`` of a new state with a stable stretch, kept for following it on other
    discretisations (:mod:`wrinkle.path.state_family`): the stretch's point nearest ``g*``
    (the state at ``g*`` where it is stable there); None for the other finds."""
    if not (f.new and math.isfinite(f.g_from) and f.stretch_states):
        return None
    return min(f.stretch_states, key=lambda s: abs(s[0] - g_star))


def _saved_states(F, prob: BilayerProblem, g_star):
    """The :func:`saved_state` of every find as nodal displacements on the mesh's node grid
    (``find_state_u[find, node_row, node_col, component]``, NaN for finds not kept) with the
    grid and the element degree: all a transfer to another mesh of the same domain needs."""
    m = prob.model
    grid = (m.mesh.y.size, m.mesh.x.size, 2)
    U = np.full((len(F), *grid), np.nan)
    G = np.full(len(F), np.nan)
    for k, f in enumerate(F):
        kept = saved_state(f, g_star)
        if kept is not None:
            G[k] = kept[0]
            U[k] = m.full_displacement(prob.to_u(kept[1])).reshape(grid)
    deg = {"element_degree": m.degree}
    return {
        "node_x": (("node_col",), m.mesh.x, {"units": "1", "long_name": "node column X1 / h_f"}),
        "node_y": (("node_row",), m.mesh.y, {"units": "1", "long_name": "node row X2 / h_f"}),
        "find_state_g": (
            ("find",),
            G,
            {"units": "1", "long_name": "g_f of the kept state (NaN: none kept)", **deg},
        ),
        "find_state_u": (
            ("find", "node_row", "node_col", "component"),
            U,
            {"units": "1", "long_name": "kept state: nodal displacement / h_f", **deg},
        ),
    }
