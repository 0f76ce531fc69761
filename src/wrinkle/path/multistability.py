"""The multistability study of Fig 9 at one width: the observable path (:func:`explore`),
then the searches for stable states off it (:mod:`wrinkle.path.search`: imperfection homotopy
and deflation) at growths chosen on its last stable stretch, the cross-check of the two
methods and the nudging check of every new state (:func:`multistability`)."""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore
from wrinkle.path.patterns import correlation, same_pattern, surface_deflection
from wrinkle.path.search import (
    corrected_nearest,
    cross_check,
    deflation_search,
    dent_load,
    imperfection_search,
    load_imperfect,
    past_turns,
    remove_imperfection,
)

logger = logging.getLogger(__name__)


def stable_stretch_ends(ex, branch_record, stable_points):
    """``(g_a, g_b)``, the growth range of a branch's stable stretch by value: from the
    pinpointed bifurcation point the branch starts at (where its first point after it is
    stable; else its first stable point) to its pinpointed loss of stability (else its last
    stable point: the stretch is stable to the branch's end). So g* does not depend on where
    the continuation's steps fall, only on the pinpointed points."""
    pts = branch_record.branch.points
    origin = next((r for r in ex.points if r.label == branch_record.origin), None)
    starts_stable = origin is not None and len(pts) > 1 and pts[1].stable
    g_a = origin.g_f if starts_stable else stable_points[0].p
    loss = next(
        (e.p for e in branch_record.branch.events if e.destabilising and e.p > g_a),
        None,
    )
    return float(g_a), float(stable_points[-1].p if loss is None else loss)


@dataclass
class Multistability:
    exploration: object  # the observable path (wrinkle.path.explore.Exploration)
    g_star: float
    natural: np.ndarray = field(repr=False)  # the observable path's state at g_star
    finds: list = field(default_factory=list)  # Found
    nudging: list = field(default_factory=list)  # dict per (find, delta)
    runtime_s: float = 0.0
    homotopy_runtime_s: float = math.nan  # the imperfection-homotopy search's share
    deflation_runtime_s: float = math.nan  # the deflated searches' share
    deflation_cost: dict = field(default_factory=dict)  # searches, factorisations


