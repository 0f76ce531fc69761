"""The verification report's row model, its five statuses and the one place that decides them.

A row compares one of our computed values with a reference and carries the computed evidence
behind its status. Statuses (:data:`STATUSES`):

- ``reproduced``: within the tolerance (for a paper number: half a unit of its last printed
  digit, :func:`printed_tolerance`, unless a reason for a wider one is stated);
- ``differs``: outside it, and our own error bar is smaller than the difference (for a
  post-critical verdict: the two finest members of a refinement family that shows its
  convergence agree with each other against the reference, :func:`by_family_verdict`);
- ``unresolved``: our error bar straddles the decision (the two finest discretisations
  disagree, or ours is within its resolution of the decision point);
- ``not reproduced``: a claim we look for and do not find, where our evidence is not strong
  enough for ``differs`` (one discretisation, or a search that cannot prove absence);
- ``claim``: a quoted statement with nothing to compute (the only status that cannot fail).

``against`` says what the reference is: ``paper`` (a finding where we differ), ``literature``
(another publication's computed number: likewise a finding, not a defect), ``reference``
(a closed form, an exact solution or a second method: a row there that is not
``reproduced`` is a defect of ours, counted on the report's first line, and CI fails on one),
or ``mesh`` (our own other discretisation or setting of the same method: mesh, degree,
step, solver tolerance; the evidence for the paper rows, not an independent check).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from wrinkle.io import write_dataset, write_text
from wrinkle.path.patterns import TIED, UNRESOLVED

REPRODUCED = "reproduced"
#: a differing row whose error bar straddles the stated accuracy (:attr:`Row.beyond`)
STRADDLES = "printed digits; the stated accuracy unresolved"
DIFFERS = "differs"
NOT_REPRODUCED = "not reproduced"
CLAIM = "claim"
STATUSES = (REPRODUCED, DIFFERS, UNRESOLVED, NOT_REPRODUCED, CLAIM)
AGAINST = ("paper", "literature", "reference", "mesh")
#: the kinds of reference that print a number to some digits
PUBLISHED = ("paper", "literature")

STATUS_TEXT = {
    REPRODUCED: "within the tolerance (a paper number: half a unit of its last printed digit "
    "unless the row states a reason for a wider one)",
    DIFFERS: "outside the tolerance, and our error bar (the evidence rows) is smaller than the "
    "difference; for a post-critical verdict, the two finest members of a converged refinement "
    "family agree against the reference",
    UNRESOLVED: "our error bar straddles the decision (the two finest discretisations disagree, "
    "no converged refinement family decides a post-critical verdict, or ours is within its "
    "resolution of the decision point)",
    NOT_REPRODUCED: "a claim we look for and do not find, where our evidence is not strong enough "
    "for `differs` (one discretisation, or a search that cannot prove absence)",
    CLAIM: "a quoted statement with nothing to compute",
}


@dataclass
class Row:
    """One checked quantity. ``error`` is ours - reference (relative where the quantity says
    so); ``error_bar`` is our own uncertainty of ``ours``; ``evidence`` lists row ids
    (resolved to row numbers in the report) or ``"file: computed numbers"``."""

    id: str
    quantity: str
    reference: object
    ours: object
    status: str
    against: str = "paper"
    tol: object = None
    stated_tol: float | None = None
    error: float | None = None
    error_bar: float | None = None
    evidence: list = field(default_factory=list)
    note: str = ""
    runtime_s: float = 0.0
    #: the id of the row this one is evidence of (a per-point check of a threshold, the same
    #: number by a second route): shown in its section, not counted as a finding
    evidence_of: str = ""

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"row {self.id}: unknown status {self.status!r}")
        if self.against not in AGAINST:
            raise ValueError(f"row {self.id}: unknown reference kind {self.against!r}")

    @property
    def beyond(self) -> str:
        """For a ``differs`` row against a published number (:data:`PUBLISHED`): which
        tolerance it fails. ``"stated accuracy"``: beyond the
        stated accuracy (``reference/paper_values.yaml``'s ``tol``) with its whole error bar,
        the stronger finding; ``"printed digits"``: beyond half a unit of the last printed
        digit but within the stated accuracy with its whole bar (or none stated), a weaker
        one; :data:`STRADDLES` where the bar straddles the stated accuracy. Empty for any
        other row."""
        if self.status != DIFFERS or self.error is None or self.against not in PUBLISHED:
            return ""
        if not isinstance(self.tol, int | float) or isinstance(self.tol, bool):
            return ""  # decided by a bracket or a verdict, not against printed digits
        if self.stated_tol is None:
            return "printed digits"
        bar = self.error_bar if self.error_bar is not None else 0.0
        bar = float(bar) if math.isfinite(bar) else 0.0
        err, stated = abs(float(self.error)), float(self.stated_tol)
        if err - bar > stated:
            return "stated accuracy"
        return "printed digits" if err + bar <= stated else STRADDLES

    @property
    def within_stated(self) -> bool:
        """Differs beyond the printed digits but within the stated accuracy."""
        return self.stated_tol is not None and self.beyond == "printed digits"

    @property
    def defect(self) -> bool:
        """A row against a closed form, exact solution or second method that is not
        reproduced: our code is wrong somewhere."""
        return self.against == "reference" and self.status != REPRODUCED


# --- the decisions -------------------------------------------------------------------------


def by_value(reference, ours, tol, error_bar=None):
    """Status of a number ``ours`` (+- ``error_bar``) against ``reference`` +- ``tol``:
    reproduced when the whole interval ``ours +- error_bar`` lies within the tolerance, differs
    when it lies wholly outside, unresolved when it straddles; without an error bar, outside
    the tolerance is ``not reproduced``."""
    diff = abs(float(ours) - float(reference))
    if not math.isfinite(diff):
        return NOT_REPRODUCED
    if error_bar is None or not math.isfinite(error_bar):
        return REPRODUCED if diff <= tol else NOT_REPRODUCED
    if diff + error_bar <= tol:
        return REPRODUCED
    if diff - error_bar > tol:
        return DIFFERS
    return UNRESOLVED


def by_agreement(reference, ours, reference_bar, error_bar, tol):
    """Status of two independent estimates of one number, each with its error bar (a second
    method against ours): differs when they are farther apart than the sum of the bars (the
    intervals do not overlap: at least one bar is too small), reproduced when they overlap and
    the summed bar is within ``tol`` (agreement shown to that accuracy), unresolved when they
    overlap only because the bars are wider than ``tol``."""
    diff = abs(float(ours) - float(reference))
    bars = float(reference_bar) + float(error_bar)
    if not math.isfinite(diff) or math.isnan(bars):
        return NOT_REPRODUCED
    if diff > bars:  # an infinite bar (none computed) overlaps anything: unresolved
        return DIFFERS
    return REPRODUCED if bars <= tol else UNRESOLVED


def by_error(error, tol):
    """Status of a measured error against an exact reference (the error is the measurement):
    reproduced within ``tol``, else differs."""
    return REPRODUCED if error is not None and abs(float(error)) <= tol else DIFFERS


def by_verdict(claim, levels, can_differ=True):
    """Status of a yes/no ``claim`` against our verdicts ``{discretisation level: verdict}``
    (``None``: that level has no verdict). The two finest levels with a verdict decide:
    they disagree -> unresolved; they agree with the claim -> reproduced; they agree against
    it -> differs (``not reproduced`` where ``can_differ`` is false: a search that does not
    find a state cannot prove it absent). One level only: reproduced or not reproduced.
    A level whose verdict is :data:`wrinkle.path.patterns.TIED` (it hangs on which of two near-tied
    children is followed) among the two finest -> unresolved."""
    known = sorted((k, v) for k, v in levels.items() if v is not None)
    if not known:
        return NOT_REPRODUCED
    if any(v == TIED for _, v in known[-2:]):
        return UNRESOLVED
    top = known[-1][1]
    if len(known) >= 2 and known[-2][1] != top:
        return UNRESOLVED
    if bool(top) == bool(claim):
        return REPRODUCED
    return DIFFERS if len(known) >= 2 and can_differ else NOT_REPRODUCED


#: a post-critical verdict is decided only by a refinement family of at least this many
#: members (a ladder's observed convergence needs three)
FAMILY_MEMBERS = 3

#: ... or by the production pair, an exploration and its bar member (p - 1 on its mesh),
#: whose bar the discretisation study checks out of sample against p + 1
#: (:mod:`wrinkle.path.bars`, :func:`wrinkle.verify.path.pair_converged`)
PAIR_MEMBERS = 2


def by_family_verdict(claim, levels, family, can_differ=True, min_members=FAMILY_MEMBERS):
    """Status of a yes/no ``claim`` on the post-critical path: decided (:func:`by_verdict`)
    over the members ``family`` (keys of ``levels``) of a refinement family that shows its
    convergence, of at least ``min_members`` members; the two finest decide. Without
    such a family, unresolved: one discretisation, or the agreement of two members of a
    ladder that does not show convergence, is not a finding (beyond B1 the 16-node
    element's levels are percents off the converged growths)."""
    members = {k: levels[k] for k in family or () if k in levels}
    if len(members) < min_members:
        return UNRESOLVED
    return by_verdict(claim, members, can_differ)


def family_decided(levels, family, min_members=FAMILY_MEMBERS):
    """Our verdict as :func:`by_family_verdict` decides it (None: unresolved)."""
    members = {k: levels[k] for k in family or () if k in levels}
    return decided(members) if len(members) >= min_members else None


def decided(levels):
    """Our verdict from ``{discretisation: verdict}`` as :func:`by_verdict` decides it: the
    finest discretisation's where the two finest with a verdict agree (or only one has one),
    ``None`` where they disagree, one of them is :data:`wrinkle.path.patterns.TIED` or none has one
    (unresolved)."""
    known = sorted((k, v) for k, v in levels.items() if v is not None)
    if not known or (len(known) >= 2 and bool(known[-2][1]) != bool(known[-1][1])):
        return None
    if any(v == TIED for _, v in known[-2:]):
        return None
    return bool(known[-1][1])


def yes_no(verdict):
    """``"yes"``, ``"no"`` or ``"unresolved"`` (None) for a row's cell."""
    return "unresolved" if verdict is None else ("yes" if verdict else "no")


def value_row(id, quantity, reference, ours, tol, error_bar=None, **kw):
    """A number against a reference number: status :func:`by_value`, ``error`` = ours -
    reference."""
    return Row(
        id,
        quantity,
        reference,
        ours,
        by_value(reference, ours, tol, error_bar),
        tol=tol,
        error=float(ours) - float(reference),
        error_bar=error_bar,
        **kw,
    )


def agreement_row(id, quantity, reference, ours, reference_bar, error_bar, tol, **kw):
    """Two independent estimates with their bars: status :func:`by_agreement`, ``error`` =
    ours - reference, ``error_bar`` the sum of both bars."""
    return Row(
        id,
        quantity,
        reference,
        ours,
        by_agreement(reference, ours, reference_bar, error_bar, tol),
        tol=tol,
        error=float(ours) - float(reference),
        error_bar=float(reference_bar) + float(error_bar),
        **kw,
    )


def error_row(id, quantity, reference, ours, error, tol, **kw):
    """A measured error against an exact reference: status :func:`by_error`."""
    return Row(id, quantity, reference, ours, by_error(error, tol), tol=tol, error=error, **kw)


#: status precedence when one claim is decided by several points: one confirmed
#: counter-example falsifies it; a single-discretisation one only fails to reproduce it
_WORST = (DIFFERS, NOT_REPRODUCED, UNRESOLVED, REPRODUCED)


def worst(statuses):
    """The status of a claim made of several points (:data:`_WORST` order)."""
    s = set(statuses)
    return next((x for x in _WORST if x in s), REPRODUCED)


# --- the paper's numbers, with their printed digits ----------------------------------------


class Printed(float):
    """A float from the YAML that remembers how it was printed (``text``)."""

    text: str

    def __new__(cls, value, text):
        obj = super().__new__(cls, value)
        obj.text = text
        return obj


class _Loader(yaml.SafeLoader):
    pass


def _float(loader, node):
    return Printed(loader.construct_yaml_float(node), node.value)


def _int(loader, node):
    v = loader.construct_yaml_int(node)
    return Printed(v, node.value) if isinstance(v, int) and not isinstance(v, bool) else v


_Loader.add_constructor("tag:yaml.org,2002:float", _float)
_Loader.add_constructor("tag:yaml.org,2002:int", _int)


def load_paper_values(path):
    """The paper's numbers (``paper_values.yaml``); floats and ints keep their printed text.
    A missing or malformed file raises ValueError naming it."""
    p = Path(path)
    try:
        pv = yaml.load(p.read_text(), Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"paper values {path}: cannot read ({exc})") from None
    if not isinstance(pv, dict):
        raise ValueError(f"paper values {path}: not a mapping")
    return pv


def printed_tolerance(value):
    """Half a unit of the last printed digit of ``value`` (a :class:`Printed` or its text):
    ``0.458`` -> 5e-4, ``16`` -> 0.5, ``1.5e-3`` -> 5e-5."""
    text = value.text if isinstance(value, Printed) else str(value)
    mant, _, exp = text.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals + (int(exp) if exp else 0))


# --- writing -------------------------------------------------------------------------------


def check_ids(rows):
    """Every row id unique and every evidence id that names a row (no dot-free file
    names) resolved; raises ValueError naming the first dangling one."""
    ids = [r.id for r in rows]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ValueError(f"duplicate row ids: {sorted(dup)}")
    known = set(ids)
    for r in rows:
        for e in r.evidence:
            if e.startswith("#") and e[1:] not in known:
                raise ValueError(f"row {r.id}: evidence {e} names no row")


def _evidence_text(r, number):
    out = []
    for e in r.evidence:
        out.append(f"#{number[e[1:]]}" if e.startswith("#") else e)
    return "; ".join(out)


def fmt(x):
    """A cell's text: a paper number as printed (``0.4090``, not ``0.409``), floats to six
    significant digits."""
    if isinstance(x, Printed):
        return x.text
    if isinstance(x, bool | np.bool_):
        return str(bool(x))
    if x is None:
        return "-"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "nan"
        return f"{x:.6g}"
    return str(x)


def fmt_like(ours, reference):
    """``ours`` to two more decimals than the paper printed ``reference`` (so that a
    difference in its last printed digit shows), else as :func:`fmt`."""
    if isinstance(reference, Printed) and isinstance(ours, float) and math.isfinite(ours):
        mant, _, exp = reference.text.lower().partition("e")
        if not exp:
            decimals = len(mant.split(".")[1]) if "." in mant else 0
            return f"{ours:.{decimals + 2}f}"
    return fmt(ours)


def findings(rows):
    """The rows that are findings of their own (not evidence of another row)."""
    return [r for r in rows if not r.evidence_of]


def counts(rows):
    """``{status: number of findings}`` over :data:`STATUSES` (:func:`findings`), the number
    of defects (over every row: a failed check is a defect wherever it stands), of findings
    that differ only beyond the printed digits, and of evidence rows."""
    own = findings(rows)
    out = {s: sum(r.status == s for r in own) for s in STATUSES}
    out["defects"] = sum(r.defect for r in rows)
    out["within_stated"] = sum(r.within_stated for r in own)
    out["evidence_rows"] = len(rows) - len(own)
    return out


def count_line(rows):
    """The report's first line: its findings (one per row: derived numbers are evidence of
    the row they derive from) counted by kind of reference (:data:`AGAINST`) and status,
    with how many differ only beyond the printed digits (within the stated accuracy) and
    the defects."""
    parts = []
    own = findings(rows)
    for kind, words in _KINDS.items():
        group = [r for r in own if r.against == kind]
        if not group:
            continue
        c = counts(group)
        text = ", ".join(f"{c[s]} {s}" for s in STATUSES if c[s])
        if c["within_stated"]:
            text += (
                f"; {c['within_stated']} of the {c[DIFFERS]} differing only beyond the printed "
                "digits, within the paper's stated accuracy"
            )
        if kind == "reference":
            text += f"; {c['defects']} defects"
        parts.append(f"{words} {len(group)} ({text})")
    extra = len(rows) - len(own)
    return (
        f"{len(own)} findings: "
        + "; ".join(parts)
        + (f"; and {extra} rows of evidence of other rows (not counted)" if extra else "")
    )


CELL_LIMIT = 300  # characters; longer text goes to the section's details list


def _cell(x):
    return fmt(x).replace("|", "/").replace("\n", " ")


def _short(text, limit=CELL_LIMIT):
    """``text`` for a cell: as is up to ``limit`` characters, else cut with a pointer to the
    details list below the table."""
    text = _cell(text)
    return text if len(text) <= limit else text[: limit - 20].rstrip() + "... (details below)"


def _first_clause(text, limit=160):
    head = str(text).split("; ")[0].strip()
    return head if len(head) <= limit else head[: limit - 3].rstrip() + "..."


def _status_text(r, number=None):
    """The status with the tolerance a ``differs`` row fails (:attr:`Row.beyond`), and the
    row an evidence row is evidence of (``number``: row id -> its number)."""
    text = f"{r.status} (beyond the {r.beyond})" if r.beyond else r.status
    if r.evidence_of and number is not None and r.evidence_of in number:
        text += f" (evidence of #{number[r.evidence_of]})"
    return text


def _tolerance(r):
    return "-" if r.tol is None else _cell(r.tol)


def _stated(r):
    return "-" if r.stated_tol is None else _cell(r.stated_tol)


def figure_of(rows):
    """``{row id: figure key or None}`` (:mod:`wrinkle.verify.figures`)."""
    from wrinkle.verify.figures import by_figure

    d = [{"id": r.id, "row": i, "status": r.status} for i, r in enumerate(rows)]
    out = {}
    for key, group in by_figure(d).items():
        for g in group:
            out[rows[g["row"]].id] = key
    return out


def reviewer_summary(rows):
    """Markdown lines: every row that is not ``reproduced`` (defects, then differs,
    unresolved, not reproduced, claim), with its number in the full table, its figure, both
    tolerances and its evidence, before the sections."""
    number = {r.id: i for i, r in enumerate(rows, 1)}
    figure = figure_of(rows)
    order = {DIFFERS: 1, UNRESOLVED: 2, NOT_REPRODUCED: 3, CLAIM: 4}
    picked = sorted(
        (r for r in findings(rows) if r.status != REPRODUCED),
        key=lambda r: (0 if r.defect else order[r.status], number[r.id]),
    )
    out = [
        "",
        "## For the reviewer: every row that is not reproduced",
        "",
        "| # | figure | status | against | quantity | reference | ours | tolerance | stated "
        "accuracy | error bar | evidence |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in picked:
        ev = _evidence_text(r, number) or _first_clause(r.note)
        cells = (
            figure[r.id] or "other",
            _status_text(r),
            r.against,
            r.quantity,
            fmt(r.reference),
            fmt_like(r.ours, r.reference),
            _tolerance(r),
            _stated(r),
            fmt(r.error_bar),
            ev,
        )
        out.append(f"| {number[r.id]} | " + " | ".join(_short(c) for c in cells) + " |")
    if not picked:
        out.append("| - | - | - | - | every row is reproduced | - | - | - | - | - | - |")
    return out


_KINDS = {
    "paper": "against the paper",
    "literature": "against the literature",
    "reference": "against closed forms, exact solutions and second methods",
    "mesh": "against our own other discretisations and settings",
}


def _finding(r, number):
    """One differing row in words: ``#n quantity: ours against reference (which tolerance it
    fails)``."""
    beyond = f", beyond the {r.beyond}" if r.beyond else ""

    def cut(text, limit):
        text = _cell(text)
        return text if len(text) <= limit else text[: limit - 3].rstrip() + "..."

    return (
        f"#{number[r.id]} {cut(r.quantity, 140)}: ours {cut(fmt_like(r.ours, r.reference), 80)} "
        f"against {cut(fmt(r.reference), 60)}{beyond}"
    )


def summary_in_words(rows):
    """Markdown lines: what reproduces, what differs from the paper and the literature (each
    finding with its row), what stays open, then per figure, in sentences built from the
    rows (nothing typed)."""
    from wrinkle.verify.figures import FIGURES, by_figure, worst_row

    def tally(group):
        c = {s: sum(r.status == s for r in group) for s in STATUSES}
        return ", ".join(f"{c[s]} {s}" for s in STATUSES if c[s])

    number = {r.id: i for i, r in enumerate(rows, 1)}
    published = [r for r in findings(rows) if r.against in PUBLISHED]
    checks = [r for r in findings(rows) if r.against == "reference"]
    differ = [r for r in published if r.status == DIFFERS]
    out = ["", "## Summary", ""]
    out.append(
        f"- **What reproduces**: {sum(r.status == REPRODUCED for r in published)} of the "
        f"{len(published)} findings against the paper and the literature; "
        f"{sum(r.status == REPRODUCED for r in checks)} of the {len(checks)} checks against "
        "closed forms, exact solutions and second methods (a check that fails is a defect of "
        f"ours: {sum(r.defect for r in checks)})."
    )
    if differ:
        out.append(
            f"- **What differs** ({len(differ)}; {sum(r.within_stated for r in differ)} of "
            "them only beyond the printed digits, within the paper's stated accuracy; each "
            "decided by evidence stronger than the difference: an error bar smaller than it, or "
            "a converged refinement family):"
        )
        out += [f"  - {_finding(r, number)}." for r in differ]
    open_ = [r for r in published if r.status in (UNRESOLVED, NOT_REPRODUCED)]
    if open_:
        fig = figure_of(rows)
        where = {}
        for r in open_:
            where.setdefault(fig[r.id] or "other", []).append(r)
        out.append(
            f"- **What stays open** ({len(open_)}): "
            + "; ".join(f"{k}: {tally(v)}" for k, v in where.items())
            + ". `unresolved`: our evidence straddles the decision (a post-critical verdict "
            "without a converged refinement family, or two discretisations that disagree); "
            "`not reproduced`: looked for and not found, where absence cannot be shown."
        )
    number = {r.id: i for i, r in enumerate(rows, 1)}
    grouped = by_figure([{"id": r.id, "status": r.status, "row": number[r.id]} for r in rows])
    by_number = {number[r.id]: r for r in rows}
    out += ["", "Per figure (the worst row named):", ""]
    for fig in FIGURES:
        group = [by_number[g["row"]] for g in grouped[fig.key]]
        if not group:
            continue
        w = worst_row([{"status": r.status, "row": number[r.id]} for r in group])
        wr = by_number[w["row"]]
        out.append(
            f"- [{fig.key}](#{_anchor(fig)}): {len(group)} rows: {tally(group)}; worst: "
            f"#{number[wr.id]} {_cell(wr.quantity)} ({_status_text(wr)})."
        )
    return out


def _anchor(fig):
    import re

    return re.sub(r"[^a-z0-9 _-]", "", f"{fig.key}: {fig.title}".lower()).replace(" ", "-")


_COLUMNS = (
    "| # | id | quantity | against | reference | ours | error | error bar | tolerance | "
    "stated accuracy | status | evidence | run time [s] |",
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
)


def _section(title, rows, number):
    """One figure's (or the rest's) section: its table, then the details list (every note,
    and every evidence cut in the table)."""
    out = ["", f"## {title}", "", *_COLUMNS]
    details = []
    for r in rows:
        ev = _evidence_text(r, number)
        cells = (
            r.id,
            r.quantity,
            r.against,
            fmt(r.reference),
            fmt_like(r.ours, r.reference),
            r.error,
            r.error_bar,
            _tolerance(r),
            _stated(r),
            _status_text(r, number),
            ev,
            r.runtime_s,
        )
        out.append(f"| {number[r.id]} | " + " | ".join(_short(c) for c in cells) + " |")
        long_ev = len(_cell(ev)) > CELL_LIMIT
        if r.note or long_ev:
            text = _cell(r.note) + (f" Evidence: {_cell(ev)}" if long_ev else "")
            details.append(f"- #{number[r.id]} `{r.id}`: {text.strip()}")
    if details:
        out += ["", "Details:", "", *details]
    return out


def markdown(rows, scene):
    from wrinkle.verify.figures import FIGURES

    check_ids(rows)
    number = {r.id: i for i, r in enumerate(rows, 1)}
    lines = [f"# Verification report (scene `{scene}`)", "", count_line(rows) + "."]
    lines += summary_in_words(rows)
    lines += ["", "Statuses:", ""] + [f"- `{s}`: {STATUS_TEXT[s]};" for s in STATUSES]
    lines += [
        "",
        "`against`: `paper` (a difference is a finding), `literature` (another publication's "
        "computed number: likewise), `reference` (closed form, exact solution or second "
        "method: a row not reproduced is a defect of ours), `mesh` (our own other "
        "discretisation or setting of the same method: not an independent check). "
        "`tolerance`: half a unit of the paper's last printed digit (or the "
        "tolerance the row's note gives a reason for); `stated accuracy`: the accuracy "
        "`reference/paper_values.yaml` states for the number (its `tol`: the agreement a "
        "correct implementation should reach), where it states one; a `differs` row says which "
        "it fails. Evidence `#n` names row n.",
    ]
    lines += reviewer_summary(rows)
    figure = figure_of(rows)
    for fig in FIGURES:
        mine = [r for r in rows if figure[r.id] == fig.key]
        if mine:
            lines += _section(f"{fig.key}: {fig.title}", mine, number)
    rest = [r for r in rows if figure[r.id] is None]
    if rest:
        lines += _section("Other rows: accuracy studies and limits", rest, number)
    return "\n".join(lines) + "\n"


def dataset(rows):
    """The rows as a CF-style netCDF dataset (strings as variable-length text)."""
    number = {r.id: i for i, r in enumerate(rows, 1)}
    figure = figure_of(rows)

    def text(vals, long_name):
        attrs = {"units": "1", "long_name": long_name}
        return ("row",), np.array([fmt(v) for v in vals], dtype=object), attrs

    def num(vals, units, long_name):
        arr = [float(v) if isinstance(v, int | float) and v is not None else np.nan for v in vals]
        return ("row",), np.array(arr), {"units": units, "long_name": long_name}

    ds = xr.Dataset(
        {
            "id": text([r.id for r in rows], "row id"),
            "quantity": text([r.quantity for r in rows], "checked quantity"),
            "against": text([r.against for r in rows], "kind of reference: " + ", ".join(AGAINST)),
            "reference": text([r.reference for r in rows], "paper or reference value (as printed)"),
            "ours": text([r.ours for r in rows], "our value"),
            "error": num([r.error for r in rows], "1", "ours - reference"),
            "error_bar": num([r.error_bar for r in rows], "1", "our error bar"),
            "tolerance": num(
                [r.tol for r in rows],
                "1",
                "tolerance of the status decision (nan: none, or one in words: the markdown)",
            ),
            "stated_accuracy": num(
                [r.stated_tol for r in rows],
                "1",
                "the stated accuracy, reference/paper_values.yaml tol (nan: none stated)",
            ),
            "status": text([r.status for r in rows], "status: " + ", ".join(STATUSES)),
            "beyond": text(
                [r.beyond for r in rows],
                "the tolerance a differing row fails: stated accuracy | printed digits | "
                f"{STRADDLES} (empty: not differs)",
            ),
            "figure": text(
                [figure[r.id] or "" for r in rows], "paper figure or study (empty: other)"
            ),
            "note": text([r.note for r in rows], "note: how the row is computed"),
            "evidence_of": text(
                [r.evidence_of for r in rows],
                "the row this one is evidence of (empty: a finding of its own)",
            ),
            "evidence": text([_evidence_text(r, number) for r in rows], "evidence (#n: row n)"),
            "runtime_s": num([r.runtime_s for r in rows], "s", "run time of the check"),
        },
        coords={
            "row": ("row", np.arange(1, len(rows) + 1), {"units": "1", "long_name": "row number"})
        },
    )
    ds.attrs.update({f"count_{s.replace(' ', '_')}": v for s, v in counts(rows).items()})
    return ds


def write(rows, out_md, out_nc, cfg):
    """Both outputs, the markdown first built in memory (nothing partial is written)."""
    md = markdown(rows, cfg.get("scene", "?"))
    ds = dataset(rows)
    write_text(md, out_md)
    write_dataset(ds, out_nc, config=cfg)
    return counts(rows)


def rows_of(ds):
    """The rows of a report dataset (:func:`dataset`, read back) as dicts: numbers as float,
    text as str, ``row`` the row's number."""
    cols = {k: (ds[k].dtype.kind == "f", ds[k].values) for k in ds.data_vars}
    out = []
    for i, n in enumerate(ds["row"].values):
        r = {k: float(v[i]) if is_num else str(v[i]) for k, (is_num, v) in cols.items()}
        r["row"] = int(n)
        out.append(r)
    return out
