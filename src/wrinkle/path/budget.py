"""What the refinement families' studies print: the p families' table and the separated
families' error budget (film rows, elements per wave, substrate depth, each refining one
density of level 3 at p = 4 around it), compared with the p family's extrapolation.

    python -m wrinkle.path.budget FILES             # the p families' table
    python -m wrinkle.path.budget --budget FILES    # the error budget per point

``FILES``: ``wrinkle convergence --json`` summaries (``results/<scene>/convergence/``).
"""

from __future__ import annotations

from wrinkle.path.patterns import TIED


def markdown_table(summaries) -> str:
    """The README's table of ``wrinkle convergence --json`` summaries: per point and
    observable bifurcation point, ``g_f`` and mode per member, the extrapolated value with
    its relative bar, and the verdict of the branch born there."""
    head = None
    lines = []
    for d in summaries:
        labels = [m["label"] for m in d["members"]]
        if head is None:
            head = (
                "| mu_f/mu_s, r_g, L/L_crw | point | "
                + " | ".join(labels)
                + " | extrapolated +- bar | branch: "
                + ", ".join(labels)
                + " -> verdict |"
            )
            lines += [head, "|" + "---|" * (len(labels) + 4)]
        where = f"{d['mu_ratio']:g}, {d['growth_ratio']:g}, {d['width_over_lcrw']:g}"
        word = {True: "stable", False: "unstable", None: "-", TIED: "tied"}
        for q, b in zip(d["points"], d["branches"], strict=True):
            cells = [
                "-" if g is None else f"{g:.5f} {m}"
                for g, m in zip(q["g_f"], q["mode"], strict=True)
            ]
            ext = (
                "not extrapolated (modes differ)"
                if q["g_f_extrapolated"] is None
                else f"{q['g_f_extrapolated']:.5f} +- {q['error_bar']:.1e}"
            )
            flags = ", ".join(word[s] for s in b["stable"])
            lines.append(
                f"| {where} | {q['name']} | " + " | ".join(cells) + f" | {ext} | "
                f"{flags} -> {b['verdict']} |"
            )
    return "\n".join(lines)


#: the separated families, each refining one density of level 3 at p = 4 around it
SEPARATED = ("film", "wave", "depth")
MIDDLE_RTOL = 1e-9  # the separated families' middle members: one mesh in the scenes' points


def _family_correction(q):
    """``(value, absolute bar, how)`` of one separated family at a point: its extrapolated
    value and bar where its three members named one mode and converge (contraction in
    (0, 1)); where only its coarsest differs in mode, its finest member with 3x the last change
    as the bar (``two finest``: the safety factor of an unconfirmed order,
    :data:`wrinkle.refinement.SAFETY`); else None (``how`` says why)."""
    from wrinkle.refinement import SAFETY

    if q is None or None in q["g_f"][1:]:
        return None, None, "not reached by its two finest members"
    if q.get("g_f_extrapolated") is not None:
        if not q.get("asymptotic", True):
            return None, None, "not asymptotic (contraction outside (0, 1))"
        ext = q["g_f_extrapolated"]
        return ext, q["error_bar"] * abs(ext), "extrapolated"
    if (q["mode"][1], q["waves"][1]) == (q["mode"][2], q["waves"][2]):
        return q["g_f"][2], SAFETY * abs(q["g_f"][2] - q["g_f"][1]), "two finest"
    return None, None, "its two finest members name different modes"


#: the error budget against the p family: both bars within this (relative) for ``agree``
BUDGET_TOL = 1e-4


