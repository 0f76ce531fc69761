"""Verification report: one row per checked quantity, ours beside the paper's or a reference,
each status decided by computed evidence (:mod:`wrinkle.verify.report`).

One module per stage builds its rows (:mod:`.critical`, :mod:`.c1`, :mod:`.fe`, :mod:`.path`,
:mod:`.phase`, :mod:`.multistability`); :func:`build` reads the stage outputs named by
``inputs`` (``key=path[,path...]``) and calls them in the order that lets a later row cite an
earlier one as evidence.
"""

from __future__ import annotations

from wrinkle.io import open_dataset
from wrinkle.verify.report import (
    STATUSES,
    Row,
    count_line,
    counts,
    load_paper_values,
    markdown,
    reviewer_summary,
    write,
)

__all__ = [
    "STATUSES",
    "Row",
    "build",
    "count_line",
    "counts",
    "load_paper_values",
    "markdown",
    "reviewer_summary",
    "write",
]

#: the report's inputs: key -> the rule that makes it (for a missing or malformed input)
INPUT_RULES = {
    "accuracy_critical": "accuracy_critical_data",
    "c1_boundary": "c1",
    "accuracy_c1": "accuracy_c1_data",
    "table2": "table2",
    "accuracy_fe": "accuracy_fe_data",
    "fe_width": "fe_width",
    "fe_verdicts": "fe_verdicts",
    "paths": "path",
    "accuracy_path": "accuracy_path_data",
    "level_check": "path_level_check",
    "phase_uniform": "phase_uniform",
    "phase_differential": "phase_differential",
    "multistability": "multistability",
    "multistability_check": "path_level_check",
    "multistability_search_check": "multistability_search_check",
    "bloch": "bloch_point",
    "bloch_fe": "bloch_fe",
    "convergence": "convergence_point",
    "convergence_on_demand": "convergence_point",
    "multistability_convergence": "convergence_point",
    "multistability_states": "search_states",
}


def parse_inputs(inputs):
    """``{key: [paths]}`` from ``key=path[,path...]`` items; an unknown key raises ValueError."""
    files = {}
    for item in inputs:
        key, sep, value = item.partition("=")
        if not sep or key not in INPUT_RULES:
            raise ValueError(
                f"verify input {item!r}: expected key=path[,path...] with key in "
                + ", ".join(INPUT_RULES)
            )
        files[key] = [p for p in value.split(",") if p]
    return files


def _open(files, key):
    """The dataset of input ``key`` (None if absent); an unreadable one raises ValueError
    naming the file and the rule that should have made it."""
    paths = files.get(key) or []
    if not paths:
        return None
    try:
        return open_dataset(paths[0])
    except Exception as exc:  # noqa: BLE001 (netCDF/HDF5 raise several types)
        raise ValueError(
            f"verify input {key}={paths[0]}: cannot read ({exc}); rule {INPUT_RULES[key]} "
            "should have made it"
        ) from None


def build(paper_values_path, inputs, cfg):
    """All rows of the scene's report (a list of :class:`Row`)."""
    from wrinkle.verify import bloch, critical, fe, multistability, pair, path, phase
    from wrinkle.verify import c1 as c1_rows

    pv = load_paper_values(paper_values_path)
    nu = float(cfg.get("nu", 0.49))
    files = parse_inputs(inputs)
    scene_key = pair.scene_key(cfg)
    rows = critical.critical_state_rows(pv, nu) + critical.limit_rows(nu)
    acc = _open(files, "accuracy_critical")
    if acc is not None:
        rows += critical.accuracy_rows(acc)
    boundary = _open(files, "c1_boundary")
    verdicts = _open(files, "fe_verdicts")
    has_c1 = boundary is not None or "accuracy_c1" in files
    if has_c1:
        rows += c1_rows.c1_rows(pv, nu, boundary, _open(files, "accuracy_c1"), verdicts)
    table2 = _open(files, "table2")
    if table2 is not None or files.get("fe_width"):
        rows += fe.fe_rows(pv, table2, _open(files, "accuracy_fe"), files.get("fe_width", []))
        rows.append(fe.locking_row())
    if verdicts is not None:
        rows += fe.verdict_rows(verdicts, boundary)
    paths = files.get("paths", [])
    checks = files.get("level_check", [])
    evidence = path.level_evidence(checks, paths, cfg) if checks and paths else []
    rows += path.level_check_rows(evidence, cfg)
    # every exploration and its bar member, and the p family at decisive points where it
    # ran: their two finest members decide the verdicts there
    evidence += pair.evidence(paths, path.observable_verdicts, path.run_point)
    rows += pair.bar_rows(evidence)
    evidence += path.convergence_evidence(files.get("convergence", []))
    rows += path.convergence_rows(evidence, paths, scene_key)
    on_demand = files.get("convergence_on_demand", [])  # convergence.on_demand_in_report
    if on_demand:
        families = files.get("convergence", []) + on_demand
        rows += path.p_bar_rows(families) + path.budget_rows(families)
    c1 = None
    if has_c1:
        mu_c1, bar = c1_rows.c1_sign_change_with_bar(nu)
        c1 = (mu_c1, bar, path.c1_resolution(boundary, verdicts, mu_c1))
    if paths:
        rows += path.path_rows(
            pv, paths, scene_key, evidence, *(c1[0], c1[2]) if c1 else (None, None)
        )
    acc_path = _open(files, "accuracy_path")
    if acc_path is not None:
        conv = bloch.converged_b2(
            files.get("bloch", []), acc_path.attrs["mu_ratio"], acc_path.attrs["growth_ratio"]
        )
        rows += path.path_accuracy_rows(acc_path, cfg, conv)
    known = {r.id: r for r in rows}
    uniform = _open(files, "phase_uniform")
    if uniform is not None:
        rows += phase.phase_uniform_rows(pv, uniform, scene_key, evidence, known, c1)
    diff = _open(files, "phase_differential")
    if diff is not None:
        rows += phase.phase_differential_rows(pv, diff, scene_key, evidence, known)
    if files.get("multistability"):
        rows += multistability.multistability_rows(
            pv,
            files["multistability"],
            files.get("multistability_check", []),
            pair.scene_key(cfg, "multistability"),
            files.get("multistability_search_check", []),
            files.get("multistability_convergence", []),
            files.get("multistability_states", []),
        )
    for p in files.get("bloch", []):
        _open({"bloch": [p]}, "bloch")  # unreadable: one line naming the file and the rule
        rows += bloch.point_rows(p, nu)
    if files.get("bloch") and files.get("bloch_fe"):
        rows += bloch.fe_rows(files["bloch"], files["bloch_fe"])
    ids = {r.id for r in rows}
    for r in rows:  # evidence of a row this scene does not build: a finding of its own
        if r.evidence_of not in ids:
            r.evidence_of = ""
    return rows
