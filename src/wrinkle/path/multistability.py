"""The multistability study of Fig 9 at one width: the observable path (:func:`explore`),
then the searches for stable states off it (:mod:`wrinkle.path.search`: imperfection homotopy
and deflation) at growths chosen on its last stable stretch, the cross-check of the two
methods and the nudging check of every new state (:func:`multistability`).

The search runs in parts that share only the exploration (:class:`Setting`): one per dent
layout of the homotopy and one for the deflated searches (:func:`search_parts`,
:func:`run_part`), merged in their order (:func:`merge`). So one width's search can be
spread over jobs (the workflow's ``multistability_part``) and give what one job gives: a part
compares its states with the known ones only, and the merge marks a homotopy state equal to
an earlier layout's as one job's classification would have, then takes the sheets past the
turns and cross-checks the two methods over all parts."""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore
from wrinkle.path.patterns import (
    correlation,
    dent_patterns,
    same_pattern,
    surface_deflection,
)
from wrinkle.path.search import (
    Found,
    corrected_nearest,
    cross_check,
    deflation_search,
    dent_load,
    imperfection_search,
    load_imperfect,
    past_turns,
    remove_imperfection,
    state_at,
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


#: why a state unstable at g* is no new state: its branch is stable on the observable path
ELSEWHERE = "observable (where its branch is stable)"


@dataclass
class Setting:
    """What every part of one width's search shares: the ``exploration`` over the growth
    span ``[g_start, g_end]``, the observable path's last stable stretch ``[g_a, g_b]``, the
    target growth ``g_star`` in its middle and the observable state ``natural`` there;
    imperfect systems are loaded from ``g_load = 0.4 g_start`` (well below B1)."""

    exploration: object
    g_start: float
    g_end: float
    g_a: float
    g_b: float
    g_star: float
    natural: np.ndarray = field(repr=False)

    @property
    def g_load(self) -> float:
        return 0.4 * self.g_start

    def _observable(self):
        return [b for b in self.exploration.branches if b.role == "observable"][-1]

    def known_at(self, prob, g):
        """The observable state at ``g`` (first), the half-wavelength-shifted sinusoid and the
        other stable child of a later point (followed by the exploration: on the tree)."""
        x = self.natural if g == self.g_star else _near(prob, self._observable().branch, g)
        out = [] if x is None else [("observable", x)]
        for b in self.exploration.branches:
            kept = b.role in ("shifted copy", "other child") and out
            y = _near(prob, b.branch, g) if kept else None
            if y is not None:
                name = (
                    "shifted sinusoid" if b.role == "shifted copy" else f"other child of {b.origin}"
                )
                out.append((name, y))
        return out

    def on_path(self, prob, x, g):
        """Whether the state ``x`` at ``g`` is the observable path's (or the flat path's)."""
        pts = [
            (p.p, p.u)
            for b in self.exploration.branches
            if b.role in ("observable", "flat")
            for p in b.branch.points
            if p.stable
        ]
        y = corrected_nearest(prob, pts, g)
        return y is not None and same_pattern(prob, x, y, g, 1e-3) is not None


def _near(prob, branch, g):
    """A state of the branch at ``g``, corrected from its nearest point (None outside)."""
    pts = branch.points
    if not pts or not (min(p.p for p in pts) <= g <= max(p.p for p in pts)):
        return None
    return corrected_nearest(prob, [(p.p, p.u) for p in pts], g)


def setting(prob: BilayerProblem, g_start, g_end, log=sys.stderr, ex=None) -> Setting:
    """The observable path over ``[g_start, g_end]`` (``ex``: an exploration of it already
    run) and the search's target growth ``g*``: the middle of its last stable stretch, where
    the natural pattern is stable and competing stable states are sought."""
    if ex is None:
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
    if log:
        logger.info(f"search at g* = {g_star:.6f} (stable stretch {g_a:.6f}-{g_b:.6f})")
    return Setting(ex, g_start, g_end, g_a, g_b, g_star, x_star)


def search_parts(n_waves, blocks=(3, 4, 5, 6, 7), layouts=(), method="homotopy", deflation_parts=1):
    """The parts of one width's search (``n_waves`` wavelengths): ``homotopy-K`` for the
    ``K``-th dent layout of :func:`~wrinkle.path.patterns.dent_patterns`, ``deflation-K``
    for the ``K``-th of the ``deflation_parts`` groups of the deflated searches' seeds, in
    the order one job runs them."""
    out = []
    if method in ("homotopy", "both"):
        out += [
            f"homotopy-{k}" for k in range(len(dent_patterns(n_waves, blocks, layouts=layouts)))
        ]
    if method in ("deflation", "both"):
        out += [f"deflation-{k}" for k in range(deflation_parts)]
    return out


@dataclass
class Part:
    """One part's result: its ``finds``, the nudging records of its new homotopy states,
    its run time, and for the deflation part the searches' cost."""

    name: str
    finds: list
    nudging: list
    runtime_s: float
    deflation_cost: dict = field(default_factory=dict)
    nudging_s: float = 0.0  # the nudging check's share of runtime_s


@dataclass(frozen=True)
class SearchSettings:
    """The settings of one width's search, declared once: the dent spacings ``blocks`` (in
    wavelengths) and the further ``layouts`` of the homotopy, its dent traction ``delta``
    (/ ``mu_s``), the nudging check's smaller tractions ``nudge_deltas``, and the growths of
    the deflated searches ``deflation_at`` (fractions of the observable path's last stable
    stretch from its start: 0.5 is ``g*``, above 1 beyond its end) seeded along the
    ``deflation_modes`` softest eigenvectors, their seeds dealt over ``deflation_parts``
    jobs."""

    blocks: tuple = (3, 4, 5, 6, 7)
    delta: float = 0.01
    nudge_deltas: tuple = (0.002, 0.005)
    layouts: tuple = ()
    deflation_at: tuple = (0.5, 1.25)
    deflation_modes: int = 4
    deflation_parts: int = 1


def run_part(
    prob: BilayerProblem, s: Setting, part, opts: SearchSettings = SearchSettings(), log=sys.stderr
) -> Part:
    """The part ``part`` of :func:`search_parts` with the settings ``opts``: ``homotopy-K``,
    the imperfection homotopy of the ``K``-th dent layout (:func:`imperfection_search`) and
    the nudging check of its state if that is new and stable (:func:`nudge`); ``deflation-K``,
    the deflated searches (along the observable branch) from the ``K``-th group of their
    seeds."""
    t0 = time.perf_counter()
    span = (s.g_start, s.g_end)

    def known_at(g):
        return s.known_at(prob, g)

    def on_path(x, g):
        return s.on_path(prob, x, g)

    kind, _, k = part.partition("-")
    if not (kind in ("homotopy", "deflation") and k.isdigit()):
        raise ValueError(f"--part: {part!r} is not homotopy-K or deflation-K")
    if kind == "deflation":
        if int(k) >= opts.deflation_parts:
            raise ValueError(
                f"--part: {part!r}, but the seeds are dealt over "
                f"{opts.deflation_parts} parts (deflation-0 to "
                f"deflation-{opts.deflation_parts - 1})"
            )
        cost = {}
        finds = deflation_search(
            prob,
            [s.g_a + t * (s.g_b - s.g_a) for t in opts.deflation_at],
            known_at,
            span,
            on_path=on_path,
            modes=opts.deflation_modes,
            log=log,
            stats=cost,
            group=(int(k), opts.deflation_parts),
        )
        return Part(part, finds, [], time.perf_counter() - t0, cost)
    finds = imperfection_search(
        prob,
        s.g_star,
        s.g_load,
        known_at(s.g_star),
        opts.blocks,
        opts.delta,
        span,
        log,
        on_path=on_path,
        layouts=opts.layouts,
        only=[int(k)],
    )
    t1 = time.perf_counter()
    records = [r for f in finds for r in nudge(prob, s, f, opts.nudge_deltas, log)]
    t2 = time.perf_counter()
    return Part(part, finds, records, t2 - t0, nudging_s=t2 - t1)


def nudge(prob: BilayerProblem, s: Setting, f: Found, nudge_deltas, log=sys.stderr):
    """The nudging check of a new stable homotopy state ``f`` (else no records): load the
    bilayer with its imperfection at the sizes ``nudge_deltas`` in ascending order, up to the
    first that lands (removing the imperfection at ``g*`` returns the state: the loading
    ended in its basin)."""
    if not (f.new and f.negative == 0 and f.method == "homotopy" and f.dents_imposed):
        return []
    F = dent_load(prob, f.dents_imposed)
    w_t = surface_deflection(prob, f.x, f.g)[1]
    w_n = surface_deflection(prob, s.natural, s.g_star)[1]
    out = []
    for d in sorted(nudge_deltas):
        x_imp, br = load_imperfect(prob, F, d, s.g_load, f.g)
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
        out.append(rec)
        if log:
            logger.info(
                f"nudge {f.shape}, delta {d:g}: lands {rec['lands']}, corr target "
                f"{rec['corr_target']:.3f}, natural {rec['corr_natural']:.3f}"
            )
        if rec["lands"]:  # sizes ascend: the smallest that lands is the answer
            break
    return out


def merge(prob: BilayerProblem, s: Setting, parts, runtime_s=0.0) -> Multistability:
    """One width's search from its parts, in :func:`search_parts` order: a new homotopy
    state equal to an earlier layout's (or its mirror image) at ``g*`` becomes "same as" it,
    its stretch and nudging dropped, as one job's classification makes it; a new deflation
    state equal to an earlier seed group's at its growth (or on its stable stretch) likewise
    (one job deflates it instead, so never finds it twice); then the sheets
    past the turns of the new states' stretches (:func:`past_turns`) and the cross-check of
    the two methods (:func:`cross_check`). ``runtime_s``: the exploration's and the
    merge's share is added to it."""
    t0 = time.perf_counter()
    out = Multistability(exploration=s.exploration, g_star=s.g_star, natural=s.natural)
    keyed = []  # the homotopy states one job would have compared later layouts with
    deflated = []  # the earlier seed groups' new deflation states
    dropped = set()
    for part in parts:
        mine = []
        for f in part.finds:
            if f.method == "deflation" and f.new:
                label = next(
                    (
                        h.shape
                        for h in deflated
                        if (y := state_at(prob, h, f.g)) is not None
                        and same_pattern(prob, f.x, y, f.g, 1e-3) is not None
                    ),
                    None,
                )
                if label is None:
                    mine.append(f)
                else:
                    _same_as(f, label)
            elif f.method == "homotopy" and (f.new or f.same_as == ELSEWHERE):
                rel, label = next(
                    (
                        (r, h.shape)
                        for h in keyed
                        if (r := same_pattern(prob, f.x, h.x, s.g_star)) is not None
                    ),
                    (None, ""),
                )
                if rel is None:
                    keyed.append(f)
                else:
                    _same_as(f, label if rel == "identical" else f"mirror of {label}")
                    dropped.add(f.shape)
            out.finds.append(f)
        deflated += mine
        out.nudging += [r for r in part.nudging if r["shape"] not in dropped]
    hom = [p for p in parts if p.name.startswith("homotopy")]
    defl = [p for p in parts if p.name.startswith("deflation")]
    out.homotopy_runtime_s = sum(p.runtime_s - p.nudging_s for p in hom) if hom else math.nan
    out.deflation_runtime_s = sum(p.runtime_s for p in defl) if defl else math.nan
    out.deflation_cost = _summed_cost([p.deflation_cost for p in defl])
    out.finds += past_turns(
        prob,
        out.finds,
        lambda g: s.known_at(prob, g),
        (s.g_start, s.g_end),
        lambda x, g: s.on_path(prob, x, g),
    )
    cross_check(prob, out.finds)  # (a no-op unless both methods ran)
    out.runtime_s = runtime_s + sum(p.runtime_s for p in parts) + time.perf_counter() - t0
    s.exploration.runtime_s = out.runtime_s
    return out


def _summed_cost(costs):
    """The deflated searches' cost over their parts: searches and factorisations added,
    the ends counted per reason ({} without a deflation part)."""
    out = {}
    for c in costs:
        for key in ("searches", "factorisations"):
            out[key] = out.get(key, 0) + c.get(key, 0)
        ends = out.setdefault("ends", {})
        for reason, n in c.get("ends", {}).items():
            ends[reason] = ends.get(reason, 0) + n
    return out


def _same_as(f: Found, label):
    """``f`` as :func:`classify` leaves a state equal to a known one: no stretch."""
    f.same_as, f.new = label, False
    f.g_from = f.g_to = math.nan
    f.ends, f.stretch, f.stretch_states, f.turns = ("", ""), [], [], []
    f.stable_pattern, f.stable_elsewhere = "", False


def multistability(
    prob: BilayerProblem,
    g_start,
    g_end,
    opts: SearchSettings = SearchSettings(),
    method="homotopy",
    log=sys.stderr,
):
    """Observable path, then the search for stable states off it by ``method`` with the
    settings ``opts``: ``"homotopy"`` (:func:`imperfection_search` of the dent layouts at
    ``g*``), ``"deflation"`` (:func:`deflation_search`) or ``"both"`` (independently;
    :func:`cross_check` marks the states both found), with the nudging check of every new
    stable homotopy state: every part of :func:`search_parts` in one process
    (:func:`setting`, :func:`run_part`, :func:`merge`)."""
    t0 = time.perf_counter()
    s = setting(prob, g_start, g_end, log)
    n_waves = prob.model.length / prob.model.wavelength
    names = search_parts(n_waves, opts.blocks, opts.layouts, method, opts.deflation_parts)
    parts = [run_part(prob, s, p, opts, log) for p in names]
    return merge(prob, s, parts, time.perf_counter() - t0 - sum(p.runtime_s for p in parts))
