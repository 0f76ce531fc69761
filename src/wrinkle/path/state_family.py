"""The search's stable states followed on a refinement family (``wrinkle search-states``).

The search (:mod:`wrinkle.path.search`) finds states off the observable path on one mesh and
follows their stable stretches there (:func:`wrinkle.path.follow.stable_stretch`); nothing
says how much of a stretch is the mesh's. Here each state the search kept (``find_state_u``
of its dataset, at the growth ``find_state_g``) is carried to every member of a family by
:func:`transfer` (exact where the member's space contains the source's: a higher degree on
the same mesh; an interpolant otherwise), corrected there by Newton at that growth, and
followed both ways in ``g_f`` to the ends of its stable stretch (:func:`follow_state`), as
the search follows it: an end is a pinpointed loss of stability (``"limit"`` /
``"bifurcation"``) or a turn in ``g_f`` (``"turn"``, :mod:`wrinkle.path.follow`).

Where the corrected state is unstable (the stretch moved on this discretisation), the
nearest stable point along its branch, within a few steps each way, starts the stretch.
A member after the first starts from the previous member's state where that one found it
(``--seed``, :func:`member_run`): one degree up on the same mesh it is in the member's space,
so the two states differ by the discretisation only; the search's state where that fails.

Per state, :func:`study` extrapolates both ends over the members (Aitken, as the path's
points: :func:`wrinkle.refinement.study_family`) where the members found it stable with the
search's pattern and the two finest end it the same way; ``g_f_value`` is the value a row
checks: the extrapolated one, or for a two-member family (the production and its bar member,
``--family bar``) the production's own with ``error_bar = |g_p - g_(p-1)| / |g_p|``, as an
exploration's bars (:mod:`wrinkle.path.bars`). The state's verdict (stable
somewhere or not) counts where the two finest members agree, else ``unresolved``.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from wrinkle.continuation.engine import solve_at
from wrinkle.fe.families import CANONICAL, MEMBERS, family
from wrinkle.fe.transfer import transfer
from wrinkle.path.bars import relative
from wrinkle.path.convergence import Point, family_quantity
from wrinkle.path.family_dataset import member_dataset
from wrinkle.path.follow import KINDS, SEEK_STEPS, Steps, nearest_stable, stable_stretch
from wrinkle.path.patterns import UNRESOLVED

logger = logging.getLogger(__name__)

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

    def newton(gr):
        return solve_at(prob, x, gr)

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
    ``pattern``) and followed both ways to the ends of its stable stretch
    (:func:`wrinkle.path.follow.stable_stretch`):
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
    steps = Steps(*span)
    if fac.negative:
        q = nearest_stable(prob, x, g, steps)
        if q is None:
            out.update(why=f"unstable at {g:.6g}, no stable point within {SEEK_STEPS} steps")
            out["runtime_s"] = time.perf_counter() - t0
            return out
        x, g = q.u, q.p
    start = (float(g), np.array(x, float))
    st = stable_stretch(prob, x, g, steps)
    if not st.points:
        out.update(why=f"the stable state at {g:.6g} came back unstable where re-corrected")
        out["runtime_s"] = time.perf_counter() - t0
        return out
    lo, hi = st.low, st.high
    # named away from a turn: a state born at a pitchfork has a modulation growing from 0
    # there, and a stretch of 1e-3 of g_f (Fig 9's quintupling on level 3 at p = 5) is too
    # short for it to show at its middle (its troughs read 3+2 there)
    pts = st.points
    at = pts[-1] if lo.kind == "turn" else pts[0] if hi.kind == "turn" else pts[len(pts) // 2]
    d, blocks = dents(prob, at.u, at.p, wavelength or prob.model.wavelength)
    out.update(
        found=True,
        g_f_from=lo.g_f,
        g_f_to=hi.g_f,
        g_f_from_resolution=None if math.isnan(lo.resolution) else lo.resolution,
        g_f_to_resolution=None if math.isnan(hi.resolution) else hi.resolution,
        from_kind=lo.kind,
        to_kind=hi.kind,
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
                # the search's continuation step at each end: its ends' resolution (its
                # stretch is the last stable steps, not pinpointed ends)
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
    stretch per member, extrapolated (:func:`wrinkle.path.convergence.family_quantity`) where
    every member found it stable with the search's pattern and the two finest end it the same
    way (``kinds_agree``; ``g_f_value`` +- ``error_bar``, see the module docstring), with the
    verdict of :func:`_stable_verdict`. JSON-ready."""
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
            q["g_f_value"] = q["g_f_extrapolated"]
            if agree and len(fam) == 2:  # a pair: the finer's value, their difference its bar
                q.update(g_f_value=q["g_f"][1], error_bar=relative(*q["g_f"]))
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
