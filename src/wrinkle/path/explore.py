"""Exploration of the bilayer's branch tree: the observable path and the pathway to the crease.

1. *Observable path*: start on the flat path; where the followed branch loses stability,
   pinpoint the point, name its eigenmode, switch onto the bifurcated branches and keep a
   stable child. Repeat while a stable child exists.
2. *Pathway to the crease*: where no child is stable the observable path ends (the system
   jumps). The unstable child is followed to its next bifurcation point that adds a negative
   eigenvalue (points where the count drops are recorded, not switched at), the eigenmode
   named, and so on; the child of an anti-symmetric point (the crease branch) is followed to
   its end: the free surface touches itself (the crease), an element inverts, the growth
   limit, the step budget or ``max_depth`` bifurcation points.

Branch tree: every branch keeps its parent and the bifurcation point it starts from. At a
point the directions ``+-phi`` (and, at a double point, ``phi1 +- phi2``) are probed for a few
steps; a direction whose state equals a kept one or its mirror image ``X1 -> L - X1``, or
(on the crease pathway) has the same growth and energy (a symmetric copy) is not traced
again. Of the distinct children the stable one is followed on the observable path (of two
stable ones, at B1 or beyond, both are followed and the first to lose stability is kept: the
infinite bilayer admits the perturbations of both); on the crease pathway the first one
(``+phi1``): the children of a symmetric pitchfork are copies of each other, and at a double
point ``phi1`` is the eigenvector of the smallest eigenvalue. The other children stay in the
tree as short probes.

Near-ties (:attr:`Exploration.ties`): at every point with two stable children the other
child's own loss of stability is probed too, once the kept child's next point has been probed
(its eigenmode named, its children probed for a stable one), so the fate there can be
compared with the one the other child meets. Where the two lose stability within
``tie_rtol`` (relative) of each other and their fates differ, which child is physical is not
decided by the discretisation: the verdict at that next point and every later one is
``tied`` and the observable path beyond it ``unresolved: tied children`` (:meth:`Tie.decide`,
:func:`mark_tied`; the refinement families re-decide it against their own error estimate of
that growth). Only the next point is compared: the branches born there may still part later
(e.g. one ending in self-contact, the other at a fold).

Mode names, relative to the first wrinkle pattern (``N`` waves over the width, from B1):
``sinusoidal`` (off the flat path), ``biot`` (a half cosine over the width off the flat path),
``period-doubling`` / ``-tripling`` / ``-quadrupling`` / ... (period 2, 3, 4, ... wavelengths
of the first pattern), ``anti-symmetric`` (surface profile odd about the mid-width, the crease
precursor).
"""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.continuation.engine import Branch, continuation, switch
from wrinkle.path.bilayer import CREASE, BilayerProblem
from wrinkle.path.follow import Steps, follow_stable_stretch
from wrinkle.path.patterns import PERIOD_NAMES, TIE_RTOL, Tie, mark_tied
from wrinkle.prestate import nominal_strain

logger = logging.getLogger(__name__)


