"""The explorations' own bars as report evidence: each exploration of the production
discretisation and its bar member (``wrinkle path --bar``, :mod:`wrinkle.path.bars`) is a pair
of discretisations whose two verdicts decide the post-critical claims at its point, as a
refinement family's two finest members do where one ran (:mod:`wrinkle.verify.path`).

A discretisation is keyed ``(element degree, mesh rank)`` for a ladder mesh, its rank the level
``k`` (:data:`wrinkle.fe.mesh.LEVELS`), and ``(element degree, k + 1/2, label)`` for a mesh off
the ladder, ``k`` the finest ladder level it refines (in elements per wavelength, then film
rows), ``label`` its catalogue name (two off-ladder meshes between the same levels are two
keys). Keys sort coarse to fine within a degree: the production's 6 per wavelength with 2 film
rows is ``(5, 2.5, "wave6p5")``, between level 2 (6, one row) and level 3 (8, two)."""

from __future__ import annotations

import re

import numpy as np

from wrinkle.fe.families import CANONICAL, MEMBERS, PRODUCTION
from wrinkle.fe.mesh import LEVELS


def _density(level):
    return (level.per_wave, level.n_film)


def key_of(member) -> tuple:
    """The key of a catalogue member (see the module docstring)."""
    for k, lv in LEVELS.items():
        if lv == member.level:
            return (int(member.degree), k)
    below = [k for k, lv in LEVELS.items() if _density(lv) <= _density(member.level)]
    label = CANONICAL.get(member.label, member.label)
    return (int(member.degree), (max(below) if below else -1) + 0.5, label)


def key_name(key) -> str | None:
    """The catalogue label of an off-ladder key (e.g. ``wave6p5``), None for a ladder key."""
    return key[2] if len(key) > 2 else None


def scene_key(cfg, section="path") -> tuple:
    """The key of the scene's runs of config ``section`` (its ``discretisation``; an older
    config's ``mesh``: that 16-node level): the explorations' (``path``), Fig 9's searches'
    (``multistability``)."""
    p = cfg.get(section, {}) or {}
    if "discretisation" in p:
        return key_of(MEMBERS[p["discretisation"]])
    if "mesh" in p:
        return (3, int(p["mesh"]))
    return key_of(MEMBERS[PRODUCTION])


def file_key(path) -> tuple:
    """The key of a check file named ``.../mesh~K...`` (16-node level ``K``) or
    ``.../mesh~LABEL...`` (a catalogue member, e.g. ``wave6p4``, ``3p5``)."""
    m = re.search(r"mesh~([A-Za-z0-9]+)", str(path))
    if m is None:
        raise ValueError(f"{path}: no mesh~K in the file name")
    tok = m.group(1)
    if tok.isdigit():
        return (3, int(tok))
    if tok not in MEMBERS:
        raise ValueError(f"{path}: mesh~{tok} is neither a mesh level nor a discretisation")
    return key_of(MEMBERS[tok])


def member_key(member) -> tuple:
    """The key of a study's member (its summary entry, ``{"label", ...}``)."""
    return key_of(MEMBERS[member["label"]])


def name_of(key) -> str:
    """A key for a row's text: ``(3, 4)`` -> ``level 4``, ``(5, 3)`` -> ``3p5`` (level 3 at
    p = 5), ``(5, 2.5, "wave6p5")`` -> ``wave6p5``."""
    key = as_key(key)
    if key_name(key):
        return key_name(key)
    return f"level {key[1]}" if key[0] == 3 else f"{key[1]}p{key[0]}"


def id_of(key) -> str:
    """A key in a row id: ``mesh3`` for 16-node level 3, else ``mesh_<label>``."""
    key = as_key(key)
    if key[0] == 3 and not key_name(key):
        return f"mesh{key[1]}"
    return "mesh_" + (key_name(key) or f"{key[1]}p{key[0]}")


def evidence(paths, verdicts_of, point_of, width=4.0):
    """The explorations with bars at ``L = width L_crw`` as evidence entries: the point
    (``point_of`` a file name, as :func:`wrinkle.verify.path.run_point`) and, per member key,
    its three observable verdicts (``verdicts_of`` an observable path, as
    :func:`wrinkle.verify.path.observable_verdicts`), its points ``[(g_f, mode)]`` and its stop
    reason; the production's path is its bar-decided one (ties re-decided against the bars)."""
    from wrinkle.io import load_summary

    out = []
    for f in paths:
        m, rg, w = point_of(f)
        d = load_summary(f)
        b = d.get("bars")
        if not b or not np.isclose(w, width):
            continue
        keys = [key_of(MEMBERS[x]) for x in b["members"]]
        paths_of = (b["bar_member"]["observable_path"], b["observable_path"])
        out.append(
            {
                "point": {"mu_ratio": m, "growth_ratio": rg},
                "width": w,
                "pair": {
                    k: verdicts_of({"observable_path": p})
                    for k, p in zip(keys, paths_of, strict=True)
                },
                "keys": keys,
                "bars": b,
                "stops": [b["bar_member"]["stop"], _observable_stop(b, d)],
                "summary": d,
            }
        )
    return out


