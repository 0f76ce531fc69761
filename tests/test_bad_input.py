"""Bad input never gets a traceback: every declared range swept at its boundary for every
verb, a seeded fuzz of the CLI and of the config validator, and the edge values computed."""

import argparse
import copy
import math
import random
from pathlib import Path

import pytest
import yaml

from wrinkle import cli
from wrinkle.config import ConfigError, validate_config
from wrinkle.options import QUANTITIES

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def _verbs():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def _quantity(action):
    name = getattr(action.type, "__name__", "")
    return name if name in QUANTITIES else None


def _valid(name):
    q = QUANTITIES[name]
    lo = q.lo if q.lo is not None else -1.0
    hi = q.hi if q.hi is not None else lo + 10.0
    x = lo + 0.25 * (hi - lo) if hi - lo < 100 else lo + 1.0
    return str(int(math.ceil(x)) if q.kind == "integer" else x)


def _required(verb, sp, tmp):
    """Minimal valid arguments of ``verb`` (files in ``tmp``)."""
    data = tmp / "in.json"
    data.write_text("{}")
    argv = [verb]
    for a in sp._actions:
        if not (a.required or (not a.option_strings and a.dest != "help")):
            continue
        if a.dest in cli.core.OUTPUT_ARGS:
            val = [str(tmp / f"out_{a.dest}")]
        elif a.dest in cli.core.INPUT_FILE_ARGS or a.dest in cli.core.INPUT_LIST_ARGS:
            val = ["k=" + str(data)] if verb == "verify" else [str(data)]
        elif a.dest == "benchmarks":
            val = [str(tmp)]
        elif a.choices:
            val = [next(iter(a.choices))]
        elif _quantity(a):  # the upper end of an ordered pair above its lower end
            v = _valid(_quantity(a))
            val = [str(float(v) + 1) if a.dest in ("mu_max", "rg_max", "hi") else v]
        elif a.dest == "mu_ratios":
            val = ["2.5"]
        else:
            val = ["1"]
        argv += (a.option_strings[:1] if a.option_strings else []) + val
    return argv


def _refused_cleanly(argv, capsys, tmp):
    """Parse ``argv``: accepted -> the namespace; refused -> exit 2 with one line."""
    before = set(tmp.iterdir())
    try:
        args = cli.parse(argv)
    except SystemExit as exc:
        err = capsys.readouterr().err
        assert exc.code == 2, (argv, err)
        assert err.count("\n") == 1 and "Traceback" not in err, (argv, err)
        assert set(tmp.iterdir()) == before, argv  # nothing left behind
        _refused_cleanly.last = err
        return None
    return args


def _numeric_options():
    for verb, sp in _verbs().items():
        for a in sp._actions:
            if a.option_strings and _quantity(a):
                yield verb, sp, a


def test_every_declared_range_is_swept_at_its_boundary(tmp_path, capsys):
    n = 0
    for verb, sp, a in _numeric_options():
        name, flag = _quantity(a), a.option_strings[0]
        q = QUANTITIES[name]
        base = _required(verb, sp, tmp_path)
        if flag in base:  # a required one: replace its value
            i = base.index(flag)
            base = base[:i] + base[i + 2 :]
        step = 1 if q.kind == "integer" else 1e-9
        edges = [b for b in (q.lo, q.hi) if b is not None]
        for e in edges:
            for x in (e - step * max(1, abs(e)), e, e + step * max(1, abs(e))):
                if q.kind == "integer":
                    x = int(round(x))
                text = repr(x)
                args = _refused_cleanly(base + [flag, text], capsys, tmp_path)
                allowed = q.why_not(x) is None
                if args is None and allowed:  # allowed alone, refused with its pair
                    assert "must be < --" in _refused_cleanly.last, (verb, flag, text)
                else:
                    assert (args is not None) == allowed, (verb, flag, text)
                n += 1
    assert n > 150  # every verb's every declared option


WEIRD = ["nan", "inf", "-inf", "NaN", "-0", "0", "-1", "1e308", "1e-308", "abc", "", "1e", "0x10"]
WEIRD += ["True", "None", "[1]", "1,2", "2.5.1", " 3", "1e400", "-1e400", "999999999999999999999"]


def test_fuzz_the_cli_no_traceback(tmp_path, capsys):
    rng = random.Random(20261217)
    options = list(_numeric_options())
    for _ in range(600):
        verb, sp, a = rng.choice(options)
        flag = a.option_strings[0]
        if rng.random() < 0.6:
            text = rng.choice(WEIRD)
        elif rng.random() < 0.5:
            text = f"{rng.choice('-+')}{rng.uniform(1, 10):.6f}e{rng.randint(-320, 320)}"
        else:
            text = str(rng.randint(-(10**6), 10**6))
        base = _required(verb, sp, tmp_path)
        if flag in base:
            i = base.index(flag)
            base = base[:i] + base[i + 2 :]
        args = _refused_cleanly(base + [flag, text], capsys, tmp_path)
        if args is not None:  # accepted: it must be a value the declaration allows
            value = getattr(args, a.dest)
            value = value[0] if isinstance(value, list) else value
            assert QUANTITIES[_quantity(a)].why_not(value) is None, (verb, flag, text)


