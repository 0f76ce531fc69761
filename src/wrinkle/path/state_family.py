"""The search's stable states followed on a refinement family (``wrinkle search-states``).

The search (:mod:`wrinkle.path.search`) finds states off the observable path on one mesh and
gives their stable stretches from its continuation steps, on that mesh only: an end is the
last stable point before an unstable one, not pinpointed, and nothing says how much of the
stretch is the mesh's. Here each state the search kept (``find_state_u`` of its dataset, at
the growth ``find_state_g``) is carried to every member of a family by :func:`transfer`
(exact where the member's space contains the source's: a higher degree on the same mesh; an
interpolant otherwise), corrected there by Newton at that growth, and followed both ways in
``g_f`` to the ends of its stable stretch (:func:`follow_state`). An end is

- ``"limit"`` / ``"bifurcation"``: an eigenvalue of the tangent stiffness turns negative
  there (inertia), the point pinpointed by the continuation engine;
- ``"turn"``: the branch turns back in ``g_f`` while staying stable. That is a branch born at
  a supercritical pitchfork of another state, followed through the pitchfork onto its mirror
  image, where ``g_f(s)`` has a minimum (no eigenvalue crosses zero). The vertex of the
  parabola through the three points around the turn locates it. By symmetry ``g_f(s)`` is
  even in ``s`` about the pitchfork, so the vertex is off by O(ds^4).

Where the corrected state is unstable (the stretch moved on this discretisation), the
nearest stable point along its branch, within a few steps each way, starts the stretch.
A member after the first starts from the previous member's state where that one found it
(``--seed``, :func:`member_run`): one degree up on the same mesh it is in the member's space,
so the two states differ by the discretisation only; the search's state where that fails.

Per state, :func:`study` extrapolates both ends over the members (Aitken, as the path's
points: :func:`wrinkle.refinement.study_family`) where the members found it stable with the
search's pattern and the two finest end it the same way. The state's verdict (stable
somewhere or not) counts where the two finest members agree, else ``unresolved``.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from wrinkle.continuation.engine import Params, continuation, correct
from wrinkle.fe.families import CANONICAL, MEMBERS, family
from wrinkle.fe.transfer import transfer
from wrinkle.path.convergence import Point, family_quantity
from wrinkle.path.family_dataset import member_dataset
from wrinkle.path.patterns import UNRESOLVED

logger = logging.getLogger(__name__)

#: the ends a stretch can have that locate a point (not "parameter limit" / "step budget")
KINDS = ("limit", "bifurcation", "turn")

#: steps each way along an unstable state's branch in search of a stable point
SEEK_STEPS = 30
#: steps each way along the stable stretch (the continuation stops at its loss of stability),
#: taken in chunks (:func:`_follow`)
FOLLOW_STEPS = 150
CHUNK_STEPS = 15


def _params(span, max_steps, stop_at_instability, detect=True):
    g0, g1 = span
    w = g1 - g0
    # on a wrinkled branch the arclength is dominated by g_f; the stretches can be 1e-3 of
    # the span wide, so the first step is well inside one
    return Params(
        ds=2e-4 * w,
        ds_max=0.01 * w,
        ds_min=1e-12,
        p_min=g0,
        p_max=g1,
        max_steps=max_steps,
        stop_at_instability=stop_at_instability,
        detect=detect,
    )


def _arclength(prob, pts):
    s = [0.0]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        du = b.u - a.u
        s.append(s[-1] + math.sqrt(prob.inner(du, du) + (b.p - a.p) ** 2))
    return np.array(s)


def _turn(prob, pts):
    """The first turn of ``g_f`` along the points (index ``j`` of the extreme point) and the
    vertex of the parabola ``g_f(s)`` through points ``j - 1, j, j + 1``; None if none."""
    p = np.array([q.p for q in pts])
    d = np.diff(p)
    j = next((i for i in range(1, len(d)) if d[i - 1] * d[i] < 0), None)
    if j is None:
        return None
    s = _arclength(prob, pts[j - 1 : j + 2])
    a, b, c = np.polyfit(s, p[j - 1 : j + 2], 2)
    return j, float(c - b * b / (4 * a)) if a != 0 else float(p[j])


def _vertex(s, g):
    """Vertex ``g_f`` of the least-squares parabola ``g_f(s)`` through the points and its
    standard error from the fit's covariance (``nan`` through three points, which fit
    exactly): ``v = c0 - c1^2 / (4 c2)``, ``dv = (c1^2 / (4 c2^2), -c1 / (2 c2), 1)``;
    ``(nan, nan)`` for a straight line (no vertex)."""
    if len(s) > 3:
        c, cov = np.polyfit(s, g, 2, cov=True)
    else:
        c, cov = np.polyfit(s, g, 2), None
    c2, c1, c0 = c
    if c2 == 0:
        return math.nan, math.nan
    v = c0 - c1 * c1 / (4 * c2)
    if cov is None:
        return float(v), math.nan
    dv = np.array([c1 * c1 / (4 * c2 * c2), -c1 / (2 * c2), 1.0])
    return float(v), float(math.sqrt(max(0.0, dv @ cov @ dv)))


def _refined_turn(prob, pts, j, vertex):
    """:func:`_turn`'s vertex again from steps of an eighth of the bracket
    ``[s_{j-1}, s_{j+1}]``: the least-squares parabola ``g_f(s)`` through them, with its
    standard error (:func:`_vertex`); ``(vertex, nan)`` where the refinement fails. A parabola
    through the first, long steps (up to 1 % of the span) is off by up to 1e-5 of g_f. Steps
    much shorter than an eighth do not help: at a pitchfork the tangent stiffness is nearly
    singular along the branch, so the corrector's residual tolerance leaves the points'
    growth uncertain there (1e-6 to 2e-5 of g_f in the test of tests/test_state_family.py,
    depending on the CPU's rounding), and more, shorter steps only sample that noise: the
    standard error says how far the vertex is resolved."""
    a = pts[j - 1]
    s = _arclength(prob, pts[j - 1 : j + 2])
    h = (s[2] - s[0]) / 8
    prm = Params(ds=h, ds_max=h, ds_min=1e-3 * h, detect=False, max_steps=10)
    try:
        br = continuation(prob, a.u, a.p, prm, t0=a.tangent)
    except RuntimeError:
        return vertex, math.nan
    pp = np.array([q.p for q in br.points])
    ss = _arclength(prob, br.points)
    if len(pp) < 5 or _turn(prob, br.points) is None:
        return vertex, math.nan
    v, err = _vertex(ss, pp)
    return (v, err) if math.isfinite(v) else (vertex, math.nan)


def stretch_end(prob, br):
    """Where the stable stretch of ``br`` (followed from a stable point with
    ``stop_at_instability``) ends: ``(g_f or None, kind, resolution)``, kind ``"limit"`` /
    ``"bifurcation"`` (pinpointed loss of stability, resolution ``nan``: the pinpointing's
    tolerance), ``"turn"`` (:func:`_turn`, stable on both sides, resolution the vertex's
    standard error, :func:`_refined_turn`), or the branch's stop reason with None (the end was
    not reached)."""
    ev = next((e for e in br.events if e.destabilising), None)
    stable = br.points if ev is None else br.points[: ev.index + 1]
    turn = _turn(prob, stable)
    if turn is not None and (ev is None or turn[0] < ev.index):
        vertex, resolution = _refined_turn(prob, stable, *turn)
        return vertex, "turn", resolution
    if ev is not None:
        return float(ev.p), ev.kind, math.nan
    return None, br.stop, math.nan


def _follow(prob, x, g, span, direction):
    """The stable stretch through ``(x, g)`` in ``direction``, in chunks of
    :data:`CHUNK_STEPS` steps up to :data:`FOLLOW_STEPS`, ending at the first chunk that
    reaches the stretch's end (a loss of stability, a turn, a limit of the span): a turn
    followed on would trace the mirror image's stretch as well."""
    from wrinkle.continuation.engine import Branch

    prm = _params(span, CHUNK_STEPS, True)
    br = continuation(prob, x, g, prm, direction=direction)
    out = Branch(points=list(br.points), events=list(br.events), stop=br.stop)
    while (
        out.stop == "step budget"
        and len(out.points) <= FOLLOW_STEPS
        and _turn(prob, out.points) is None
    ):
        last = out.points[-1]
        br = continuation(prob, last.u, last.p, prm, t0=last.tangent)
        for ev in br.events:
            ev.index += len(out.points) - 1
        out.points += br.points[1:]
        out.events += br.events
        out.stop = br.stop
    return out


