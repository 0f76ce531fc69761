"""Rows of Fig 9 (mu_f/mu_s = 10, r_g = 2.5, L = 5, 6, 7 L_crw): the paper's stable
n-tupling patterns on or off the loading path, the loading path on other meshes, modal
nudging, and what the dent-layout search found."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wrinkle.path.bars import BAR_TARGET
from wrinkle.path.follow import KINDS
from wrinkle.path.patterns import PAST_TURN, PERIOD_NAMES, TIED, ties_of
from wrinkle.verify import pair
from wrinkle.verify.path import CONVERGENCE_TOL, load_summary, num_str, tied_points
from wrinkle.verify.report import (
    DIFFERS,
    FAMILY_MEMBERS,
    NOT_REPRODUCED,
    PAIR_MEMBERS,
    REPRODUCED,
    UNRESOLVED,
    Row,
    by_family_verdict,
    by_verdict,
    family_decided,
    yes_no,
)


def off_path_only(d, rel=1e-3):
    """The search's stable states without those whose stable stretch is an interval of the
    observable path (a state unstable at g* whose branch restabilises where the observable
    path runs, e.g. the doubling branch between B2 and B3)."""
    obs = sorted(p["g_f"] for p in d["bifurcation_points"] if p["on_observable_path"])
    spans = list(zip(obs[:-1], obs[1:], strict=True))

    def on_path(s):
        return not s.get("stable_at_g_star", True) and any(
            abs(s["g_f_from"] - a) <= rel * a and abs(s["g_f_to"] - b) <= rel * b for a, b in spans
        )

    return [s for s in d["stable_off_observable_path"] if not on_path(s)]


def aimed_at(shape, width):
    """The pattern a search's dent layout aims at (:func:`wrinkle.path.patterns.block_name` of
    its blocks, a dent's distance to a sliding end counted twice): ``"dents every 5 at 2.5"``
    in a model of 5 wavelengths -> ``"period-quintupling"``."""
    from wrinkle.path.patterns import block_name

    pos = [float(v) for v in shape.split(" at ")[1].split(",")]
    return block_name([2 * pos[0], *np.diff(pos), 2 * (width - pos[-1])])


def by_homotopy(f):
    """A search state found by the imperfection homotopy (a dent layout, or past the turn
    of one's stretch), not by deflation."""
    return f.get("method", "homotopy") == "homotopy"


def by_layout(f):
    """A search state of a dent layout (not one past a turn: it has no layout)."""
    return by_homotopy(f) and not f["shape"].startswith(PAST_TURN)


def aimed_outcomes(d, name, width):
    """What the search states from the dent layouts aimed at ``name`` turned into."""
    return [
        f"{f['shape']} -> "
        + (
            f"no perfect state (homotopy ends at delta {f['homotopy_fold_delta']:.2g})"
            if f["homotopy_fold_delta"] is not None
            else f"{f['pattern'] or 'none'} (neg {f['negative']} at g*"
            + (f", same as {f['same_as']})" if f["same_as"] else ")")
        )
        for f in d.get("search", [])
        if by_layout(f) and aimed_at(f["shape"], width) == name
    ]


def why_not_stable(d, name, width):
    """The loading path's points after B1, the search states of that name and what the dent
    layouts aimed at it gave."""
    pts = [
        f"{p['label']} {p['g_f']:.4f} {p['mode']} ({p['waves']:g} waves, branch "
        f"{'stable' if p['stable_branch'] else 'unstable'})"
        for p in d["bifurcation_points"][1:]
        if p["on_observable_path"] and p["kind"] == "bifurcation"
    ]
    named = [
        f"{f['shape']} (neg {f['negative']} at g*)"
        for f in d.get("search", [])
        if f["pattern"] == name and f["homotopy_fold_delta"] is None
    ]
    aimed = aimed_outcomes(d, name, width)
    return (
        f"loading path {', '.join(pts) or 'without further points'}; search states "
        f"named so: {', '.join(named) or 'none'}"
        + (f"; aimed at it: {', '.join(aimed)}" if aimed else "")
    )


def loading_path(d):
    """The stable patterns of a run's loading path (its observable bifurcation points whose
    branch is stable, in order, up to the first point whose verdict hangs on a near-tie of two
    children, :func:`wrinkle.verify.path.tied_points`) and whether one follows period
    doubling (:data:`TIED` where that is not decided before the tie)."""
    tied = tied_points(d)
    pats = [
        p["mode"]
        for p in d["bifurcation_points"]
        if p["on_observable_path"]
        and p["kind"] == "bifurcation"
        and p["stable_branch"]
        and p["label"] not in tied
    ]
    after = "period-doubling" in pats[:-1]
    return pats, TIED if (tied and not after) else after


def one_hump(d, n):
    """A stable branch of the one-hump modulation of ``n`` waves (anti-symmetric at
    n -+ 1/2 waves) born on the loading path: the paper's period n-tupling at L = n L_crw."""
    return any(
        p["mode"] == "anti-symmetric"
        and abs(abs(p["waves"] - n) - 0.5) < 1e-9
        and p["stable_branch"]
        for p in d["bifurcation_points"]
    )


def tie_states(d, name):
    """The stable branches of pattern ``name`` that the other child of a point with two
    stable children meets at its own loss of stability (the run's ties, probed as the loading
    path's points are): ``["B1 other child: period-quintupling at 0.1553, stable branch"]``."""
    return [
        f"{t.origin} other child: {name} at {t.other['g_f']:.4f}, stable branch"
        for t in ties_of(d)
        if t.other and t.other["mode"] == name and t.other["outcome"] == "stable branch"
    ]


def search_verdict(name, c):
    """What a search finds for the states named ``name``: True if one is stable (at g* or
    where its branch restabilises), False if all are unstable, None without such a state;
    and the notes."""
    verdict, notes = None, []
    for f in c.get("search", []):
        if f["pattern"] != name or f["homotopy_fold_delta"] is not None:
            continue
        if f["negative"] == 0 or f.get("stable_pattern"):
            verdict = True
            notes.append(
                f"{f['shape']}: neg {f['negative']} at g*, stable "
                f"{f['g_f_from']:.4f}-{f['g_f_to']:.4f}"
            )
        else:
            verdict = bool(verdict)
            notes.append(f"{f['shape']}: neg {f['negative']} at g*")
    return verdict, notes


def methods(f):
    """The searches that found a state: ``"homotopy"``, ``"deflation"`` or both."""
    m = f.get("method", "homotopy")
    return f"{m} + {f['also_found_by']}" if f.get("also_found_by") else m


def _costs(d):
    """The run time of each search (s), as the run reports it."""
    parts = []
    for key in ("homotopy", "deflation"):
        t = d.get(f"{key}_runtime_s")
        if t is not None and np.isfinite(t):
            parts.append(f"{key} {t:.0f} s")
    if d.get("deflation_searches"):
        parts[-1] += (
            f" ({d['deflation_searches']} deflated searches, "
            f"{d['deflation_factorisations']} factorisations)"
        )
    return ", ".join(parts)


def _on_other_levels(f, search_checks):
    """Whether the searches of ``f``'s method repeated on other levels (for a homotopy state,
    its dent layout) find a stable state of its pattern: ``"; level 3: also found"`` or
    ``"; level 3: not found"`` (a search that does not find a state does not prove it
    absent), empty without such a search."""
    out = []
    for q in search_checks:
        c = load_summary(q)
        mine = [
            g
            for g in c.get("search", [])
            if g.get("method", "homotopy") == f.get("method", "homotopy")
        ]
        if by_homotopy(f):  # a homotopy state: only where its dent layout was repeated
            mine = [g for g in mine if g["shape"] == f["shape"]]
        if not mine:
            continue
        hit = any(g["new"] and g.get("stable_pattern") == f["stable_pattern"] for g in mine)
        out.append(f"{pair.name_of(pair.file_key(q))}: {'also found' if hit else 'not found'}")
    return "".join(f"; {x}" for x in out)


def _searches(srch):
    n_h = sum(by_layout(f) for f in srch)
    n_d = sum(not by_homotopy(f) for f in srch)
    parts = [f"{n_h} dent patterns"] if n_h else []
    if n_d:
        parts.append(f"{n_d} states found by deflation")
    if len(srch) > n_h + n_d:
        parts.append(f"{len(srch) - n_h - n_d} past a turn of their stretches")
    return ", ".join(parts)


def _w_id(w):
    return f"multistability.L{w:g}"


def _loading_path_rows(d, w, checks, scene):
    """The loading path on the scene's discretisation (key ``scene``,
    :mod:`wrinkle.verify.pair`) vs the same width on others (against ``mesh``): whether a
    stable pattern follows doubling. A finer one that disagrees leaves it unresolved; so does
    a coarser one without a finer one (the two finest disagree)."""
    pats, after = loading_path(d)
    rows, by_level = [], {scene: d}
    other = [(pair.file_key(q), load_summary(q)) for q in checks]
    finer_agree = any(loading_path(c)[1] == after for k, c in other if k > scene)
    for k, c in other:
        by_level[k] = c
        pats_k, after_k = loading_path(c)
        if TIED in (after, after_k):
            status = UNRESOLVED
        elif after_k == after:
            status = REPRODUCED
        elif k < scene and finer_agree:
            status = DIFFERS
        else:
            status = UNRESOLVED
        rows.append(
            Row(
                f"{_w_id(w)}.loading_path.{pair.id_of(k)}",
                f"multistability, L = {w:g} L_crw: a stable pattern after doubling on the "
                f"loading path, {pair.name_of(k)} vs the scene's {pair.name_of(scene)}",
                yes_no(None if after == TIED else after),
                yes_no(None if after_k == TIED else after_k),
                status,
                against="mesh",
                runtime_s=c.get("runtime_s", 0.0),
                note=f"{pair.name_of(scene)}: {' -> '.join(pats)}; "
                f"{pair.name_of(k)}: {' -> '.join(pats_k)}",
            )
        )
    return rows, by_level


def pattern_levels(name, d, w, scene, path_levels, search_checks):
    """``({key: found stable}, notes)`` of the paper's pattern ``name`` at width ``w``, keyed
    by discretisation (:mod:`wrinkle.verify.pair`): the scene's run (key ``scene``: its
    loading path, its search); the searches repeated on other meshes where they repeat the
    dent layouts aimed at it; for the one-hump n-tupling also the loading path on other
    meshes. A discretisation with none of these has no verdict."""
    n = int(round(w))
    one = name == PERIOD_NAMES.get(n)
    found = {p["pattern"] for p in d["observable_stable_patterns"]} | {
        p["pattern"] for p in d["stable_off_observable_path"]
    }
    levels = {scene: name in found or (one and one_hump(d, n))}
    notes = []
    if one:
        for k, c in path_levels.items():
            if k != scene and one_hump(c, n):
                levels[k] = True
                notes.append(f"{pair.name_of(k)}: stable one-hump branch on the loading path")
    for k, c in path_levels.items():  # the other child of a tie, as the loading path's points
        tied = tie_states(c, name)
        if tied:
            levels[k] = True
            notes += [f"{pair.name_of(k)}: {x}" for x in tied]
    aims = {
        f["shape"] for f in d.get("search", []) if by_layout(f) and aimed_at(f["shape"], w) == name
    }
    for q in search_checks:
        k, c = pair.file_key(q), load_summary(q)
        verdict, v_notes = search_verdict(name, c)
        repeated = bool(aims) and aims <= {f["shape"] for f in c.get("search", [])}
        if verdict is None and not repeated:
            continue
        levels[k] = bool(levels.get(k)) or bool(verdict)
        notes += [f"{pair.name_of(k)} search: {x}" for x in v_notes] or [
            f"{pair.name_of(k)} search: {', '.join(aimed_outcomes(c, name, w))}"
        ]
    return levels, notes


def _family_at(families, w):
    """The p family's summary at width ``w`` among ``families`` (None if absent): a
    ``wrinkle convergence`` or a ``wrinkle search-states`` study."""
    return next((c for c in _studies_at(families, w) if c.get("family") == "p"), None)


def _studies_at(files, w):
    """Every study summary at width ``w`` among ``files`` (``wrinkle search-states``: the p
    family's, the production and its bar member's, ``--family bar``)."""
    out = []
    for f in files:
        c = load_summary(f)
        if np.isclose(float(c["width_over_lcrw"]), w):
            out.append(c)
    return out


def is_pair(study) -> bool:
    """A two-member study (the production and its bar member): its values are the
    production's, its bars their difference, and its two members decide."""
    return len(study["members"]) == 2


def study_name(study) -> str:
    """How a row names a state study: ``FE p family`` or ``FE bar pair``."""
    return f"FE {'bar pair' if is_pair(study) else study['family'] + ' family'}"


def state_flags(studies, name):
    """``{key: found stable}`` of the search's states named ``name`` over the members of the
    state studies (``wrinkle search-states``), keyed by discretisation: True where a member
    found one of them stable with that pattern, False where it followed them and found none
    (shown neither absent nor unstable: with the other member's True the two disagree);
    empty where no study followed a state of that name."""
    out = {}
    for c in studies:
        keys = [pair.member_key(m) for m in c["members"]]
        for s in c["states"]:
            if s["pattern"] != name:
                continue
            for k, f, pat in zip(keys, s["found"], s["member_pattern"], strict=True):
                out[k] = bool(out.get(k)) or (bool(f) and pat == name)
    return out


def _child_converged(o):
    """A tie's other child in a p family whose members all meet the same mode, the two
    finest at onsets within :data:`~wrinkle.verify.path.CONVERGENCE_TOL` of each other: only
    such a child's verdicts decide (a family that does not converge there is no finding)."""
    a, b = (o.get("g_f") or [None, None])[-2:]
    return (
        bool(o.get("mode_agrees"))
        and a is not None
        and b is not None
        and abs(b - a) <= CONVERGENCE_TOL * abs(b)
    )


def family_flags(c, name):
    """``{key: a stable state named name}`` of a p family (``c``), keyed by discretisation: per
    member, True where a tie's other child meets a stable branch of that pattern, False where
    it meets that pattern without one, None where no other child meets that pattern (this
    route does not look for it there).
    Keys sort as the members' accuracy, with the scene's meshes at p = 3 as ``(3, level)``."""
    out = {}
    oc = [o for o in c.get("other_children", []) if _child_converged(o)]
    for i, m in enumerate(c["members"]):
        flags = [o["stable"][i] for o in oc if o["mode"][i] == name]
        out[pair.member_key(m)] = True if True in flags else (False if False in flags else None)
    return out


def with_family(levels, fam, name, studies=()):
    """``(levels, members)``: the scene's ``{key: found stable}`` of pattern ``name`` joined
    by a p family's members' verdicts (:func:`family_flags`; ``fam`` None: none) and the state
    studies' (:func:`state_flags`), keyed by discretisation so that the two finest decide
    (:func:`wrinkle.verify.report.by_verdict`); a member found it where either route did.
    ``members``: the keys those verdicts come from (:func:`family_members`), with a pair
    study's both members where its bar member has a verdict of its own."""
    out = dict(levels)
    fam_flags = {} if fam is None else family_flags(fam, name)
    for key, v in [*fam_flags.items(), *state_flags(studies, name).items()]:
        if v is not None:
            out[key] = bool(out.get(key)) or v
    members = family_members(fam, name)
    for c in (c for c in studies if is_pair(c)):
        keys = [pair.member_key(m) for m in c["members"]]
        if all(k in out for k in keys):
            members += [k for k in keys if k not in members]
    return out, members


#: why a Fig 9 state's row is unresolved without a p family at its width
UNDECIDED_WITHOUT_FAMILY = (
    "decided only by a converged refinement family (the p family at this width, "
    "config/scenes/paper-on-demand.yaml): the 16-node levels' agreement is not a finding; "
)


def _family_status(fam, name, studies=()):
    """The families' own status of a stable ``name`` state: the p family's
    (:func:`by_family_verdict` over its converged members' flags), else a pair study's (its
    two members' :func:`state_flags`); None without either."""
    if fam is not None:
        flags = family_flags(fam, name)
        return by_family_verdict(True, flags, [k for k, v in flags.items() if v is not None])
    flags = state_flags([c for c in studies if is_pair(c)], name)
    if not flags:
        return None
    return by_family_verdict(True, flags, list(flags), min_members=PAIR_MEMBERS)


def family_members(fam, name):
    """The keys of the p family's members (``fam``; None: none) that give a
    verdict on the states of pattern ``name`` (:func:`family_flags`): the discretisations
    :func:`wrinkle.verify.report.by_family_verdict` decides over."""
    if fam is None:
        return []
    return [k for k, v in family_flags(fam, name).items() if v is not None]


def _scene_tie(d, origin, mode):
    """The scene's own tie at ``origin`` whose other child meets ``mode`` (None if none)."""
    return next(
        (t for t in ties_of(d) if t.origin == origin and t.other and t.other["mode"] == mode),
        None,
    )


def _search_state(d, name, onset, rel=1e-3):
    """The scene's search state of pattern ``name`` whose stable range starts at ``onset``
    (within ``rel``; the same branch reached by the dent homotopy or deflation), or None."""
    if onset is None:
        return None
    return next(
        (
            f
            for f in d.get("search", [])
            if f.get("stable_pattern") == name
            and f.get("g_f_from") is not None
            and np.isfinite(f["g_f_from"])
            and abs(f["g_f_from"] - onset) <= rel * onset
        ),
        None,
    )


def family_rows(d, w, c, scene):
    """Per other child of a tie in the p family ``c`` at width ``w`` (Fig 9's states off the
    loading path, :func:`wrinkle.path.convergence.other_children`): the onset ``g_f`` of the
    state it meets, extrapolated with its bar, against the scene's level ``mesh`` (``d``; else
    the family's p = 3 member); the stability of the branch born there (the two finest members
    decide); and where the last of those states loses stability again (the end of their
    stable range), against the scene's search state of that pattern and onset where it found
    one, else the family's p = 3 member. Against ``mesh``."""
    from wrinkle.verify.path import family_value_row, member_values

    labels = [m["label"] for m in c["members"]]
    rt = sum(m["runtime_s"] for m in c["members"])
    where = f"L = {w:g} L_crw (p = 3, 4, 5 on level 3)"
    rows = []

    def value_row(rid, what, ref, ref_src, q, note):
        return family_value_row(
            rid,
            f"{what}, against {ref_src}",
            ref,
            q,
            rt,
            note,
            "the members did not all reach it with the same mode",
        )

    for o in c.get("other_children", []):
        name = o["mode"][-1]
        base = f"{_w_id(w)}.p.{o['origin']}_other_child"
        tie = _scene_tie(d, o["origin"], name)
        if tie is not None and o["mode_agrees"]:
            ref, src = tie.other["g_f"], f"the scene's {pair.name_of(scene)}"
        else:
            ref, src = o["g_f"][0], "the family's p = 3 member"
        rows.append(
            value_row(
                f"{base}.onset",
                f"FE p family, {where}: where {o['origin']}'s other stable child loses "
                f"stability (onset of the {name} state)",
                ref,
                src,
                o,
                member_values(labels, o["g_f"], o["mode"]),
            )
        )
        word = {True: "stable", False: "unstable", None: "no verdict"}
        mine = None if tie is None else tie.other["outcome"] == "stable branch"
        flags = {pair.member_key(m): f for m, f in zip(c["members"], o["stable"], strict=True)}
        status = (
            UNRESOLVED if o["verdict"] == UNRESOLVED or mine is None else by_verdict(mine, flags)
        )
        rows.append(
            Row(
                f"{base}.branch",
                f"FE p family, {where}: a stable {name} branch born where "
                f"{o['origin']}'s other child loses stability, against the scene's "
                f"{pair.name_of(scene)}",
                word[mine],
                o["verdict"],
                status,
                against="mesh",
                runtime_s=rt,
                note=", ".join(
                    f"{lab}: {word[f]}" for lab, f in zip(labels, o["stable"], strict=True)
                )
                + "; the two finest members decide (the same mode and the same verdict)",
            )
        )
        last = o.get("range_end")
        if last is None:
            continue
        state = _search_state(d, name, None if tie is None else tie.other["g_f"])
        if state is not None:
            ref = state["g_f_to"]
            src = f"the scene's {pair.name_of(scene)} search ({state['shape']})"
        else:
            ref, src = last["g_f"][0], "the family's p = 3 member"
        ends = "; ".join(
            f"state ending {e['end_mode']}: {member_values(labels, e['g_f'], e['mode'])}"
            + (
                f" -> {e['g_f_extrapolated']:.6f} +- {e['error_bar']:.1e}"
                if e["g_f_extrapolated"] is not None
                else ""
            )
            for e in o.get("ends", [])
        )
        rows.append(
            value_row(
                f"{base}.range_end",
                f"FE p family, {where}: where the last of the {name} states born at "
                f"{o['origin']}'s other child loses stability (the end of their stable range)",
                ref,
                src,
                last,
                f"{member_values(labels, last['g_f'], last['mode'])}; {ends}; "
                + "; ".join(
                    f"{lab}: the states meet {', '.join(out) or '-'}"
                    for lab, out in zip(
                        labels, o.get("end_outcomes") or [[]] * len(labels), strict=True
                    )
                ),
            )
        )
    return rows


def state_id(w, s, st=None):
    """A state row's id: ``multistability.L5.states.<pattern>.find<k>`` for the p family,
    ``multistability.L5.bar.<pattern>.find<k>`` for the bar pair."""
    what = "bar" if st is not None and is_pair(st) else "states"
    return f"{_w_id(w)}.{what}.{s['pattern'].replace(' ', '_')}.find{s['find']}"


def state_rows(w, st, scene):
    """Per state the scene's search kept at width ``w`` (discretisation key ``scene``),
    followed on a study's members (``st``: :func:`wrinkle.path.state_family.study`, the p
    family or the bar pair): whether it is stable somewhere on the two finest members with the
    search's pattern, and both ends of its stable stretch, ``g_f_value`` +- bar (extrapolated;
    for the pair the production's, its bar their difference), against the search's ends
    (tolerance: 1 % or the search's continuation step there, the larger); a pair's end whose
    bar exceeds :data:`~wrinkle.path.bars.BAR_TARGET` is at best ``unresolved``. Against
    ``mesh``."""
    from wrinkle.verify.path import family_value_row, member_values

    labels = [m["label"] for m in st["members"]]
    rt = sum(m["runtime_s"] for m in st["members"])
    where = f"L = {w:g} L_crw ({st['refines']})"
    name = study_name(st)
    word = {"stable": "yes", UNRESOLVED: UNRESOLVED}
    rows = []
    for s in st["states"]:
        rid = state_id(w, s, st)
        what = f"the {s['pattern']} state of the search ({s['shape']})"
        status = _state_status(s)
        rows.append(
            Row(
                f"{rid}.stable",
                f"{name}, {where}: {what} is stable somewhere, with its pattern, against "
                f"the scene's {pair.name_of(scene)} search",
                "yes",
                word[s["verdict"]],
                status,
                against="mesh",
                runtime_s=rt,
                note=", ".join(
                    f"{lab}: "
                    + (f"{pat} ({neg} negative where corrected, " if ok else "not found (")
                    + f"from the {start})"
                    for lab, ok, pat, neg, start in zip(
                        labels,
                        s["found"],
                        s["member_pattern"],
                        s["negative_at_g"],
                        s.get("member_start", ["search"] * len(labels)),
                        strict=True,
                    )
                )
                + "; the two finest members decide",
            )
        )
        for i, (end, word_end) in enumerate((("from", "start"), ("to", "end"))):
            q = s[end]
            reason = (s.get("search_ends") or ["stability lost"] * 2)[i]
            # a located end (pinpointed, or a turn's vertex) has no step resolution; where
            # the search's follow stopped first, its last step is the one-sided check's slack
            step = None if reason in KINDS else s.get(f"search_step_{end}")
            row = family_value_row(
                f"{rid}.{end}",
                f"{name}, {where}: the {word_end} of {what}'s stable stretch, against "
                f"the scene's {pair.name_of(scene)} search (continuation steps"
                + (f" of {step:.1e} there)" if step else ")"),
                s[f"search_g_f_{end}"],
                q,
                rt,
                member_values(labels, q["g_f"], q["kind"]),
                "the members did not all find it stable with its pattern, or the two finest "
                "end it differently (" + "/".join(str(k) for k in q["kind"]) + ")",
                ref_resolution=step or 0.0,
            )
            if reason not in SEARCH_ENDS and _value(q) is not None:
                _past_the_stop(row, end, s[f"search_g_f_{end}"], q, reason, step or 0.0)
            bar = q.get("error_bar")
            if is_pair(st) and bar is not None and bar > BAR_TARGET and row.status == REPRODUCED:
                row.status = UNRESOLVED
                row.note += f"; its bar {bar:.1e} exceeds the target {BAR_TARGET:g}"
            rows.append(row)
    return rows


#: why a search's stable stretch ends where its end is one (the others: its follow stopped);
#: "stability lost" and "restabilised": ends of the searches of earlier runs, which followed
#: in coarse steps (resolution: the last step)
SEARCH_ENDS = (*KINDS, "stability lost", "restabilised")


def _state_status(s):
    """A search state followed on the p family (``s``): reproduced where the two finest
    members find it stable somewhere with the search's pattern, else unresolved. A member
    that does not find it stable (Newton fails from the transferred state, lands on another
    pattern, or finds no stable point near it) shows it neither absent nor unstable, which
    ``differs`` would need: the follow records no such proof."""
    return REPRODUCED if s["verdict"] == "stable" else UNRESOLVED


def _past_the_stop(row, end, stop, q, reason, step=0.0):
    """A stable stretch's end where the search's follow stopped before it (``reason``: its
    step budget, a failed step), not at an end: the search saw the state stable up to
    ``stop``, so the family's end must lie beyond it, within the row's tolerance (``to``: at
    or above, ``from``: at or below). Reproduced where the family's value +- bar does,
    differs where it lies wholly on the wrong side (the family ends the stretch where the
    search still found it stable), else unresolved. Tolerance as
    :func:`wrinkle.verify.path.family_value_row`'s: the relative one or the search's
    continuation ``step`` there, the larger."""
    ext = _value(q)
    bar = q["error_bar"] * abs(ext)
    tol = max(row.tol * abs(ext), step)
    short = (stop - ext) if end == "to" else (ext - stop)  # > 0: on the wrong side
    if short + bar <= tol:
        row.status = REPRODUCED
    elif short - bar > tol:
        row.status = DIFFERS
    else:
        row.status = UNRESOLVED
    row.reference = f"beyond {stop:.6f}"
    row.error = short / ext  # (reference - ours) / ours, as the family rows
    side = "at or above" if end == "to" else "at or below"
    row.note += (
        f"; the search's stretch stops at {stop:.6f} for {reason or 'its step budget'}, not "
        f"at an end of it: the family's end must lie {side} that (one-sided, within the "
        "tolerance)"
    )


def search_methods(d):
    """The searches that ran in the run ``d``: ``homotopy`` (dent layouts), ``deflation``."""
    srch = d.get("search", [])
    out = ["homotopy"] if any(by_homotopy(f) for f in srch) else []
    if d.get("deflation_searches") or any(not by_homotopy(f) for f in srch):
        out.append("deflation")
    return out


def search_status(d, new, studies, scene):
    """``(status, why)`` of a search row against the paper's claim that stable states exist
    off the natural path. States found (``new``): reproduced where a state study's followed
    states (``studies``, ``wrinkle search-states``: the p family, the bar pair; empty: none
    ran) find one of them stable with its pattern on both finest members
    (:func:`_state_status`, matched by shape and pattern), else unresolved (one
    discretisation, or the 16-node levels' agreement, is not a finding). None found: not
    reproduced after both methods (a search cannot prove absence: never ``differs``),
    unresolved after one."""
    ran = search_methods(d)
    if not new:
        if len(ran) == 2:
            return NOT_REPRODUCED, (
                f"none found by {' and '.join(ran)} on {pair.name_of(scene)} (a search cannot "
                "prove absence); "
            )
        return UNRESOLVED, f"none found, but only {' and '.join(ran) or 'no'} search ran; "
    keys = {(f["shape"], f.get("stable_pattern")) for f in new}
    by = {}
    for st in studies:
        for x in st.get("states", []):
            if (x["shape"], x["pattern"]) in keys:
                by.setdefault(study_name(st), []).append(_state_status(x))
    sure = [n for n, v in by.items() if REPRODUCED in v]
    if sure:
        return REPRODUCED, (
            f"the {' and the '.join(sure)} find a state of the search stable (rows cited); "
        )
    return UNRESOLVED, (
        f"found by {' and '.join(ran)} on {pair.name_of(scene)}; "
        + (f"the {' and the '.join(by)} do not decide them; " if by else UNDECIDED_WITHOUT_FAMILY)
    )


def nudging_row(w, shape, d, scene, target_stable=None):
    """Modal nudging of one dent layout (``shape``) at width ``w``, decided per traction:
    at each, the imperfect loading lands on the target state (removing the imperfection at
    ``g*`` returns it), does not land, or is undecided (the imperfect loading did not reach
    the target's growth). Landing on a state is a post-critical verdict of the scene's
    discretisation ``mesh``: it decides the row only where a refinement family shows the
    target state stable (``target_stable``: :func:`by_family_verdict`'s status of the target
    pattern, None without a family). There: reproduced where one traction lands, not
    reproduced where every traction's loading ends elsewhere (a larger one may land: never
    ``differs``), unresolved where one is undecided. Elsewhere unresolved."""
    nud = [n for n in d["nudging"] if n["shape"] == shape]

    def outcome(n):
        if n["lands"]:
            return "lands"
        return "undecided" if not np.isfinite(n["corr_target"]) else "does not land"

    got = {n["delta"]: outcome(n) for n in nud}
    landed = [t for t, o in got.items() if o == "lands"]
    if landed:
        status, ours = REPRODUCED, f"lands from traction {min(landed):g} mu_s"
    elif "undecided" in got.values():
        status, ours = UNRESOLVED, "undecided"
    else:
        status, ours = NOT_REPRODUCED, "does not land"
    why = ""
    if target_stable != REPRODUCED:
        status = UNRESOLVED
        why = (
            f"the target {nud[0]['target']} is not shown stable by a refinement family "
            f"({target_stable or 'none ran at this width'}): its state, and landing on it, are "
            f"{pair.name_of(scene)}'s only; "
        )
    return Row(
        f"{_w_id(w)}.nudging.{shape.replace(' ', '_')}",
        f"modal nudging, L = {w:g} L_crw: a dent imperfection ({shape}) steers the "
        f"loading path onto the stable {nud[0]['target']} state off the natural path",
        "the paper's idea (Sec 5.3): it steers",
        ours,
        status,
        runtime_s=d["runtime_s"],
        note=why
        + f"{pair.name_of(scene)}; per traction (ascending, up to the first that lands): "
        + "; ".join(
            f"{n['delta']:g} mu_s: {got[n['delta']]} (corr target {n['corr_target']:.3f} / "
            f"natural {n['corr_natural']:.3f})"
            for n in nud
        ),
    )


def _value(q):
    """The value a state row checks (``g_f_value``: extrapolated, or a pair's production's;
    the extrapolated one in studies written before it)."""
    return q.get("g_f_value", q.get("g_f_extrapolated"))


def _family_range(studies, f):
    """``; p family: a +- e to b +- e`` (and ``; bar pair: ...``) of the search find ``f`` in
    the state studies."""
    out = ""
    for st in studies:
        s = next(
            (
                s
                for s in st.get("states", [])
                if s["shape"] == f["shape"] and s["pattern"] == f.get("stable_pattern")
            ),
            None,
        )
        if s is None:
            continue
        name = study_name(st)[len("FE ") :]
        if s["verdict"] != "stable":
            out += f"; {name}: {s['verdict']}"
            continue

        def val(q):
            x = _value(q)
            return "no value" if x is None else f"{x:.6f} +- {q['error_bar']:.0e}"

        out += f"; {name}: {val(s['from'])} to {val(s['to'])}"
    return out


def multistability_rows(pv, paths, checks=(), scene=None, search_checks=(), families=(), states=()):
    """Fig 9 rows. ``paths``: the runs ``.../width~W.json`` on the discretisation ``scene`` (a
    key of :mod:`wrinkle.verify.pair`, a bare level ``k`` the 16-node level; None: the
    production's); ``checks``: the loading path of the same widths on other discretisations
    (``.../width~W/mesh~K.json``, ``K`` a level or a catalogue label); ``search_checks``:
    searches repeated on other levels (``.../width~W/mesh~K/blocks~B.json``). A paper pattern
    is decided by a refinement family or the bar pair only
    (:func:`wrinkle.verify.report.by_family_verdict`): ``families``, the p families at the
    widths (``wrinkle convergence --tie-states``), whose members' verdicts on the states the
    ties' other children meet (:func:`family_flags`), and ``states``, the search's states
    followed on the p family or on the production and its bar member (``wrinkle
    search-states``, :func:`state_flags`), join the discretisations that looked for it
    (:func:`pattern_levels`); the two finest decide. A search that does not find a state
    cannot prove it absent: a pattern neither of them finds is ``not reproduced``; without a
    family or pair ``unresolved``. The families' own rows: :func:`family_rows`; the states'
    rows: :func:`state_rows` (their ranges also in the search's row)."""
    from wrinkle.fe.families import MEMBERS, PRODUCTION

    scene = pair.key_of(MEMBERS[PRODUCTION]) if scene is None else pair.as_key(scene)
    ms = pv["multistability"]
    want = {
        5.0: (["period-quintupling"], ms["L_5_Lcrw"]),
        6.0: (["period-tripling", "period-sextupling"], ms["L_6_Lcrw"]),
        # "later adjacent quadrupling + tripling blocks": one dent 4 and 3 wavelengths from the
        # ends (a dent's distance to a sliding end counts twice in the block name)
        7.0: (["period-septupling", "blocks 4+3"], ms["L_7_Lcrw"]),
    }
    rows = []
    for path in paths:
        d = load_summary(path)
        try:
            w = float(Path(path).stem.split("~")[1])
        except (IndexError, ValueError):
            raise ValueError(f"{path}: not a .../width~W.json name") from None
        d["stable_off_observable_path"] = off_path_only(d)
        mine = [q for q in checks if f"/width~{num_str(w)}/mesh~" in q]
        check_rows, path_levels = _loading_path_rows(d, w, mine, scene)
        rows += check_rows
        srch_checks = [q for q in search_checks if f"/width~{num_str(w)}/" in q]
        found = sorted(
            {p["pattern"] for p in d["observable_stable_patterns"]}
            | {f"{p['pattern']} ({methods(p)})" for p in d["stable_off_observable_path"]}
        )
        fam = _family_at(families, w)
        fam_rows = [] if fam is None else family_rows(d, w, fam, scene)
        studies = _studies_at(states, w)
        st_rows = [r for st in studies for r in state_rows(w, st, scene)]
        n_min = PAIR_MEMBERS if any(is_pair(c) for c in studies) else FAMILY_MEMBERS
        for name in want.get(w, ([], ""))[0]:
            levels, notes = pattern_levels(name, d, w, scene, path_levels, srch_checks)
            levels, family = with_family(levels, fam, name, studies)
            label = f"{name} (adjacent quadrupling + tripling)" if "+" in name else name
            status = by_family_verdict(True, levels, family, can_differ=False, min_members=n_min)
            found_here = bool(levels.get(scene))
            why = "" if found_here else f"not found stable: {why_not_stable(d, name, w)}; "
            if status == UNRESOLVED and len(family) < n_min:
                why += UNDECIDED_WITHOUT_FAMILY
            rows.append(
                Row(
                    f"{_w_id(w)}.{name.replace(' ', '_')}",
                    f"multistability, L = {w:g} L_crw: stable {label}",
                    "yes",
                    # with the family: the two finest members' verdict
                    f"{'yes' if found_here else 'no'} ({pair.name_of(scene)} only)"
                    if len(family) < n_min
                    else yes_no(family_decided(levels, family, n_min)),
                    status,
                    runtime_s=d["runtime_s"],
                    evidence=["#" + r.id for r in check_rows + fam_rows]
                    + [
                        "#" + r.id
                        for r in st_rows
                        if r.id.endswith(".stable") and f".{name.replace(' ', '_')}.find" in r.id
                    ],
                    note=why
                    + "; ".join(
                        [
                            f"{pair.name_of(k)}: {'found stable' if v else 'not found'}"
                            for k, v in sorted(levels.items())
                        ]
                        + notes
                    )
                    + f"; paper: {want[w][1]}; ours stable: {found}",
                )
            )
        rows += fam_rows + st_rows
        for shape in sorted({n["shape"] for n in d.get("nudging", [])}):
            target = next(n["target"] for n in d["nudging"] if n["shape"] == shape)
            rows.append(nudging_row(w, shape, d, scene, _family_status(fam, target, studies)))
        srch = d.get("search", [])
        if srch:
            keep = {(s["shape"], s["g_f_from"]) for s in d["stable_off_observable_path"]}
            new = [
                f
                for f in srch
                if f["new"] and f.get("stable_pattern") and (f["shape"], f["g_f_from"]) in keep
            ]
            status, why = search_status(d, new, studies, scene)
            rows.append(
                Row(
                    f"{_w_id(w)}.search",
                    f"multistability search, L = {w:g} L_crw: stable states off the natural "
                    f"path at g* = {d['g_star']:.4f} ({_searches(srch)})",
                    "found by exploring the branch tree (paper)",
                    ", ".join(
                        f"{f['stable_pattern']} ({methods(f)}, stable "
                        f"{f['g_f_from']:.4f}-{f['g_f_to']:.4f}"
                        + _on_other_levels(f, srch_checks)
                        + _family_range(studies, f)
                        + ")"
                        for f in new
                    )
                    or "none",
                    status,
                    runtime_s=d["runtime_s"],
                    evidence=["#" + r.id for r in st_rows if r.id.endswith(".stable")],
                    note=why
                    + (f"cost: {_costs(d)}; " if _costs(d) else "")
                    + "; ".join(
                        f"{f['shape']}: "
                        + (
                            f"neg {f['negative']}, {'new' if f['new'] else f['same_as']}, "
                            f"{f['pattern']}"
                            if f["homotopy_fold_delta"] is None
                            else "no perfect state"
                        )
                        for f in srch
                    ),
                )
            )
    return rows