@pytest.mark.parametrize(
    "argv",
    [
        ["sweep-mu", "--mu-min", "5", "--mu-max", "2", "--num", "4", "--out", "o.nc"],
        ["landscape", "--rg-min", "3", "--rg-max", "1", "--out", "o.nc"],
        ["transition-point", "--lo", "30", "--hi", "2"],
        ["fe-verdicts", "--mu-ratios", ",", "--out", "o.nc"],
        ["curve", "--mu-ratio", "2.5", "--growth-ratio", "1", "--kh", "0.01:3:1000000000000"],
        ["curve", "--mu-ratio", "2.5", "--growth-ratio", "1", "--kh", "3:1:10", "--out", "o"],
    ],
)
def test_inconsistent_or_oversized_options_are_refused(argv, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert _refused_cleanly(argv, capsys, tmp_path) is None


def test_library_refusals_exit_2_with_one_line(tmp_path, capsys):
    """A model too large for the machine and a bracket without a meeting point are refused
    before any factorisation, one line, exit 2 (before: 17.6 GiB / a TypeError on None)."""
    argv = ["fe-eigen", "--mu-ratio", "10", "--growth-ratio", "1", "--length", "1e4"]
    assert cli.main(argv + ["--depth", "300", "--mesh", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "model too large" in err
    assert cli.main(["transition-point", "--lo", "100", "--hi", "200"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no c1 = 0 boundary at mu_f/mu_s = 100" in err


def test_c1_above_the_biot_threshold_is_labelled(capsys):
    out = cli.analytic.cmd_c1(cli.parse(["c1", "--mu-ratio", "10", "--growth-ratio", "6.07"]))
    assert out["critical_mode"] == "biot" and out["supercritical"] is None
    assert out["g_f_cr"] < out["g_f_local"] and "Biot mode is critical" in out["note"]
    out = cli.analytic.cmd_c1(cli.parse(["c1", "--mu-ratio", "10", "--growth-ratio", "1"]))
    assert out["critical_mode"] == "sinusoidal" and out["supercritical"] is True
    assert not out["nu_beyond_resolved_limit"]
    out = cli.analytic.cmd_c1(
        cli.parse(["c1", "--mu-ratio", "10", "--growth-ratio", "1", "--nu", "0.4999999"])
    )
    assert out["nu_beyond_resolved_limit"]


@pytest.mark.parametrize("nu", ["-0.999", "0", "0.4999"])
@pytest.mark.parametrize(("mu", "rg"), [("1e-3", "1"), ("1e4", "1"), ("10", "0"), ("10", "1e3")])
def test_edge_values_compute_or_refuse_in_one_line(nu, mu, rg, capsys):
    """The critical state at the corners of the declared ranges: a finite result (exit 0) or
    one line (exit 1: no wrinkling state there)."""
    code = cli.main(["critical", "--mu-ratio", mu, "--growth-ratio", rg, "--nu", nu, "--json"])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    if code == 0:
        import json

        d = json.loads(out)
        assert math.isfinite(d["g_f_cr"]) and d["g_f_cr"] > 0
    else:
        assert code == 1 and err.count("\n") == 1, err


def _leaves(x, path=()):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _leaves(v, (*path, i))
    elif isinstance(x, int | float) and not isinstance(x, bool):
        yield path


def _set(cfg, path, value):
    for k in path[:-1]:
        cfg = cfg[k]
    cfg[path[-1]] = value


def test_fuzz_the_config_validator():
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    validate_config(copy.deepcopy(cfg), SCHEMA)
    leaves = list(_leaves(cfg))
    rng = random.Random(7)
    weird = [
        float("nan"),
        float("inf"),
        -float("inf"),
        -1,
        0,
        1e308,
        -1e-9,
        7,
        2.5,
        "x",
        None,
        True,
    ]
    refused = 0
    for _ in range(400):
        c = copy.deepcopy(cfg)
        _set(c, rng.choice(leaves), rng.choice(weird))
        try:
            validate_config(c, SCHEMA)
        except ConfigError as exc:
            assert "\n" not in str(exc) and ":" in str(exc)
            refused += 1
    assert refused > 200
    for bad in (float("nan"), float("inf")):
        c = copy.deepcopy(cfg)
        c["fe"]["fig3_mu_ratios"].append(bad)
        with pytest.raises(ConfigError, match=r"fe.fig3_mu_ratios.\d+: must be a finite number"):
            validate_config(c, SCHEMA)


def test_config_readme_is_generated_from_the_schema():
    from wrinkle.config import config_reference

    text = (ROOT / "config" / "README.md").read_text()
    assert text == config_reference(SCHEMA), "run: python -m wrinkle.config > config/README.md"
    assert "| `nu` | number in (-1, 0.5) | Poisson ratio of film and substrate |" in text


def test_version_help_and_quiet(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0 and "wrinkle 0." in capsys.readouterr().out
    missing = [
        f"{verb} {a.option_strings[0]}"
        for verb, sp in _verbs().items()
        for a in sp._actions
        if a.option_strings and not a.help
    ]
    assert not missing, missing
    assert cli.main(["-q", "critical", "--mu-ratio", "10", "--growth-ratio", "1"]) == 0
    import logging

    assert logging.getLogger().level == logging.WARNING
    assert cli.main(["-v", "critical", "--mu-ratio", "10", "--growth-ratio", "1"]) == 0
    assert logging.getLogger().level == logging.DEBUG


def test_the_dense_grid_is_checked_against_the_biot_threshold():
    """config/scenes/dense.yaml validates; a growth ratio at or above a grid ratio's Biot
    threshold (1.3786 at mu_f/mu_s = 1.5, nu = 0.49) is refused in one line naming the
    field."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    dense = yaml.safe_load((ROOT / "config" / "scenes" / "dense.yaml").read_text())
    cfg["path"]["grid"] = dense["path"]["grid"]
    validate_config(copy.deepcopy(cfg), SCHEMA)
    cfg["path"]["grid"]["growth_ratios"].append(1.4)
    with pytest.raises(ConfigError, match=r"^path.grid.growth_ratios: 1.4 is not below .* 1.379"):
        validate_config(cfg, SCHEMA)