def _nearest_stable(prob, x, g, span):
    """The stable point nearest ``(x, g)`` along its branch (within :data:`SEEK_STEPS` each
    way, the nearer in ``g_f``), or None."""
    best = None
    for direction in (-1.0, 1.0):
        try:
            # each point's inertia is known without pinpointing its changes
            prm = _params(span, SEEK_STEPS, False, detect=False)
            br = continuation(prob, x, g, prm, direction=direction)
        except RuntimeError:
            continue
        q = next((q for q in br.points if q.stable), None)
        if q is not None and (best is None or abs(q.p - g) < abs(best.p - g)):
            best = q
    return best


#: relative offsets of the growths a transferred state is corrected at, in turn, where Newton
#: at its own growth fails or lands on another pattern: the state need not exist there on
#: this discretisation (Fig 9's quintupling at L = 5 L_crw is born 1.6e-4 above the level-4
#: search's g* on level 3 at p = 3)
LADDER = (0.0, 1e-4, -1e-4, 3e-4, -3e-4, 1e-3, -1e-3, 3e-3, -3e-3, 1e-2, -1e-2)


def _pattern(prob, x, g, wavelength):
    from wrinkle.path.patterns import block_name, dents

    return block_name(dents(prob, x, g, wavelength or prob.model.wavelength)[1])


