"""The house style of the figures (:mod:`wrinkle.plots.style`).

The check itself first: each rule is broken once and must be reported. Then every figure of a
built scene is drawn again, by the very commands the workflow runs (read from a Snakemake dry
run), in strict mode, where a problem is an error: the quick scene (CI builds it before it runs
this file with ``WRINKLE_REQUIRE_QUICK=1``) and the paper scene where ``results/paper`` holds a
finished run.
"""

import os
import re
import shlex
import shutil
from pathlib import Path

import matplotlib.pyplot as plt
import pytest
from conftest import snakemake_dry_run

from wrinkle import plots
from wrinkle.plots import style

ROOT = Path(__file__).resolve().parents[1]


def _problems(fig):
    try:
        return style.problems(fig)
    finally:
        plt.close(fig)


def test_a_tidy_figure_has_no_problem():
    fig, ax = plots.new_figure(width=style.COLUMN)
    ax[0, 0].plot([1, 2], [1, 2], label=r"$\mu_\mathrm{f}/\mu_\mathrm{s} = 10$")
    ax[0, 0].set(xlabel=r"$g_\mathrm{f}$", ylabel="amplitude")
    ax[0, 0].legend()
    assert _problems(fig) == []


@pytest.mark.parametrize(
    "draw, expected",
    [
        (lambda ax: ax.set_title("mu_f/mu_s = 10"), "raw text"),
        (lambda ax: ax.set_title("L = 5 L_crw, g* = 0.155"), "L_crw, g*"),
        (lambda ax: ax.text(0.5, 0.5, "tiny", fontsize=5), "below 6 pt"),
        (lambda ax: (ax.text(0.5, 0.5, "B2"), ax.text(0.5, 0.5, "B3")), "overlaps 'B3'"),
        (lambda ax: ax.text(0.95, 0.5, "a label running out"), "outside its axes"),
        (
            lambda ax: (
                ax.plot([0, 1], [0, 1], label="a line"),
                ax.legend(loc="center"),
                ax.text(0.5, 0.5, "under the legend", transform=ax.transAxes),
            ),
            "overlaps a legend",
        ),
        (lambda ax: ax.figure.set_size_inches(10, 3), "wider than the page"),
    ],
)
def test_the_check_reports_each_broken_rule(draw, expected):
    fig, ax = plots.new_figure(width=style.COLUMN)
    draw(ax[0, 0])
    found = _problems(fig)
    assert any(expected in p for p in found), found


def test_crowded_log_ticks_are_tidied_and_the_check_would_see_them():
    fig, ax = plots.new_figure(width=1.6, height=1.4)
    ax[0, 0].semilogx([1.3, 60], [0, 1])
    ax[0, 0].xaxis.set_minor_formatter(plt.matplotlib.ticker.LogFormatterSciNotation())
    before = style.problems(fig)
    style.tidy_log_axes(fig)
    after = _problems(fig)
    assert any("overlaps" in p for p in before), before
    assert after == [], after
    assert [t.get_text() for t in ax[0, 0].get_xticklabels()] == ["2", "5", "10", "20", "50"]


def test_strict_save_refuses_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(plots, "STRICT", True)
    fig, ax = plots.new_figure(width=style.COLUMN)
    ax[0, 0].set_title("mu_f")
    with pytest.raises(plots.HouseStyleError, match="mu_f"):
        plots.save(fig, tmp_path / "f")
    assert list(tmp_path.iterdir()) == []


def test_point_labels_avoid_each_other():
    fig, ax = plots.new_figure(width=style.COLUMN)
    a = ax[0, 0]
    a.plot([0, 1], [0, 1])
    plots.label_points(a, [(0.5, 0.5, "B2"), (0.505, 0.505, "B3"), (0.51, 0.5, "B4")])
    for axes, points, size in plots._PENDING.pop(fig):
        plots._place_labels(axes, points, size)
    assert _problems(fig) == []


# --- every figure of a built scene ---------------------------------------------------------

SCENES = {"quick": ["--configfile", "config/scenes/quick.yaml"], "paper": []}
FIGURE_VERBS = re.compile(r"^wrinkle (plot \S+|summary) ")


def _figure_commands(scene):
    """The ``wrinkle plot`` and ``wrinkle summary`` commands of a scene, from a dry run that
    forces every job (nothing runs)."""
    text = snakemake_dry_run("-p", "--forceall", *SCENES[scene])
    shells = re.findall(r"^Shell command: (.*)$", text, re.M)
    return [s.split(" > ")[0] for s in shells if FIGURE_VERBS.match(s)]


def _scene_built(scene):
    return (ROOT / "results" / scene / "verification.md").is_file()


@pytest.mark.parametrize("scene", list(SCENES))
def test_every_figure_of_a_built_scene_keeps_the_house_style(scene, tmp_path, monkeypatch):
    required = scene == "quick" and os.environ.get("WRINKLE_REQUIRE_QUICK") == "1"
    if not _scene_built(scene):
        if required:
            pytest.fail(f"results/{scene} is not built (WRINKLE_REQUIRE_QUICK=1)")
        pytest.skip(f"results/{scene} is not built")
    if shutil.which("wrinkle") is None:
        pytest.skip("the workflow's commands need `wrinkle`")
    from wrinkle.cli import main

    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(plots, "STRICT", True)
    commands = _figure_commands(scene)
    assert len(commands) >= 8, commands
    failed = []
    for k, command in enumerate(commands):
        argv = shlex.split(command)[1:]
        for flag in ("--stem", "--out-md"):  # written to tmp_path, never over the scene's
            if flag in argv:
                argv[argv.index(flag) + 1] = str(tmp_path / f"{k}{flag}")
        if main(argv) != 0:
            failed.append(" ".join(argv[:2]))
    assert not failed, f"figures that break the house style (stderr names why): {failed}"