@dataclass
class BifurcationRecord:
    label: str
    g_f: float
    eps_f: float
    eps_s: float
    kind: str
    mode: str
    waves: float
    branch: int
    on_observable_path: bool = True
    stable_branch: bool | None = None
    negative_before: int = 0
    negative_after: int = 0
    children: list = field(default_factory=list)
    skipped: list = field(default_factory=list)  # duplicate directions (mirror / copy)
    # a followed child that starts unstable (subcritical) and turns stable after a fold:
    # g_f of the fold and of the first stable point (None: supercritical or never stable)
    fold_g_f: float | None = None
    restabilises_g_f: float | None = None
    u: np.ndarray | None = field(default=None, repr=False)
    phi: np.ndarray | None = field(default=None, repr=False)

    def fate(self):
        """What the path meets at this point: ``{g_f, kind, mode, waves, outcome}`` with
        outcome ``stable branch`` (a stable child), ``jump`` (none, or a limit point) or
        ``not probed`` (the exploration ended here)."""
        if self.kind != "bifurcation":
            outcome = "jump"
        elif self.stable_branch is None:
            outcome = "not probed"
        else:
            outcome = "stable branch" if self.stable_branch else "jump"
        return {
            "g_f": self.g_f,
            "kind": self.kind,
            "mode": self.mode,
            "waves": self.waves,
            "outcome": outcome,
        }

    def to_dict(self):
        return {k: v for k, v in self.__dict__.items() if k not in ("u", "phi")}

    @classmethod
    def from_event(cls, prob, ev, label, branch, parent_waves, observable):
        """The record of a pinpointed event, its eigenmode named (:func:`mode_name`)."""
        name, waves = mode_name(prob, ev.null_vectors[0], parent_waves)
        return cls(
            label=label,
            g_f=ev.p,
            eps_f=nominal_strain(ev.p),
            eps_s=nominal_strain(prob.model.growth_ratio * ev.p),
            kind=ev.kind,
            mode=name,
            waves=waves,
            branch=branch,
            on_observable_path=observable,
            negative_before=ev.negative_before,
            negative_after=ev.negative_after,
            u=ev.u,
            phi=ev.null_vectors[0],
        )


@dataclass
class BranchRecord:
    id: int
    parent: int  # -1 for the flat path
    origin: str  # label of the bifurcation point it starts from ("" for the flat path)
    role: str  # "flat" | "observable" | "shifted copy" | "other child" | "crease-pathway" | "probe"
    branch: Branch
    runtime_s: float = 0.0

    @property
    def stop(self):
        return self.branch.stop


@dataclass
class Exploration:
    branches: list = field(default_factory=list)  # BranchRecord
    points: list = field(default_factory=list)  # BifurcationRecord
    observable: list = field(default_factory=list)  # (g_from, g_to, pattern)
    # the kept children's path before :func:`mark_tied` (a refinement family re-decides ties)
    observable_kept: list = field(default_factory=list)
    stop: str = ""
    # why the observable path ended (``stop``: why the exploration did, the crease pathway
    # beyond it where one ran)
    observable_stop: str = ""
    crease: bool = False
    runtime_s: float = 0.0
    # per point with two stable children: the two children's losses of stability, their
    # gap and fates (:class:`~wrinkle.path.patterns.Tie`, see the module docstring)
    ties: list = field(default_factory=list)


STABLE_TO_END = "stable to the end"