def _homotopy(prob, x, g):
    """The Newton homotopy ``R(y, g) - delta R(x, g) = 0`` from ``y = x`` at ``delta = 1``
    followed to ``delta = 0`` (:func:`wrinkle.path.search.remove_imperfection`): the
    equilibrium the interpolant deforms into, where Newton from it wanders off or fails
    (a transfer from another mesh starts 1e-3 of ``|dR/dg|`` off equilibrium); None if
    ``delta`` turns back first."""
    from wrinkle.path.search import remove_imperfection

    y, _ = remove_imperfection(prob, np.array(prob.residual(x, g), float), 1.0, g, x)
    if y is None:
        return None
    return y, g, 0, prob.factorise(prob.jacobian(y, g)), None


def _corrected(prob, x, g, pattern=None, wavelength=None):
    """An equilibrium from ``x`` at the growths ``g (1 + LADDER)`` in turn, by Newton and, at
    ``g`` itself where Newton fails or lands on another pattern, by :func:`_homotopy`: the
    first one of
    ``pattern`` (any, without one), else the first one found; the engine's ``correct``
    result ``(x, g, iterations, factorisation, _)`` or None."""
    e_p = np.append(np.zeros(len(x)), 1.0)

    def newton(gr):
        return correct(prob, x, gr, e_p, Params(newton_maxit=25))

    def homotopy(gr):
        return _homotopy(prob, x, gr)

    first = None
    for r in LADDER:
        # the homotopy (a continuation, 5-20 factorisations) at the search's own growth only
        for solve in (newton, homotopy) if r == 0 else (newton,):
            try:
                got = solve(g * (1.0 + r))
            except RuntimeError:
                got = None
            if got is None:
                continue
            if pattern is None or _pattern(prob, got[0], got[1], wavelength) == pattern:
                return got
            first = first or got
    return first


