"""Every workflow rule that runs something has a `log:` and a `benchmark:` directive."""

import re
import subprocess
import sys
from pathlib import Path

from conftest import snakemake_dry_run

ROOT = Path(__file__).resolve().parents[1]
RULE = re.compile(r"^(?:rule|checkpoint)\s+(\w+)\s*:", re.M)
RUNS = re.compile(r"^\s+(?:shell|run|script|notebook|wrapper):", re.M)


def rules_missing(path: Path) -> list[str]:
    text = path.read_text()
    heads = list(RULE.finditer(text))
    out = []
    for i, m in enumerate(heads):
        end = heads[i + 1].start() if i + 1 < len(heads) else len(text)
        body = re.split(r"^\S", text[m.end() : end], maxsplit=1, flags=re.M)[0]
        if not RUNS.search(body):  # aggregation rules such as `all`
            continue
        for d in ("log", "benchmark"):
            if not re.search(rf"^\s+{d}:", body, re.M):
                out.append(f"{path.name}: rule {m.group(1)} has no {d}")
    return out


def test_every_rule_has_log_and_benchmark():
    files = [ROOT / "workflow" / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    assert len(files) > 1
    missing = [line for f in files for line in rules_missing(f)]
    assert not missing, "\n".join(missing)


def test_checker_sees_a_missing_log(tmp_path):
    f = tmp_path / "x.smk"
    f.write_text('rule x:\n    output:\n        "a"\n    benchmark:\n        "b"\n    shell:\n')
    assert rules_missing(f) == ["x.smk: rule x has no log"]


def test_quick_scene_runs_no_fig9_jobs():
    # the quick scene has no Fig 9: its searches and their checks on other meshes are left out

    text = snakemake_dry_run("-F", "--configfile", "config/scenes/quick.yaml")
    jobs = re.findall(r"^rule (\w+):", text, re.M)
    assert "verify" in jobs and "fig5" in jobs
    assert not {"multistability", "multistability_search_check", "path_level_check"} & set(jobs)


def test_lint_is_clean_but_for_the_environment_note():
    """`snakemake --lint` finds nothing but the conda/container note (environment-notes.md:
    the workflow runs the pip-installed package)."""
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", "--lint", "-n"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    text = out.stdout + out.stderr
    lints = {line.strip() for line in text.splitlines() if line.startswith("    * ")}
    assert lints <= {"* Specify a conda environment or container for each rule.:"}, lints


def test_the_generated_docs_blocks_that_need_no_run_are_current():
    """The package map, the CLI reference and every block drawn from the recorded paper run
    (``docs/results/paper/``) are what ``wrinkle docs`` writes (CI checks the quick scene's
    blocks after building it)."""
    from wrinkle import docgen
    from wrinkle.cli import build_parser

    def recorded_or_code(key):
        name, *args = key.split(":")
        return name in ("layout", "cli", "benchmarks") or (
            bool(args) and (docgen.ROOT / docgen.RECORDED / args[0]).is_dir()
        )

    stale = docgen.run(write=False, only=recorded_or_code, parser=build_parser())
    assert stale == ([], []), "run: wrinkle docs"


def _search_commands(overlay, tmp_path, verb="multistability", targets=()):
    """The ``wrinkle <verb>`` commands of the paper scene's dry run (of ``targets``, default
    the scene) with ``overlay`` (YAML) merged over the config."""
    f = tmp_path / "overlay.yaml"
    f.write_text(overlay)
    text = snakemake_dry_run(*targets, "-F", "-p", "--configfile", str(f))
    return sorted(re.findall(rf"wrinkle {verb} .*$", text, re.M))


def test_fig9s_families_do_not_enter_its_searches(tmp_path):
    # the families at Fig 9's widths are jobs of their own: setting them (or the checks on
    # other meshes) must not change the searches' commands, so not rerun their 30 min
    verbs = "multistability(?:-part|-merge)?"
    base = _search_commands("scene: paper\n", tmp_path, verbs)
    # the 3 searches (their repeats on level 3 are on demand), each in parts: the
    # exploration, one part per dent layout (3 at L = 5, 4 at 6, 5 at 7 with the paper's
    # 4 + 3 layout) and one for the deflated searches, and their merge
    assert sum("--part explore " in c for c in base) == 3
    assert sum("multistability-merge " in c for c in base) == 3
    assert sum("--part homotopy-" in c for c in base) == 12
    assert sum("--part deflation-0 " in c for c in base) == 3 and len(base) == 21
    other = "scene: paper\nmultistability:\n  families: []\n  check_meshes: []\n"
    assert _search_commands(other, tmp_path, verbs) == base
    # the deflated searches' seeds dealt over 4 jobs per width, merged by the same rule
    split = _search_commands(
        "scene: paper\nmultistability:\n  deflation_parts: 4\n", tmp_path, verbs
    )
    assert len(split) == 30 and sum("--part deflation-3 " in c for c in split) == 3
    merges = [c for c in split if c.startswith("wrinkle multistability-merge ")]
    assert all(c.count("/part~deflation-") == 4 for c in merges)
    on_demand = (ROOT / "config/scenes/paper-on-demand.yaml").read_text()
    more = _search_commands(on_demand, tmp_path, verbs)
    # + 3 deflated and 2 aimed repeats, one job each
    assert len(more) == 26 and set(base) < set(more)
    assert sum(c.startswith("wrinkle multistability --") for c in more) == 5


def test_fig9s_search_states_are_followed_on_the_p_family_on_demand(tmp_path):
    # `snakemake convergence`: each width's kept states on the p family's three members (one
    # job each) and one study; with on_demand_in_report the report and Fig 9 take them
    runs = _search_commands("scene: paper\n", tmp_path, "search-states", ["convergence"])
    members = [c for c in runs if "--member " in c]
    assert len(members) == 9 and len(runs) == 12
    assert {re.search(r"--member (\S+)", c).group(1) for c in members} == {"3p3", "3p4", "3p5"}
    # each member starts from the previous one's states (3p3 from the search's only)
    seeds = {
        re.search(r"width~(\d+).nc --member (\S+)", c).groups(): re.search(r"--seed (\S+)", c)
        for c in members
    }
    assert all((seeds[w, "3p3"] is None) for w in ("5", "6", "7"))
    assert seeds["6", "3p5"].group(1).endswith("width~6/states~p/member~3p4.nc")
    assert seeds["7", "3p4"].group(1).endswith("width~7/states~p/member~3p3.nc")
    assert all("--states results/paper/multistability/width~" in c for c in runs)
    on = "scene: paper\nconvergence:\n  on_demand_in_report: true\n  on_demand_families: []\n"
    fig9 = _search_commands(on, tmp_path, "plot fig9")
    assert len(fig9) == 1 and fig9[0].count("states~p.nc") == 3 and "family~p.nc" in fig9[0]
    verify = _search_commands(on, tmp_path, "verify")
    assert len(verify) == 1 and "multistability_states=" in verify[0]
    scene = _search_commands("scene: paper\n", tmp_path, "verify")[0]
    assert "states~p" not in scene  # the default report: the bar pair's states only


def test_fig9s_search_states_are_followed_on_the_bar_pair_by_default(tmp_path):
    # the default target: each width's kept states on the bar member, then on the production
    # (seeded from the bar member's), one study each, into the report and Fig 9
    runs = _search_commands("scene: paper\n", tmp_path, "search-states")
    members = [c for c in runs if "--member " in c]
    assert len(members) == 6 and len(runs) == 9
    assert {re.search(r"--member (\S+)", c).group(1) for c in members} == {"wave6p4", "wave6p5"}
    seeds = [c for c in members if "--seed " in c]
    assert len(seeds) == 3 and all("--member wave6p5" in c for c in seeds)
    assert all("states~bar/member~wave6p4.nc" in c for c in seeds)
    assert all("--family bar" in c for c in runs if "--members " in c)
    verify = _search_commands("scene: paper\n", tmp_path, "verify")[0]
    assert verify.count("states~bar.json") == 3
    fig9 = _search_commands("scene: paper\n", tmp_path, "plot fig9")[0]
    assert fig9.count("states~bar.nc") == 3
    off = "scene: paper\nmultistability:\n  bar: none\n"
    assert not _search_commands(off, tmp_path, "search-states")