def multistability(
    prob: BilayerProblem,
    g_start,
    g_end,
    blocks=(3, 4, 5, 6, 7),
    delta=0.01,
    nudge_deltas=(0.002, 0.005),
    log=sys.stderr,
    layouts=(),
    method="homotopy",
    deflation_at=(0.5, 1.25),
    deflation_modes=4,
):
    """Observable path, then the search for stable states off it by ``method``: ``"homotopy"``
    (:func:`imperfection_search` of ``blocks``, ``layouts`` at ``g*`` = the middle of the last
    stable stretch of the observable path: the natural pattern is stable there, competing stable
    states are sought at the same growth), ``"deflation"`` (:func:`deflation_search` at the
    growths ``deflation_at``, fractions of that stretch from its start: 0.5 is ``g*``, above 1
    beyond its end, along the observable branch), or ``"both"`` (independently;
    :func:`cross_check` marks the states both found). The sheets past the turns that end the new
    states' stretches are classified as further candidates (:func:`past_turns`). Then the
    nudging check of every new stable homotopy state: load the bilayer with that state's
    imperfection at the sizes ``nudge_deltas`` in ascending order, up to the first that lands
    (removing the imperfection at ``g*`` returns the state: the loading ended in its basin)."""

    t0 = time.perf_counter()
    # imperfect systems are loaded from well below the first bifurcation point
    g_load = 0.4 * g_start
    ex = explore(prob, g_start, g_end, max_depth=4, log=log, crease_pathway=False)
    obs = [b for b in ex.branches if b.role == "observable"]
    stab = [p for p in (obs[-1].branch.points if obs else []) if p.stable]
    if not stab:
        raise RuntimeError("the observable path has no stable wrinkled stretch to search from")
    g_a, g_b = stable_stretch_ends(ex, obs[-1], stab)
    g_star = g_a + 0.5 * (g_b - g_a)
    x_star = corrected_nearest(prob, [(p.p, p.u) for p in stab], g_star)
    if x_star is None:
        raise RuntimeError(
            f"Newton at g* = {g_star:.6f} from the nearest stable point of the observable path "
            "did not converge"
        )
    out = Multistability(exploration=ex, g_star=g_star, natural=x_star)
    if log:
        logger.info(f"search at g* = {g_star:.6f} (stable stretch {g_a:.6f}-{g_b:.6f})")

    def near_state(branch_points, g):
        """A state of the branch at ``g``, corrected from its nearest point (None outside)."""
        if not branch_points or not (
            min(p.p for p in branch_points) <= g <= max(p.p for p in branch_points)
        ):
            return None
        return corrected_nearest(prob, [(p.p, p.u) for p in branch_points], g)

    def known_at(g):
        """The observable state at ``g`` (first), the half-wavelength-shifted sinusoid and the
        other stable child of a later point (followed by the exploration: on the tree)."""
        x = x_star if g == g_star else near_state(obs[-1].branch.points, g)
        out = [] if x is None else [("observable", x)]
        for b in ex.branches:
            kept = b.role in ("shifted copy", "other child") and out
            y = near_state(b.branch.points, g) if kept else None
            if y is not None:
                name = (
                    "shifted sinusoid" if b.role == "shifted copy" else f"other child of {b.origin}"
                )
                out.append((name, y))
        return out

    known = known_at(g_star)
    obs_pts = [
        p
        for b in ex.branches
        if b.role in ("observable", "flat")
        for p in b.branch.points
        if p.stable
    ]

    def on_path(x, g):
        y = corrected_nearest(prob, [(p.p, p.u) for p in obs_pts], g)
        return y is not None and same_pattern(prob, x, y, g, 1e-3) is not None

    if method in ("homotopy", "both"):
        t_h = time.perf_counter()
        out.finds = imperfection_search(
            prob,
            g_star,
            g_load,
            known,
            blocks,
            delta,
            (g_start, g_end),
            log,
            on_path=on_path,
            layouts=layouts,
        )
        out.homotopy_runtime_s = time.perf_counter() - t_h
    if method in ("deflation", "both"):
        t_d = time.perf_counter()
        g_values = [g_a + t * (g_b - g_a) for t in deflation_at]
        out.finds += deflation_search(
            prob,
            g_values,
            known_at,
            (g_start, g_end),
            on_path=on_path,
            modes=deflation_modes,
            log=log,
            stats=out.deflation_cost,
        )
        out.deflation_runtime_s = time.perf_counter() - t_d
    out.finds += past_turns(prob, out.finds, known_at, (g_start, g_end), on_path)
    cross_check(prob, out.finds)  # (a no-op unless both methods ran)
    w_n = surface_deflection(prob, x_star, g_star)[1]
    for f in out.finds:
        if not (f.new and f.negative == 0 and f.method == "homotopy" and f.dents_imposed):
            continue
        F = dent_load(prob, f.dents_imposed)
        w_t = surface_deflection(prob, f.x, f.g)[1]
        for d in sorted(nudge_deltas):
            x_imp, br = load_imperfect(prob, F, d, g_load, f.g)
            rec = {
                "shape": f.shape,
                "target": f.name,
                "delta": float(d),
                "lands": False,
                "loading_stable": bool(br is not None and all(p.stable for p in br.points)),
                "corr_target": math.nan,
                "corr_natural": math.nan,
            }
            if x_imp is not None:
                w = surface_deflection(prob, x_imp, f.g)[1]
                rec["corr_target"], rec["corr_natural"] = correlation(w, w_t), correlation(w, w_n)
                x0, _ = remove_imperfection(prob, F, d, f.g, x_imp)
                rec["lands"] = x0 is not None and same_pattern(prob, x0, f.x, f.g, 1e-3) is not None
            out.nudging.append(rec)
            if log:
                logger.info(
                    f"nudge {f.shape}, delta {d:g}: lands {rec['lands']}, corr target "
                    f"{rec['corr_target']:.3f}, natural {rec['corr_natural']:.3f}"
                )
            if rec["lands"]:  # sizes ascend: the smallest that lands is the answer
                break
    out.runtime_s = time.perf_counter() - t0
    ex.runtime_s = out.runtime_s
    return out