def error_budget(studies) -> list[dict]:
    """The separated families' corrections added up, per observable point of one bilayer
    point: ``g = g_mid + sum_f (g_f - g_mid)`` over the three families ``f`` of
    :data:`SEPARATED`, ``g_f`` each family's extrapolated value (or, where only its coarsest
    member named another mode, its finest member, :func:`_family_correction`), with the bar
    ``sum_f bar_f`` (absolute): the leading-order error a sum of one term per resolution (film
    rows, elements per wavelength, substrate rows; cross terms neglected), the bars added
    linearly (conservative). ``g_mid`` is the families' common middle member (level 3 at
    p = 4), which must agree to :data:`MIDDLE_RTOL` across them (film2 and rows1 are separate
    runs of the p family's 3p4 mesh at the scenes' points: the check is their repeatability),
    and the middle and finest members of every family must name one mode, the p family's
    finest two too. Beside the sum the p family's value with its bar; ``agree``: ``differs``
    where the two lie farther apart than the sum of their bars, ``agree`` where not and that
    sum is within :data:`BUDGET_TOL`, else ``unresolved`` (overlap only through wide bars);
    ``p_bar_holds``: the p value lies within its own bar of the sum. The two routes share the
    middle mesh (the wave family's middle member is the p family's 3p4 run), so they are two
    extrapolations of one discretisation ladder, not independent models. Per family also the
    verdict of the branch born at the point. ``studies``: :func:`study` results of one
    bilayer point (other families are ignored)."""
    by_family = {d["family"]: d for d in studies}
    names = []
    for d in studies:
        names += [q["name"] for q in d["points"] if q["name"] not in names]
    missing = [f for f in SEPARATED if f not in by_family]
    rows = []
    for name in names:
        qs = {
            f: next((q for q in d["points"] if q["name"] == name), None)
            for f, d in by_family.items()
        }
        verdicts = {
            f: next((b["verdict"] for b in d["branches"] if b["origin"] == name), None)
            for f, d in by_family.items()
        }
        row = {"name": name, "verdicts": verdicts, "budget": None}
        p = qs.get("p")
        if p is not None and p.get("g_f_extrapolated") is not None:
            row["p"] = (p["g_f_extrapolated"], p["error_bar"] * abs(p["g_f_extrapolated"]))
        if missing:
            row["why"] = f"no {', '.join(missing)} family"
            rows.append(row)
            continue
        got = {f: _family_correction(qs[f]) for f in SEPARATED}
        failed = [f"{f}: {got[f][2]}" for f in SEPARATED if got[f][0] is None]
        if failed:
            row["why"] = "; ".join(failed)
            rows.append(row)
            continue
        modes = {(qs[f]["mode"][i], qs[f]["waves"][i]) for f in SEPARATED for i in (1, 2)}
        mids = [qs[f]["g_f"][1] for f in SEPARATED]
        if max(mids) - min(mids) > MIDDLE_RTOL * abs(mids[0]):
            row["why"] = "the middle members differ"
        elif len(modes) != 1:
            row["why"] = "the families name different modes"
        else:
            mid = mids[0]
            corr = {f: got[f][0] - mid for f in SEPARATED}
            bars = {f: got[f][1] for f in SEPARATED}
            g, bar = mid + sum(corr.values()), sum(bars.values())
            row.update(mode=next(iter(modes)), middle=mid, corrections=corr, bars=bars)
            row["how"] = {f: got[f][2] for f in SEPARATED}
            row["budget"] = (g, bar)
            p_modes = {(p["mode"][i], p["waves"][i]) for i in (1, 2)} if "p" in row else set()
            if "p" in row and p_modes == modes:
                gp, bp = row["p"]
                if abs(g - gp) > bar + bp:
                    row["agree"] = "differs"
                else:
                    row["agree"] = "agree" if bar + bp <= BUDGET_TOL * abs(g) else "unresolved"
                row["p_bar_holds"] = abs(g - gp) <= bp
        rows.append(row)
    return rows


def budget_table(studies_by_point) -> str:
    """Markdown of :func:`error_budget` per bilayer point (``{(mu, r_g, L): [studies]}``):
    per observable point the middle member, each family's correction and bar (relative to
    the middle member), the sum with its bar, the p family's value, and each family's branch
    verdict."""
    fams = ["p", *SEPARATED]
    lines = [
        "| mu_f/mu_s, r_g, L/L_crw | point (mode) | level 3, p = 4 | film | wave | depth | "
        "sum +- bar | p family | agree | branch: " + ", ".join(fams) + " |",
        "|" + "---|" * 10,
    ]
    for (mu, rg, w), studies in sorted(studies_by_point.items()):
        for r in error_budget(studies):
            verdicts = ", ".join(str(r["verdicts"].get(f, "-")) for f in fams)
            p = "-" if "p" not in r else f"{r['p'][0]:.7f} +- {r['p'][1] / abs(r['p'][0]):.1e}"
            if r["budget"] is None:
                cells = ["-", "-", "-", "-", r["why"]]
                mode = ""
            else:
                mid = r["middle"]
                cells = [f"{mid:.7f}"] + [
                    "-"
                    if f not in r["corrections"]
                    else f"{r['corrections'][f] / mid:+.1e} +- {r['bars'][f] / mid:.1e}"
                    + (" (two finest)" if r["how"][f] == "two finest" else "")
                    for f in SEPARATED
                ]
                g, bar = r["budget"]
                cells.append(f"{g:.7f} +- {bar / abs(g):.1e}")
                mode = f" ({r['mode'][0]})"
            agree = {"differs": "**differs**"}.get(r.get("agree"), r.get("agree", "-"))
            if r.get("p_bar_holds") is False:
                agree += " (p bar misses)"
            lines.append(
                f"| {mu:g}, {rg:g}, {w:g} | {r['name']}{mode} | "
                + " | ".join(cells)
                + f" | {p} | {agree} | {verdicts} |"
            )
    return "\n".join(lines)


def _main(argv):
    """``python -m wrinkle.path.budget FILES``: the p families' table;
    ``--budget FILES``: the separated families' error budget per point."""
    from wrinkle.io import load_summary

    budget = argv[:1] == ["--budget"]
    studies = [load_summary(f) for f in sorted(argv[1:] if budget else argv)]
    studies = [d for d in studies if "members" in d]  # not the members' own runs
    if not budget:
        return markdown_table(studies)
    by_point = {}
    for d in studies:
        key = (d["mu_ratio"], d["growth_ratio"], d["width_over_lcrw"])
        by_point.setdefault(key, []).append(d)
    return budget_table(by_point)


if __name__ == "__main__":  # python -m wrinkle.path.budget [--budget] FILES
    import sys

    print(_main(sys.argv[1:]))
