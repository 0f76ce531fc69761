"""The CLI is assembled from declarations: each verb beside its run function, each option
named after a declared quantity typed by that quantity's converter."""

import argparse

from wrinkle import cli
from wrinkle.options import QUANTITIES


def _verbs():
    p = cli.build_parser()
    sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def test_every_declared_verb_is_in_the_parser_with_its_run_function():
    verbs = _verbs()
    assert list(verbs) == list(cli.VERBS)
    for name, v in cli.VERBS.items():
        assert verbs[name].get_default("func") is v.run
        assert v.run.__name__ == "cmd_" + name.replace("-", "_")


#: options that share a quantity's name but are not that quantity (a file)
NOT_THE_QUANTITY = {("plot", "modes")}  # fig7's exploration file, not a count of modes


def test_an_option_named_after_a_quantity_is_typed_by_it():
    typed = 0
    for name, sp in _verbs().items():
        for a in sp._actions:
            if a.dest in QUANTITIES and (name, a.dest) not in NOT_THE_QUANTITY:
                assert getattr(a.type, "__name__", None) == a.dest, (name, a.dest)
                typed += 1
    assert typed >= 40  # mu_ratio, growth_ratio, nu, ... across the verbs


def test_the_bilayer_options_are_declared_once():
    for v in cli.VERBS.values():
        flags = [o.flag for o in v.options]
        assert len(flags) == len(set(flags)), v.name
        if "--mu-ratio" in flags and "--growth-ratio" in flags:
            mu = next(o for o in v.options if o.flag == "--mu-ratio")
            assert mu is cli.core.MU_RATIO


def test_the_path_stage_follows_in_g_f_with_the_one_step_policy():
    """The exploration, Fig 9's study and the state families build no continuation settings
    of their own (``Params(``), and none of them or the search writes a follow of a stable
    stretch of its own (``stop_at_instability=``): the steps and the ends of every follow in
    ``g_f`` come from wrinkle.path.follow, one definition. (The search's own settings are
    for its homotopies: the imperfect loading and the removal of the imperfection.)"""
    from pathlib import Path

    import wrinkle.path as path

    root = Path(path.__file__).parent
    for name in ("explore.py", "state_family.py", "multistability.py", "search.py"):
        text = (root / name).read_text()
        assert "stop_at_instability=" not in text, name
        assert name == "search.py" or "Params(" not in text, name
    search = (root / "search.py").read_text()
    assert "from wrinkle.path.follow import" in search and "def stable_stretch" not in search


#: the longest body a verb's run function may have: parse, call the library, write
VERB_BODY_LINES = 20


def test_every_verb_is_a_thin_call_of_the_library():
    """No verb's run function (docstring aside) is longer than VERB_BODY_LINES lines."""
    import ast
    import inspect
    import textwrap

    for name, v in cli.VERBS.items():
        fn = ast.parse(textwrap.dedent(inspect.getsource(v.run))).body[0]
        body = fn.body
        if isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
            body = body[1:]
        lines = body[-1].end_lineno - body[0].lineno + 1
        assert lines <= VERB_BODY_LINES, f"{name}: {lines} lines"


def test_the_options_and_the_material_import_nothing_of_the_path_stage():
    """The option declarations (with the config schema's family names) and the bilayer's
    material sit below the path stage: importing them loads no ``wrinkle.path`` module."""
    import subprocess
    import sys

    code = (
        "import sys, wrinkle.options, wrinkle.bilayer; wrinkle.options.schema_defs(); "
        "print(sorted(m for m in sys.modules if m.startswith('wrinkle.path')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
