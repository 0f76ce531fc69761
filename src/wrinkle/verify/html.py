"""The verification report as self-contained HTML (for ``snakemake --report``, where a
Markdown file is only a download): :func:`page`, the whole report (the count line, the status
legend, every row that is not ``reproduced`` first, then all rows, each status in its own
colour); :func:`figure_page`, the rows of one paper figure or study
(:data:`wrinkle.verify.figures.FIGURES`), shown beside that figure in the report."""

from __future__ import annotations

import html

from wrinkle.verify.figures import FIGURES, by_figure, slug
from wrinkle.verify.report import STATUS_TEXT, STATUSES, rows_of

#: colour-blind safe (Okabe-Ito) status colours, light tints for the table cells
COLOURS = {
    "reproduced": "#d9efe5",
    "differs": "#fbe0c4",
    "unresolved": "#fff3b0",
    "not reproduced": "#f6d3e4",
    "claim": "#e6e6e6",
}
COLUMNS = (
    "row",
    "id",
    "quantity",
    "against",
    "reference",
    "ours",
    "error",
    "error_bar",
    "tolerance",
    "stated_accuracy",
    "status",
    "evidence",
)


HEADINGS = {"stated_accuracy": "stated accuracy"}


def _cell(v) -> str:
    if isinstance(v, float):
        return "" if v != v else f"{v:.4g}"
    return html.escape(str(v))


def _value(r, column):
    """A row's cell (a report written before a column existed: empty); a differing row's
    status names the tolerance it fails."""
    if column == "status" and r.get("beyond"):
        return f"{r['status']} (beyond the {r['beyond']})"
    return r.get(column, "")


def _table(rows) -> list[str]:
    out = [
        "<table>",
        "<tr>"
        + "".join(f"<th>{HEADINGS.get(c, c.replace('_', ' '))}</th>" for c in COLUMNS)
        + "</tr>",
    ]
    for r in rows:
        colour = COLOURS.get(r["status"], "#ffffff")
        cells = "".join(f"<td>{_cell(_value(r, c))}</td>" for c in COLUMNS)
        out.append(f'<tr style="background:{colour}">{cells}</tr>')
    return out + ["</table>"]


_STYLE = (
    "<style>body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse}"
    " td,th{border:1px solid #bbb;padding:2px 4px;vertical-align:top} th{background:#eee}"
    "</style>"
)


def _counts(rows) -> str:
    return ", ".join(f"{sum(r['status'] == s for r in rows)} {s}" for s in STATUSES)


def figure_page(rows, scene: str, fig) -> str:
    """The HTML page of one entry ``fig`` of :data:`~wrinkle.verify.figures.FIGURES`: its
    rows (``rows``, already grouped) with their statuses, the worst first."""
    order = {s: i for i, s in enumerate(("differs", "not reproduced", "unresolved", "claim"))}
    picked = sorted(rows, key=lambda r: (order.get(r["status"], 9), r["row"]))
    head = [
        "<!DOCTYPE html>",
        '<html><head><meta charset="utf-8">',
        f"<title>{html.escape(fig.key)}: report rows, scene {html.escape(scene)}</title>",
        _STYLE + "</head><body>",
        f"<h1>{html.escape(fig.key)}: {html.escape(fig.title)}</h1>",
    ]
    if not rows:
        body = [f"<p>The scene <code>{html.escape(scene)}</code> computes none of its rows.</p>"]
    else:
        body = [
            f"<p>{len(rows)} rows: {_counts(rows)}. The whole report, with the meaning of each "
            "status: the verification report page.</p>"
        ] + _table(picked)
    return "\n".join(head + body + ["</body></html>"]) + "\n"


def figure_pages(ds, scene: str) -> dict:
    """``{file name: HTML}`` of every entry of :data:`~wrinkle.verify.figures.FIGURES`."""
    grouped = by_figure(rows_of(ds))
    return {f"{slug(f.key)}.html": figure_page(grouped[f.key], scene, f) for f in FIGURES}


def page(ds, scene: str) -> str:
    """The HTML page of a report dataset (:func:`wrinkle.verify.report.dataset`)."""
    rows = rows_of(ds)
    counts = _counts(rows)
    legend = "".join(
        f'<li><span style="background:{COLOURS[s]}">{s}</span>: {html.escape(STATUS_TEXT[s])}</li>'
        for s in STATUSES
    )
    head = [
        "<!DOCTYPE html>",
        '<html><head><meta charset="utf-8">',
        f"<title>Verification report, scene {html.escape(scene)}</title>",
        _STYLE + "</head><body>",
        f"<h1>Verification report, scene <code>{html.escape(scene)}</code></h1>",
        f"<p>{len(rows)} rows: {counts}; {int(ds.attrs.get('count_defects', 0))} defects (a row "
        "against a closed form, exact solution or second method that is not reproduced).</p>",
        f"<ul>{legend}</ul>",
        "<p><b>against</b>: <code>paper</code> (a difference is a finding), "
        "<code>literature</code> (another publication's computed number), <code>reference</code>"
        " (closed form, exact solution or second method: a row not reproduced is a defect), "
        "<code>mesh</code> (our own other discretisation). Evidence <code>#n</code> names row "
        "n.</p>",
        "<h2>Every row that is not reproduced</h2>",
    ]
    order = {s: i for i, s in enumerate(("differs", "unresolved", "not reproduced", "claim"))}
    picked = sorted(
        (r for r in rows if r["status"] != "reproduced"),
        key=lambda r: (order.get(r["status"], 9), r["row"]),
    )
    body = _table(picked) + ["<h2>All rows</h2>"] + _table(rows)
    return "\n".join(head + body + ["</body></html>"]) + "\n"