def follow_state(prob, x, g, span, wavelength=None, pattern=None, keep=False):
    """A state ``x`` near equilibrium at ``g_f = g`` (e.g. :func:`transfer`\\ ed) corrected there
    (:func:`_corrected`: nearby growths where that fails or lands on another pattern than
    ``pattern``) and followed both ways to the ends of its stable stretch (:func:`stretch_end`):
    ``{found, negative_at_g, g_f_from, g_f_to, g_f_from_resolution, g_f_to_resolution,
    from_kind, to_kind, pattern, dents, runtime_s}`` (a resolution: a turn's standard error,
    None for a pinpointed end); ``pattern``: the state's building blocks at the stretch's end
    away from a turn, else its middle (:func:`wrinkle.path.patterns.block_name`);
    ``g_f_corrected``: the growth Newton converged at. ``found`` False: no equilibrium from
    ``x`` near ``g`` (``why``), or no stable point near it. ``keep``: also ``kept = (g_f, x)``,
    the stable point the follow started from (the corrected state, or the stable point nearest
    it), which seeds the next member (:func:`member_run`): the search's growth stays the anchor
    along the chain, inside every member's stretch where the stretches shrink with p (the middle
    of the 3+2's at L = 5 on p = 3, 0.166, lies beyond p = 4's end, 0.160)."""
    from wrinkle.path.patterns import block_name, dents

    t0 = time.perf_counter()
    out = {
        "found": False,
        "why": "",
        "negative_at_g": None,
        "g_f_from": None,
        "g_f_to": None,
        "g_f_from_resolution": None,
        "g_f_to_resolution": None,
        "from_kind": None,
        "to_kind": None,
        "pattern": None,
        "dents": [],
        "g_f_corrected": None,
    }
    got = _corrected(prob, np.asarray(x, float), g, pattern, wavelength)
    if got is None:
        out["why"] = f"Newton did not converge within {LADDER[-1]:.0%} of g_f = {g:.6g}"
        out["runtime_s"] = time.perf_counter() - t0
        return out
    x, g, _, fac, _ = got
    out["g_f_corrected"] = g
    out["negative_at_g"] = int(fac.negative)
    if fac.negative:
        q = _nearest_stable(prob, x, g, span)
        if q is None:
            out.update(why=f"unstable at {g:.6g}, no stable point within {SEEK_STEPS} steps")
            out["runtime_s"] = time.perf_counter() - t0
            return out
        x, g = q.u, q.p
    start = (float(g), np.array(x, float))
    ends, pts = [], []
    for direction in (-1.0, 1.0):
        br = _follow(prob, x, g, span, direction)
        ends.append(stretch_end(prob, br))
        pts += [q for q in br.points if q.stable]
    (lo, lo_kind, lo_res), (hi, hi_kind, hi_res) = ends
    # named away from a turn: a state born at a pitchfork has a modulation growing from 0
    # there, and a stretch of 1e-3 of g_f (Fig 9's quintupling on level 3 at p = 5) is too
    # short for it to show at its middle (its troughs read 3+2 there)
    pts.sort(key=lambda q: q.p)
    at = pts[-1] if lo_kind == "turn" else pts[0] if hi_kind == "turn" else pts[len(pts) // 2]
    d, blocks = dents(prob, at.u, at.p, wavelength or prob.model.wavelength)
    out.update(
        found=True,
        g_f_from=lo,
        g_f_to=hi,
        g_f_from_resolution=None if math.isnan(lo_res) else lo_res,
        g_f_to_resolution=None if math.isnan(hi_res) else hi_res,
        from_kind=lo_kind,
        to_kind=hi_kind,
        pattern=block_name(blocks),
        dents=[round(v, 3) for v in d],
        runtime_s=time.perf_counter() - t0,
    )
    if keep:
        out["kept"] = start
    return out


def kept_states(ds):
    """The states a search dataset kept (:func:`wrinkle.path.search.saved_state`):
    ``[{find, shape, method, pattern, g, g_f_from, g_f_to, search_step_from, search_step_to,
    U}]`` with the grid
    (``node_x``, ``node_y``, ``degree``) they are on."""
    if "find_state_u" not in ds:
        raise ValueError(
            "--states: the search dataset keeps no states (written before find_state_u)"
        )
    out = []
    which = np.asarray(ds.stretch_find.values) if "stretch_find" in ds else np.zeros(0, int)
    for k in range(ds.sizes["find"]):
        g = float(ds.find_state_g[k])
        if not math.isfinite(g):
            continue
        st = np.sort(np.asarray(ds.stretch_g_f.values)[which == k]) if which.size else []
        out.append(
            {
                "find": k,
                "shape": str(ds.find_shape[k].values),
                "method": str(ds.find_method[k].values),
                "pattern": str(ds.find_stable_pattern[k].values),
                "g": g,
                "g_f_from": float(ds.find_g_from[k]),
                "g_f_to": float(ds.find_g_to[k]),
                # why the search's stretch ends there ("stability lost", "restabilised": an
                # end; "", "step budget", "parameter limit": its follow stopped first)
                "search_ends": str(ds.find_ends[k].values).split(" / "),
                # the search's continuation step at each end: its ends' resolution
                "search_step_from": float(st[1] - st[0]) if len(st) > 1 else None,
                "search_step_to": float(st[-1] - st[-2]) if len(st) > 1 else None,
                "U": np.asarray(ds.find_state_u[k].values),
            }
        )
    grid = {
        "node_x": np.asarray(ds.node_x.values),
        "node_y": np.asarray(ds.node_y.values),
        "degree": int(ds.find_state_u.attrs["element_degree"]),
    }
    return out, grid


def seed_states(ds, states):
    """The states a member run kept (:func:`member_dataset`) as seeds for the next member:
    ``({find: (g, U)}, grid)``, checked to be of the search whose ``states``
    (:func:`kept_states`) the run follows (one line naming ``--seed`` otherwise)."""
    if "state_u" not in ds or "find" not in ds.coords:
        raise ValueError("--seed: not a member run's states (wrinkle search-states --member --out)")
    ours = {s["find"]: s["pattern"] for s in states}
    finds = [int(k) for k in ds.find.values]
    patterns = [str(v) for v in ds.pattern.values]
    if any(ours.get(k) != pat for k, pat in zip(finds, patterns, strict=True)):
        raise ValueError(f"--seed: its states are not the search's ({ds.attrs.get('source')})")
    seeds = {
        k: (float(ds.state_g[n]), np.asarray(ds.state_u[n].values)) for n, k in enumerate(finds)
    }
    grid = {
        "node_x": np.asarray(ds.node_x.values),
        "node_y": np.asarray(ds.node_y.values),
        "degree": int(ds.state_u.attrs["element_degree"]),
    }
    return seeds, grid


def _starts(s, grid, seeds, seed_grid):
    """Where a state's follow on a member starts, in turn: the previous member's state (a
    seed, exact on the same mesh one degree up), then the search's."""
    if s["find"] in seeds:
        g, U = seeds[s["find"]]
        yield "seed", U, g, seed_grid
    yield "search", s["U"], s["g"], grid


def member_run(point: Point, label: str, states_path, seed_path=None, out=None) -> dict:
    """Every kept state of the search dataset ``states_path`` followed on member ``label``
    (:func:`follow_state`), JSON-ready (one job each; combined by :func:`study`). With
    ``seed_path`` (the previous member's ``out``: :func:`member_dataset`) a state starts from
    the previous member's where that one found it with the search's pattern (the search's
    state where that fails): one degree up on the same mesh the previous member's field is
    in the space, so Newton starts from a state that differs by the discretisation only, not
    by a transfer from the search's mesh. ``out``: write this member's states there."""
    from dataclasses import asdict

    from wrinkle import io
    from wrinkle.io import open_dataset
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.span import growth_span

    if label not in MEMBERS:
        raise ValueError(f"--member: unknown member {label!r} (known: {', '.join(MEMBERS)})")
    label = CANONICAL[label]
    mem = MEMBERS[label]
    with open_dataset(states_path) as ds:
        states, grid = kept_states(ds)
        source = {
            "path": str(states_path),
            "mesh_level": ds.attrs.get("mesh_level"),
            "degree": grid["degree"],
            "dofs": ds.attrs.get("dofs"),
        }
    seeds, seed_grid = {}, None
    if seed_path is not None:
        with open_dataset(seed_path) as ds:
            seeds, seed_grid = seed_states(ds, states)
        source["seed"] = str(seed_path)
    loc, _, model, prob = exploration_problem(
        point.bilayer, point.width_over_lcrw, point.depth_over_lcrw, mem.level, mem.degree
    )
    span = growth_span(loc.g_f, point.growth_max_factor, point.growth_max)
    t0 = time.perf_counter()
    followed, kept = [], {}
    for s in states:
        tried = []
        for start, U, g, gr in _starts(s, grid, seeds, seed_grid):
            x = prob.to_x(transfer(U, gr["node_x"], gr["node_y"], gr["degree"], model))
            r = follow_state(prob, x, g, span, pattern=s["pattern"], keep=True)
            r["start"] = start
            tried.append(r)
            if r["found"] and r["pattern"] == s["pattern"]:
                break
        # the first start that found the search's pattern, else the first that found a state
        r = next(
            (t for t in tried if t["found"] and t["pattern"] == s["pattern"]),
            next((t for t in tried if t["found"]), tried[0]),
        )
        r["starts_tried"] = [t["start"] for t in tried]
        state = r.pop("kept", None)
        for t in tried:
            t.pop("kept", None)
        if r["found"] and r["pattern"] == s["pattern"]:
            kept[s["find"]] = state
        followed.append({k: v for k, v in s.items() if k != "U"} | {"member": r})
        logger.info(
            f"{label} {s['pattern']} ({s['shape']}, from the {r['start']}): "
            + (
                f"{r['pattern']} stable {r['g_f_from']} ({r['from_kind']}) to {r['g_f_to']} "
                f"({r['to_kind']})"
                if r["found"]
                else r["why"]
            )
            + f", {sum(t['runtime_s'] for t in tried):.0f} s"
        )
    member = mem.to_dict()
    del member["value"]
    run = {
        "member": member,
        "point": asdict(point),
        "source": source,
        "dofs": model.ndof,
        "runtime_s": time.perf_counter() - t0,
        "states": followed,
    }
    if out is not None:
        io.write_dataset(member_dataset(run, kept, model, prob), out, runtime_s=run["runtime_s"])
    return run


def _stable_verdict(found):
    """The two finest members' verdict on a state: ``stable`` where both found it stable
    somewhere with the search's pattern, else ``unresolved``: a state not found from the
    transferred one (Newton or the homotopy landing on another state, or none) is not shown
    absent."""
    return "stable" if all(found[-2:]) and len(found) >= 2 else UNRESOLVED


def study(point: Point, family_name, runs) -> dict:
    """Per kept state (matched over the members by its find), both ends of its stable
    stretch per member, extrapolated (:func:`wrinkle.path.convergence.family_quantity`) where every
    member found it stable with the search's pattern and the two finest end it the same way
    (``kinds_agree``), with the verdict of :func:`_stable_verdict`. JSON-ready."""
    what, fam = family(family_name)
    labels = [r["member"]["label"] for r in runs]
    want = [CANONICAL.get(m.label, m.label) for m in fam]
    if labels != want:
        raise ValueError(
            f"--members: the family's members are {', '.join(want)} in this order, "
            f"got {', '.join(labels)}"
        )
    sources = {r["source"]["path"] for r in runs}
    n = {len(r["states"]) for r in runs}
    if len(n) != 1:
        raise ValueError(f"--members: the runs followed different states ({sorted(sources)})")
    out = []
    for k in range(n.pop()):
        per = [r["states"][k] for r in runs]
        s = per[0]
        ms = [p["member"] for p in per]
        same = [m["found"] and m["pattern"] == s["pattern"] for m in ms]
        row = {
            "find": s["find"],
            "shape": s["shape"],
            "method": s["method"],
            "pattern": s["pattern"],
            "search_g_f_from": s["g_f_from"],
            "search_g_f_to": s["g_f_to"],
            "search_step_from": s.get("search_step_from"),
            "search_step_to": s.get("search_step_to"),
            "search_ends": s.get("search_ends"),
            "found": [m["found"] for m in ms],
            "member_pattern": [m["pattern"] for m in ms],
            # where each member's follow started: the previous member's state or the search's
            "member_start": [m.get("start", "search") for m in ms],
            "negative_at_g": [m["negative_at_g"] for m in ms],
            "verdict": _stable_verdict(same),
        }
        for end in ("from", "to"):
            kinds = [m[f"{end}_kind"] for m in ms]
            vals = [{"g": m[f"g_f_{end}"]} if ok else None for m, ok in zip(ms, same, strict=True)]
            q = family_quantity(f"{s['pattern']} {end}", vals, fam, runs, "g")
            agree = all(same) and kinds[-1] == kinds[-2] and kinds[-1] in KINDS
            if not agree:
                q.update(g_f_extrapolated=None, error_bar=None, observed_order=None)
                q.update(contraction=None, asymptotic=False)
            row[end] = {"kind": kinds, "kinds_agree": agree, **q}
        out.append(row)
    return {
        "mu_ratio": point.mu_ratio,
        "growth_ratio": point.growth_ratio,
        "width_over_lcrw": point.width_over_lcrw,
        "family": family_name,
        "refines": what,
        "source": runs[0]["source"],
        "members": [
            {**m.to_dict(), "dofs": r["dofs"], "runtime_s": r["runtime_s"]}
            for m, r in zip(fam, runs, strict=True)
        ],
        "states": out,
        "runtime_s": sum(r["runtime_s"] for r in runs),
    }