def _observable_stop(bars, summary):
    """Why the production's observable path ended (``observable_stop``; its ``stop`` is the
    crease pathway's, beyond it). A summary written before that field: where the path ends
    at a point with no stable branch (its last interval a jump or the crease pathway), the
    bar member's wording of that end, else the exploration's stop."""
    if summary.get("observable_stop"):
        return summary["observable_stop"]
    last = (bars["observable_path"] or [{}])[-1].get("pattern")
    labels = [p["name"] for p in bars["points"] if p["g_f"] is not None]
    if last == "unstable: jump" and labels:
        return f"no stable branch at {labels[-1]}: the observable path jumps"
    if last == "crease":  # the pathway beyond the last point (or the path) reached it
        return "self-contact of the free surface (crease)"
    return summary["stop"]


def at(evidence, mu, rg):
    """The pair entry at ``(mu, rg)``, or None."""
    return next(
        (
            e
            for e in evidence or []
            if "pair" in e
            and np.isclose(e["point"]["mu_ratio"], mu)
            and np.isclose(e["point"]["growth_ratio"], rg)
        ),
        None,
    )


def decided(summary) -> dict:
    """An exploration's summary with its observable path and near-ties as its bars decide
    them (:func:`wrinkle.path.bars.pair_bars`: the ties re-decided against the bars); a
    summary without bars as it is."""
    b = summary.get("bars")
    if not b:
        return summary
    return {**summary, "observable_path": b["observable_path"], "ties": b["ties"]}


def as_key(scene) -> tuple:
    """A discretisation key; a bare mesh level ``k`` is the 16-node element's, ``(3, k)``."""
    return (3, int(scene)) if isinstance(scene, int | np.integer) else tuple(scene)


def bar_rows(evidence):
    """One row per exploration with bars (Figs 7-8): every observable point beyond B1 with its
    own relative bar at most the target (``bars.target``, 1e-3), both members naming the same
    mode and deciding its branch alike: ``reproduced``; else ``unresolved``, the points that
    miss named. Against ``mesh`` (the bar member, p - 1 on the production's mesh)."""
    from wrinkle.path.bars import disagree
    from wrinkle.verify.report import REPRODUCED, UNRESOLVED, Row

    rows = []
    for e in (x for x in evidence or [] if "pair" in x):
        b, pt = e["bars"], e["point"]
        mu, rg = pt["mu_ratio"], pt["growth_ratio"]
        beyond = b["points"][1:]
        if not beyond:
            continue  # flat until the Biot mode: no post-critical growth
        target = float(b.get("target", 1e-3))
        miss = []
        for p in beyond:
            if p["g_f"] is None or p["g_f_bar_member"] is None:
                miss.append(f"{p['name']}: found by one member only")
            elif not p["mode_agrees"]:
                miss.append(
                    f"{p['name']}: modes differ ({p['mode_bar_member']} / {p['mode']}, or their "
                    "waves)"
                )
            elif p["error_bar"] is None or not p["error_bar"] <= target:
                bar = "none" if p["error_bar"] is None else f"{p['error_bar']:.1e}"
                miss.append(f"{p['name']}: bar {bar}")
            elif disagree(p):
                miss.append(f"{p['name']}: branch verdicts differ ({p['stable']})")
        bars = [p["error_bar"] for p in beyond if p["error_bar"] is not None]
        fig = "uniform" if np.isclose(rg, 1.0) else "differential"
        rid = f"phase.{fig}.bars.mu{mu:g}" + ("" if fig == "uniform" else f".rg{rg:g}")
        rows.append(
            Row(
                rid,
                f"exploration mu_f/mu_s = {mu:g}, r_g = {rg:g}, L = {e['width']:g} L_crw: the "
                f"observable points beyond B1 with their own bars ({b['members'][1]} against "
                f"{b['members'][0]})",
                f"<= {target:g}",
                ", ".join(
                    f"{p['name']} "
                    + ("-" if p["g_f"] is None else f"{p['g_f']:.6f}")
                    + ("" if p["error_bar"] is None else f" +- {p['error_bar']:.1e}")
                    for p in beyond
                ),
                UNRESOLVED if miss else REPRODUCED,
                against="mesh",
                tol=target,
                error_bar=max(bars) if bars else None,
                runtime_s=float(e["summary"].get("runtime_s", 0.0))
                + float(b.get("bar_member_runtime_s", 0.0)),
                note=("; ".join(miss) + "; " if miss else "")
                + "relative bar |g_p - g_(p-1)| / |g_p| (conservative: the discretisation "
                "study's out-of-sample check against p + 1)",
            )
        )
    return rows
