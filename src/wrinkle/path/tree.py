"""Beyond the observable path: stable states off the natural loading path, and modal nudging.

Search (documented, bounded): the branch on which the observable path loses stability is
continued *through* the instability; every destabilising bifurcation point on it (an
eigenvalue crossing: a new modulation of the pattern) is switched at, and each distinct child
(mirror images and symmetric copies skipped) is followed for a step budget, recursively to
``max_depth`` generations and ``max_branches`` branches. A stable state off the observable
path is a stretch of a followed branch with no negative eigenvalue; it is named from the
harmonic content of its surface relative to the parent pattern (period tripling, quadrupling,
quintupling, ...). Stable stretches are reached only through unstable segments, so a loading
path without imperfections does not find them.

Nudging: a small growth imperfection shaped like a stable state's deviation from the parent
pattern, ``g_film(X1) = g_f (1 + delta psi(X1))``, with ``psi`` the normalised surface
deflection of (stable state - parent state); the imperfect system is loaded from flat without
branch switching and its final pattern compared with the stable state (correlation of the
surface deflections). A growth pattern is the growing bilayer's analogue of the geometric
dents of the paper's Sec. 5.3 (which describes the idea only).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.continuation import Params, continuation, switch
from wrinkle.path.explore import (
    BifurcationRecord,
    BranchRecord,
    Exploration,
    _energy,
    explore,
    mode_name,
)


@dataclass
class StableState:
    branch: int
    origin: str
    g_from: float
    g_to: float
    name: str
    waves: float
    u: np.ndarray = field(repr=False)  # a representative state (middle of the stretch)
    g: float = 0.0


@dataclass
class Tree:
    exploration: Exploration
    stable: list = field(default_factory=list)  # StableState off the observable path
    runtime_s: float = 0.0


def surface_deflection(prob: BilayerProblem, x, g):
    m = prob.model
    X1, w = m.surface_profile(prob.to_u(x) - m.flat_state(g))
    return X1, w


def pattern_name(prob: BilayerProblem, x, g, parent_waves):
    """Name of a state's pattern: the harmonic content of its deflection relative to a
    ``parent_waves`` sinusoid (mode_name applied to the state itself)."""
    m = prob.model
    phi = prob.to_x(prob.to_u(x) - m.flat_state(g))
    return mode_name(prob, phi, parent_waves)


def explore_tree(
    prob: BilayerProblem,
    g_start,
    g_end,
    max_depth=2,
    max_branches=12,
    max_steps=80,
    amp_step=0.02,
    log=sys.stderr,
):
    t_all = time.perf_counter()
    ex = explore(
        prob, g_start, g_end, max_depth=4, amp_step=amp_step, log=log, crease_pathway=False
    )
    g_scale = g_end - g_start
    obs = [b for b in ex.branches if b.role == "observable"]
    parent_waves = ex.points[0].waves if ex.points else None
    # continue every observable branch through the point where it lost stability: the
    # eigenvalue crossings beyond it are the other modulations of that pattern
    prm = Params(
        ds=0.01 * g_scale,
        ds_max=0.03 * g_scale,
        ds_min=1e-12,
        p_min=0.0,
        p_max=g_end,
        max_steps=max_steps,
    )
    queue = []
    for last in obs:
        start = last.branch.points[-1]
        t0 = time.perf_counter()
        through = continuation(prob, start.u, start.p, prm, t0=start.tangent)
        nid = len(ex.branches)
        ex.branches.append(
            BranchRecord(nid, last.id, "", "beyond", through, time.perf_counter() - t0)
        )
        queue.append((nid, 1))
    n_followed = 0
    while queue and n_followed < max_branches:
        bid, depth = queue.pop(0)
        br = ex.branches[bid].branch
        for ev in [e for e in br.events if e.kind == "bifurcation"]:
            if ev.negative_after <= ev.negative_before or n_followed >= max_branches:
                continue
            label = f"T{len(ex.points) + 1}"
            rec = BifurcationRecord.from_event(prob, ev, label, bid, parent_waves, False)
            name, waves = rec.mode, rec.waves
            ex.points.append(rec)
            if log is not None:
                print(
                    f"{label}: g_f = {ev.p:.6f} on branch {bid} ({name}, neg "
                    f"{ev.negative_before} -> {ev.negative_after})",
                    file=log,
                    flush=True,
                )
            per = abs(prob.surface_amplitude(ev.u + ev.null_vectors[0], ev.p, waves)) or 1.0
            sub = Params(
                ds=amp_step / per,
                ds_max=0.03 * g_scale,
                ds_min=1e-12,
                p_min=0.0,
                p_max=g_end,
                max_steps=max_steps,
            )
            t0 = time.perf_counter()
            kids = switch(
                prob, ev, sub, eps=amp_step / per, max_steps=max_steps, energy=_energy(prob)
            )
            rec.skipped = list(kids.skipped)
            dt = (time.perf_counter() - t0) / max(1, len(kids))
            for k in kids:
                nid = len(ex.branches)
                ex.branches.append(BranchRecord(nid, bid, label, "tree", k, dt))
                rec.children.append(nid)
                n_followed += 1
                rec.stable_branch = bool(rec.stable_branch) or any(p.stable for p in k.points)
                if depth < max_depth:
                    queue.append((nid, depth + 1))
    tree = Tree(exploration=ex)
    for b in ex.branches:
        if b.role not in ("tree", "beyond"):
            continue
        pts = b.branch.points
        i = 0
        while i < len(pts):
            if not pts[i].stable:
                i += 1
                continue
            j = i
            while j + 1 < len(pts) and pts[j + 1].stable:
                j += 1
            mid = pts[(i + j) // 2]
            name, waves = pattern_name(prob, mid.u, mid.p, parent_waves)
            tree.stable.append(
                StableState(b.id, b.origin, pts[i].p, pts[j].p, name, waves, mid.u, mid.p)
            )
            i = j + 1
    tree.runtime_s = time.perf_counter() - t_all
    ex.runtime_s = tree.runtime_s
    return tree


def growth_imperfection(prob: BilayerProblem, psi_surface, delta):
    """Film elements grow by ``g_f (1 + delta psi(X1))``; ``psi_surface`` is sampled at the
    surface nodes and interpolated to the element centres. Returns the previous factors."""
    m = prob.model
    X1 = m.X[m.top_nodes(), 0]
    xc = m.mesh.origin[:, 0] + 0.5 * m.mesh.hx
    old = m.gfac_el.copy()
    psi = np.interp(xc, X1, psi_surface)
    m.gfac_el = np.where(m.mesh.film, 1.0 + delta * psi, old)
    prob._cache = (None, None, {})
    return old


def correlation(a, b):
    a, b = a - a.mean(), b - b.mean()
    return float(a @ b / math.sqrt((a @ a) * (b @ b) or 1.0))


def nudge(prob: BilayerProblem, target: StableState, reference, g_start, deltas):
    """Load the imperfect system (imperfection shaped like ``target``'s surface deflection,
    zero mean) from flat to ``target.g`` without branch switching, for each imperfection
    size. ``reference = (u, g)`` is the competing pattern (the observable path's) at about
    the same growth. Returns ``[(delta, corr with target, corr with reference, stable at the
    end, g reached)]``."""
    m = prob.model
    _, w_t = surface_deflection(prob, target.u, target.g)
    _, w_r = surface_deflection(prob, *reference)
    psi = w_t - w_t.mean()
    psi = psi / (np.abs(psi).max() or 1.0)  # grow more where the target bulges
    g_goal = target.g
    out = []
    for delta in deltas:
        old = growth_imperfection(prob, psi, delta)
        try:
            prm = Params(
                ds=0.02 * (g_goal - g_start),
                ds_max=0.03 * (g_goal - g_start),
                ds_min=1e-12,
                p_max=g_goal,
                max_steps=400,
            )
            x0 = prob.to_x(m.flat_state(g_start))
            br = continuation(prob, x0, g_start, prm)
            # the point closest to g_goal
            end = min(br.points, key=lambda pt: abs(pt.p - g_goal))
            _, w = surface_deflection(prob, end.u, end.p)
            out.append(
                (
                    float(delta),
                    correlation(w, w_t),
                    correlation(w, w_r),
                    bool(end.stable),
                    float(end.p),
                )
            )
        finally:
            m.gfac_el = old
            prob._cache = (None, None, {})
    return out


def tree_dataset(tree: Tree, prob: BilayerProblem, nudging=()):
    """:func:`~wrinkle.path.explore.to_dataset` of the exploration plus the stable states off
    the observable path (growth range, name, surface) and the nudging results."""
    from wrinkle.path.explore import to_dataset

    ds = to_dataset(tree.exploration, prob)
    m = prob.model
    top = m.top_nodes()
    S = tree.stable
    sx = np.zeros((len(S), top.size))
    sy = np.zeros((len(S), top.size))
    for k, st in enumerate(S):
        U = m.full_displacement(prob.to_u(st.u))
        sx[k], sy[k] = m.X[top, 0] + U[top, 0], m.X[top, 1] + U[top, 1]

    def v(dims, data, units, long_name):
        return (dims, np.asarray(data), {"units": units, "long_name": long_name})

    ds = ds.assign(
        stable_branch=v(("stable",), [s.branch for s in S], "1", "branch of the stable stretch"),
        stable_g_from=v(("stable",), [s.g_from for s in S], "1", "g_f where it is stable from"),
        stable_g_to=v(("stable",), [s.g_to for s in S], "1", "g_f where it is stable to"),
        stable_name=v(("stable",), np.array([s.name for s in S], dtype=object), "1", "pattern"),
        stable_surface_x=v(("stable", "surface_node"), sx, "1", "deformed surface x / h_f"),
        stable_surface_y=v(("stable", "surface_node"), sy, "1", "deformed surface y / h_f"),
        nudge_delta=v(("nudge",), [n[0] for n in nudging], "1", "imperfection size"),
        nudge_corr_target=v(("nudge",), [n[1] for n in nudging], "1", "corr. with target"),
        nudge_corr_natural=v(("nudge",), [n[2] for n in nudging], "1", "corr. with natural"),
        nudge_stable=v(("nudge",), [bool(n[3]) for n in nudging], "1", "stable at the end"),
        nudge_g=v(("nudge",), [n[4] for n in nudging], "1", "g_f reached"),
    )
    ds.attrs["title"] = "branch tree beyond the observable path (multistability) and nudging"
    return ds