def mode_name(prob: BilayerProblem, phi, parent_waves):
    """Name an eigenmode from the harmonic content of its surface profile.

    ``c_m`` are the coefficients of ``cos(m pi X1/L)`` (``m/2`` waves). Off the flat path the
    dominant ``m`` names it (``m = 1``: Biot half cosine). On a wrinkled branch with ``M``
    half-waves the period of the eigenmode is set by the greatest common divisor ``d`` of the
    significant ``m`` (a 1-wave modulation of a 4-wave pattern shows up at 3 and 5 waves):
    ``M/d = 2`` period doubling, ``4`` quadrupling, ``3`` tripling; an odd ``d`` that does
    not divide ``M`` with a profile odd about the mid-width is ``anti-symmetric``.
    """
    m = prob.model
    u = prob.to_u(phi)
    x, w = m.surface_profile(u)
    mmax = max(8, (len(x) - 1) // 2)
    basis = np.cos(np.outer(x, np.arange(mmax + 1)) * math.pi / m.length)
    coef, *_ = np.linalg.lstsq(basis, w, rcond=None)
    amp = np.abs(coef)
    waves = 0.5 * int(np.argmax(amp))
    if parent_waves is None:
        return ("biot" if waves == 0.5 else "sinusoidal"), waves
    sig = [k for k in range(1, mmax + 1) if amp[k] > 0.25 * amp.max()]
    d = 0
    for k in sig:
        d = math.gcd(d, k)
    M = int(round(2 * parent_waves))
    rev = w[::-1]
    odd = np.linalg.norm(w - rev) > np.linalg.norm(w + rev)
    if (
        d
        and M % d == 0
        and M // d in PERIOD_NAMES
        and not (odd and d % 2 == 1 and M % 2 == 0 and M // d not in (2, 4))
    ):
        return PERIOD_NAMES[M // d], waves
    return ("anti-symmetric" if odd else f"{waves:g}-wave"), waves


def surface_amplitude(prob: BilayerProblem, x, g):
    m = prob.model
    _, w = m.surface_profile(prob.to_u(x) - m.flat_state(g))
    return float(0.5 * (w.max() - w.min()))


def explore(
    prob: BilayerProblem,
    g_start,
    g_end,
    max_depth=6,
    amp_step=0.02,
    max_steps=150,
    log=sys.stderr,
    crease_pathway=True,
    ds_factor=1.0,
    tie_rtol=TIE_RTOL,
    tie_states=False,
):
    """Observable path from ``g_start`` (flat) to ``g_end``, then (``crease_pathway``) the
    unstable pathway to the crease; at most ``max_depth`` bifurcation points are switched at.
    ``ds_factor`` scales every step-size setting (the path accuracy study varies it);
    ``tie_rtol``: see :meth:`Tie.decide`; ``tie_states``: where the other child of a tie meets
    a stable branch, that state is followed to the end of its stable stretch too (its stable
    range, the ``states`` of the tie's ``other`` fate: :func:`_state_ends`). Returns an
    :class:`Exploration`."""
    t_all = time.perf_counter()
    out = Exploration()

    # step lines on a terminal; in a job's log file only the bifurcation points (-v: both)
    step_level = logging.INFO if sys.stderr.isatty() else logging.DEBUG

    def progress(bid):
        def cb(i, pt):
            if log is not None and i % 5 == 0:
                logger.log(
                    step_level, f"  branch {bid} step {i:4d}  g_f = {pt.p:.6f}  neg = {pt.negative}"
                )

        return cb

    def follow(start_pt, prm, bid):
        return continuation(
            prob, start_pt.u, start_pt.p, prm, t0=start_pt.tangent, progress=progress(bid)
        )

    steps = Steps(g_start, g_end, ds_factor, amp_step, max_steps)
    t0 = time.perf_counter()
    br = continuation(
        prob, prob.to_x(prob.model.flat_state(g_start)), g_start, steps.flat(), progress=progress(0)
    )
    out.branches.append(BranchRecord(0, -1, "", "flat", br, time.perf_counter() - t0))
    cur, parent_waves, pattern, g_from, observable = 0, None, "flat", g_start, True
    past_antisymmetric = False
    pending = []  # (tie, other child's branch) waiting for the kept child's next point
    followed = {}  # id(child) -> its branch, where a child was followed before it is chosen

    def settle(fate):
        """The kept child's fate at its next point; the other child's is probed only where
        the kept one's was (not at the exploration's last point)."""
        for t, br_k in pending:
            t.kept = fate
            if fate is not None and fate["outcome"] != "not probed":
                t0 = time.perf_counter()
                t.other = _fate_at_loss(prob, br_k, parent_waves, steps, follow_states=tie_states)
                t.other_runtime_s = time.perf_counter() - t0
            t.choice = t.decide(tie_rtol)
        pending.clear()

    while True:
        br = out.branches[cur].branch
        if observable:
            ev = _loss_event(br)
        else:
            ev = next(
                (
                    e
                    for e in br.events
                    if e.kind == "bifurcation" and e.negative_after > e.negative_before
                ),
                None,
            )
            if past_antisymmetric:  # the crease branch: followed to its end, not switched
                ev = None
        if ev is None:
            settle(_stable_to_end() if observable else None)
            if observable:
                out.observable.append((g_from, float(br.points[-1].p), pattern))
            out.stop = br.stop
            out.crease = br.stop_kind == CREASE
            break
        rec = BifurcationRecord.from_event(
            prob, ev, f"B{len(out.points) + 1}", cur, parent_waves, observable
        )
        name, waves = rec.mode, rec.waves
        out.points.append(rec)
        if observable:
            out.observable.append((g_from, ev.p, pattern))
        if log is not None:
            logger.info(
                f"{rec.label}: g_f = {ev.p:.6f} ({ev.kind}, {name}, {waves:g} waves, "
                f"neg {ev.negative_before} -> {ev.negative_after}, "
                f"{'observable path' if observable else 'unstable pathway'})"
            )
        for t, _ in pending:
            t.decides = rec.label
        if ev.kind != "bifurcation" or len(out.points) >= max_depth:
            settle(rec.fate())
            out.stop = "limit point" if ev.kind != "bifurcation" else "max depth"
            break
        t0 = time.perf_counter()
        kids, sub = probe_children(prob, ev, waves, steps, observable)
        first_wrinkle = observable and parent_waves is None
        t_probe = (time.perf_counter() - t0) / max(1, len(kids))
        rec.skipped = list(kids.skipped)
        stable = [k for k in kids if len(k.points) > 1 and k.points[-1].stable]
        rec.stable_branch = bool(stable)
        settle(rec.fate())
        if observable and len(stable) > 1:
            # two distinct stable children: at B1 the half-wavelength-shifted copies, beyond it
            # the +-phi children (e.g. a doubled pattern shifted by one wavelength), which the
            # finite model's ends make distinct; the solver's sign must not pick the branch
            first, followed[id(first)], others = _first_to_destabilise(
                stable, sub, follow, len(out.branches)
            )
            g_first = _loss_of_stability(followed[id(first)])
            for _k, br_k, _t, g_k in others:
                both = math.isfinite(g_first) and math.isfinite(g_k)
                tie = Tie(
                    origin=rec.label,
                    origin_mode=rec.mode,
                    g_f=rec.g_f,
                    kept_loses_at=_finite_or_none(g_first),
                    other_loses_at=_finite_or_none(g_k),
                    gap=(g_k - g_first) / g_first if both else None,
                    tolerance=tie_rtol,
                )
                out.ties.append(tie)
                pending.append((tie, br_k))
            role, what = (
                ("shifted copy", "half-wavelength-shifted copy")
                if first_wrinkle
                else ("other child", f"the other stable child of {rec.label}")
            )
            for _k, br_k, t_k, g_k in others:
                nid = len(out.branches)
                out.branches.append(BranchRecord(nid, cur, rec.label, role, br_k, t_k))
                rec.children.append(nid)
                rec.skipped.append(
                    f"{what}, followed: stable to g_f = "
                    f"{g_k:.6f} (the observable path loses stability first; see the ties)"
                )
            drop = {id(k) for k, *_ in others}
            kids = [k for k in kids if id(k) not in drop]
            stable = [first]
        if observable and not stable:
            out.observable.append((ev.p, g_end, "unstable: jump"))
            observable = False
            out.observable_stop = f"no stable branch at {rec.label}: the observable path jumps"
            if not crease_pathway:
                _add_probes(out, kids, cur, rec, t_probe)
                out.stop = out.observable_stop
                break
        chosen = (
            stable[0]
            if (observable and stable)
            else next((k for k in kids if len(k.points) > 1), None)
        )
        if chosen is None:
            _add_probes(out, kids, cur, rec, t_probe)
            out.stop = f"no branch could be followed from {rec.label}"
            break
        _add_probes(out, [k for k in kids if k is not chosen], cur, rec, t_probe)
        past_antisymmetric = not observable and name == "anti-symmetric"
        sub.stop_at_instability = observable
        sub.stop_at_bifurcation = not observable and not past_antisymmetric
        t0 = time.perf_counter()
        nid = len(out.branches)
        nxt = followed.pop(id(chosen), None)
        if nxt is None:
            nxt = follow(chosen.points[-1], sub, nid)
            nxt.points = chosen.points[:-1] + nxt.points
            nxt.events = chosen.events + nxt.events
        if rec.stable_branch is False:
            rec.fold_g_f, rec.restabilises_g_f = restabilisation(nxt)
        role = "observable" if observable else "crease-pathway"
        out.branches.append(
            BranchRecord(nid, cur, rec.label, role, nxt, time.perf_counter() - t0 + t_probe)
        )
        rec.children.append(nid)
        cur = nid
        if parent_waves is None:  # modes are named relative to the first wrinkle pattern
            parent_waves = waves
        if observable:
            pattern, g_from = name, ev.p
    if out.crease and out.observable and out.observable[-1][2] == "unstable: jump":
        g0 = out.observable[-1][0]
        out.observable[-1] = (g0, g_end, "crease")
        out.observable_stop = out.stop  # the jump lands on the crease the pathway reached
    out.observable_stop = out.observable_stop or out.stop
    out.observable_kept = list(out.observable)
    out.observable = mark_tied(out.observable, out.ties, g_end)
    out.runtime_s = time.perf_counter() - t_all
    return out


def _loss_event(branch):
    """The branch's first event where it loses stability (no negative eigenvalue before, some
    after), or None."""
    return next((e for e in branch.events if e.destabilising), None)


def _loss_of_stability(branch):
    ev = _loss_event(branch)
    return math.inf if ev is None else ev.p


def _stable_to_end():
    return {"g_f": None, "kind": "none", "mode": None, "waves": None, "outcome": STABLE_TO_END}


def _finite_or_none(x):
    return float(x) if math.isfinite(x) else None


def _fate_at_loss(prob, branch, parent_waves, steps: Steps, follow_states=False):
    """The fate of a stable branch followed to its loss of stability
    (:meth:`BifurcationRecord.fate` of the point there, its children probed with
    :func:`probe_children` as the kept child's are); ``follow_states``: each stable child is
    followed on to its own loss of stability (``states``, :func:`_state_ends`)."""
    ev = _loss_event(branch)
    if ev is None:
        return _stable_to_end()
    rec = BifurcationRecord.from_event(prob, ev, "", -1, parent_waves, True)
    stable = []
    if ev.kind == "bifurcation":
        kids, _ = probe_children(prob, ev, rec.waves, steps, True)
        stable = [k for k in kids if len(k.points) > 1 and k.points[-1].stable]
        rec.stable_branch = bool(stable)
    fate = rec.fate()
    if follow_states and stable:
        fate["states"] = _state_ends(prob, stable, parent_waves, steps)
    return fate


def _state_ends(prob, stable, parent_waves, steps: Steps):
    """Each stable child (a state off the observable path) followed from its first probe
    steps to the end of its stable stretch (:func:`follow_stable_stretch`): at a loss of
    stability, that point's eigenmode named against ``parent_waves`` and its own children
    probed there (:func:`probe_children`: a stable one, or the state's end is a jump). Per
    child ``{g_f_from, g_f_to, mode, waves, kind, outcome, stop, runtime_s}``, ``g_f_to``
    None where it stays stable to the end of the span (``kind`` ``"none"``); ``kind`` and
    ``outcome`` ``"turn"`` where its branch turns back in ``g_f``, stable, at ``g_f_to`` (no
    mode: a family never extrapolates it as a loss of stability)."""
    out = []
    for k in stable:
        t0 = time.perf_counter()
        ev = next((e for e in k.events if e.destabilising), None)
        stop, end = "stability lost", None
        if ev is None:
            last = k.points[-1]
            end = follow_stable_stretch(prob, last.u, last.p, steps, t0=last.tangent)
            ev, stop = end.event, end.branch.stop
        name, waves, outcome, kind, g_to = None, None, STABLE_TO_END, "none", None
        if ev is not None:
            name, waves = mode_name(prob, ev.null_vectors[0], parent_waves)
            outcome, kind, g_to = "jump", ev.kind, float(ev.p)
        elif end is not None and end.kind == "turn":  # no mode: never extrapolated as a loss
            outcome, kind, g_to = "turn", "turn", end.g_f
        if ev is not None and ev.kind == "bifurcation":
            kids, _ = probe_children(prob, ev, waves, steps, True)
            if any(len(c.points) > 1 and c.points[-1].stable for c in kids):
                outcome = "stable branch"
        out.append(
            {
                "g_f_from": float(k.points[0].p),
                "g_f_to": g_to,
                "mode": name,
                "waves": waves,
                "kind": kind,
                "outcome": outcome,
                "stop": stop,
                "runtime_s": time.perf_counter() - t0,
            }
        )
    return out


def probe_children(prob, ev, waves, steps: Steps, observable):
    """The children of the bifurcation event ``ev`` probed for 3 steps each (``switch``), and
    the step settings a child is then followed with (:meth:`Steps.branch`: a first step of
    surface amplitude ~``amp_step``, ``waves`` the pattern the amplitude is measured against).
    Retried twice 5x closer to the point where no child converged. Returns
    ``(children, Params)``.

    Off the flat path the +-phi wrinkles of an integer wave number are the same periodic
    wrinkle shifted by half a wavelength (equal growth and energy), but the sliding ends admit
    different perturbations on each; beyond B1 the +-phi children (a doubled pattern and its
    copy shifted by one wavelength) differ on the finite model only at higher order in the
    amplitude, so at the first corrected point their growth and energy agree to rounding and
    "same growth and energy" is no test there. On the observable path (``observable``) only
    equal or mirrored states are skipped; on the crease pathway symmetric copies too."""
    per = abs(prob.surface_amplitude(ev.u + ev.null_vectors[0], ev.p, waves)) or 1.0
    sub = steps.branch(per, observable)
    eps = sub.ds
    for _ in range(3):  # no child converged: retry closer to the point
        kids = switch(
            prob, ev, sub, eps=eps, max_steps=3, energy=None if observable else _energy(prob)
        )
        if any(len(k.points) > 1 for k in kids):
            break
        eps, sub.ds = 0.2 * eps, 0.2 * sub.ds
    return kids, sub


def restabilisation(branch):
    """``(g_fold, g_stable)`` of a branch that leaves its bifurcation point unstable: the
    smallest g_f before its first stable point and that point's g_f; ``(None, None)`` if it
    starts stable or never turns stable. A subcritical pitchfork whose fold lies just below
    the point (g_stable - g_fold << g_f) is a near-degenerate one (cubic coefficient ~ 0):
    the jump lands next to the bifurcation point, on the restabilised part of the branch."""
    pts = branch.points
    if not pts or pts[0].negative == 0:
        return None, None
    k = next((i for i, q in enumerate(pts) if q.negative == 0), None)
    if k is None:
        return None, None
    return float(min(q.p for q in pts[: k + 1])), float(pts[k].p)


def _first_to_destabilise(stable, sub, follow, next_id):
    """Follow each stable child to its loss of stability. The one that loses it first is the
    physical wrinkle's (the infinite bilayer admits the perturbations of both copies); it is
    returned with its followed branch, the others as ``(child, branch, run time, g_f where it
    loses stability)``."""
    runs = []
    for j, k in enumerate(stable):
        t0 = time.perf_counter()
        br = follow(k.points[-1], sub, next_id + j)
        br.points = k.points[:-1] + br.points
        br.events = k.events + br.events
        runs.append((_loss_of_stability(br), j, br, time.perf_counter() - t0))
    runs.sort(key=lambda r: (r[0], r[1]))
    return stable[runs[0][1]], runs[0][2], [(stable[r[1]], r[2], r[3], r[0]) for r in runs[1:]]


def observable_path(
    prob, g_start, g_end, max_depth=4, amp_step=0.02, max_steps=150, log=sys.stderr
):
    """The observable path only (no crease pathway)."""
    return explore(prob, g_start, g_end, max_depth, amp_step, max_steps, log, crease_pathway=False)


def _energy(prob):
    return lambda x, g: prob.model.energy(prob.to_u(x), g)


def _add_probes(out, kids, parent, rec, t_probe):
    for k in kids:
        nid = len(out.branches)
        out.branches.append(BranchRecord(nid, parent, rec.label, "probe", k, t_probe))
        rec.children.append(nid)
