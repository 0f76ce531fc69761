"""Command line, configuration validation, netCDF provenance and atomic writes."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from wrinkle import io
from wrinkle.cli import main
from wrinkle.config import ConfigError, validate_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def run_cli(capsys, *args):
    rc = main(list(args))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_critical_json_keys(capsys):
    rc, out, _ = run_cli(capsys, "critical", "--mu-ratio", "10", "--growth-ratio", "1", "--json")
    assert rc == 0
    d = json.loads(out)
    assert set(d) == {
        "mu_ratio",
        "growth_ratio",
        "nu",
        "g_f_cr",
        "kh_cr",
        "eps_f_cr",
        "eps_s_cr",
        "mode",
        "g_f_local",
        "kh_local",
        "L_crw_over_hf",
        "g_f_biot",
        "runtime_s",
    }
    assert d["mode"] == "sinusoidal" and d["nu"] == 0.49
    assert d["L_crw_over_hf"] == pytest.approx(2 * np.pi / d["kh_cr"])


def test_critical_nulls(capsys):
    _, out, _ = run_cli(capsys, "critical", "--mu-ratio", "10", "--growth-ratio", "0", "--json")
    assert json.loads(out)["g_f_biot"] is None
    _, out, _ = run_cli(capsys, "critical", "--mu-ratio", "2.5", "--growth-ratio", "3", "--json")
    d = json.loads(out)
    assert d["mode"] == "biot" and d["kh_local"] is None and d["L_crw_over_hf"] is None


def test_biot_threshold_and_asymptotic(capsys):
    _, out, _ = run_cli(capsys, "biot-threshold", "--mu-ratio", "2.5", "--json")
    assert json.loads(out)["growth_ratio"] == pytest.approx(2.063, abs=2e-3)
    _, out, _ = run_cli(capsys, "biot-threshold", "--mu-ratio", "1", "--json")
    # mu_f = mu_s: the Biot mode takes over exactly when the substrate outgrows the film
    assert json.loads(out)["growth_ratio"] == pytest.approx(1.0, abs=1e-6)
    _, out, _ = run_cli(
        capsys,
        "asymptotic",
        "--mu-ratio",
        "50",
        "--growth-ratio",
        "1",
        "--order",
        "first",
        "--json",
    )
    d = json.loads(out)
    assert set(d) >= {"eps_f_cr", "kh_cr"}


def test_curve_writes_netcdf_with_provenance(tmp_path, capsys):
    out = tmp_path / "c.nc"
    rc, _, _ = run_cli(
        capsys,
        "curve",
        "--mu-ratio",
        "2.5",
        "--growth-ratio",
        "2",
        "--kh",
        "0.01:3:20",
        "--out",
        str(out),
    )
    assert rc == 0
    ds = io.open_dataset(out)
    assert ds.sizes["kh"] == 20
    for k in ("wrinkle_version", "git_commit", "config", "runtime_s", "created"):
        assert k in ds.attrs
    assert ds.g_f.attrs["units"] == "1" and "long_name" in ds.g_f.attrs
    assert json.loads(ds.attrs["config"])["mu_ratio"] == 2.5


MULTI = ["multistability", "--mu-ratio", "10", "--growth-ratio", "2.5", "--width-over-lcrw", "7"]
MULTI += ["--out", "x.nc"]


@pytest.mark.parametrize(
    "args,field",
    [
        (["critical", "--mu-ratio", "-1", "--growth-ratio", "1"], "--mu-ratio"),
        (["critical", "--mu-ratio", "0", "--growth-ratio", "1"], "--mu-ratio"),
        (["critical", "--mu-ratio", "2", "--growth-ratio", "-0.5"], "--growth-ratio"),
        (["critical", "--mu-ratio", "2", "--growth-ratio", "1", "--nu", "0.5"], "--nu"),
        (["critical", "--mu-ratio", "2", "--growth-ratio", "1", "--nu", "-1"], "--nu"),
        (["critical", "--mu-ratio", "abc", "--growth-ratio", "1"], "--mu-ratio"),
        (
            ["curve", "--mu-ratio", "2", "--growth-ratio", "1", "--kh", "3:1:5", "--out", "X"],
            "--kh",
        ),
        (MULTI + ["--layout", "0,4,8"], "--layout"),  # outside the 7-wavelength model
        (MULTI + ["--discretisation", "wave7p5"], "--discretisation"),  # not in the catalogue
        (MULTI + ["--discretisation", "wave6p5", "--degree", "4"], "--discretisation"),
        (MULTI + ["--discretisation", "wave6p5", "--mesh", "3"], "--discretisation"),
        (MULTI + ["--discretisation", "wave6p5", "--mesh", "2"], "--discretisation"),
        (MULTI + ["--layout", "0,x"], "--layout"),
        # files: refused before computing (unwritable or invalid --out, missing inputs)
        (["fe-width", "--mu-ratio", "10", "--growth-ratio", "1", "--out", "/sys/F.nc"], "--out"),
        (["fe-width", "--mu-ratio", "10", "--growth-ratio", "1", "--out", "."], "--out"),
        (["fe-width", "--mu-ratio", "10", "--growth-ratio", "1", "--out", ""], "--out"),
        (
            ["curve", "--mu-ratio", "2", "--growth-ratio", "1", "--out", "/etc/hostname/x.nc"],
            "--out",
        ),
        (
            ["table2", "--paper-values", "no.yaml", "--out-md", "t.md", "--out-nc", "t.nc"],
            "no.yaml",
        ),
        (["plot", "fig5", "missing.nc", "--stem", "f"], "missing.nc"),
        (
            ["verify", "--paper-values", "no.yaml", "--inputs", "a=b.nc"]
            + ["--out-md", "v.md", "--out-nc", "v.nc"],
            "--paper-values",
        ),
        (["summary", "--benchmarks", "nodir", "--out-md", "s.md", "--stem", "s"], "--benchmarks"),
    ],
)
def test_bad_cli_input_one_line(args, field, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    p = subprocess.run([sys.executable, "-m", "wrinkle.cli", *args], capture_output=True, text=True)
    assert p.returncode != 0
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0]
    assert not any(tmp_path.iterdir())  # no output left behind


def test_atomic_write_leaves_nothing_on_failure(tmp_path, monkeypatch):
    ds = xr.Dataset({"x": (("i",), np.arange(3.0), {"units": "1"})})
    target = tmp_path / "out.nc"

    def boom(self, path, **kw):
        Path(path).write_bytes(b"partial")
        raise RuntimeError("killed mid-write")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError):
        io.write_dataset(ds, target)
    assert list(tmp_path.iterdir()) == []


def test_dataset_without_units_is_refused(tmp_path):
    ds = xr.Dataset({"x": (("i",), np.arange(3.0))})
    with pytest.raises(ValueError, match="units"):
        io.write_dataset(ds, tmp_path / "o.nc")
    assert list(tmp_path.iterdir()) == []


def _paper_config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_shipped_configs_validate():
    cfg = _paper_config()
    validate_config(cfg, SCHEMA)
    quick = yaml.safe_load((ROOT / "config" / "scenes" / "quick.yaml").read_text())
    from snakemake.utils import update_config  # the merge `--configfile` applies

    update_config(cfg, quick)
    validate_config(cfg, SCHEMA)


@pytest.mark.parametrize(
    "mutate,field",
    [
        (lambda c: c.update(nu=0.5), "nu"),
        (lambda c: c.update(nu=-1.5), "nu"),
        (lambda c: c["fig5"].update(mu_ratio=0), "fig5.mu_ratio"),
        (lambda c: c["fig4"]["panels"][0].update(mu_ratio=-2), "fig4.panels.0.mu_ratio"),
        (lambda c: c["fig5"].update(growth_ratios=[-1.0]), "fig5.growth_ratios.0"),
        (lambda c: c.update(colour="red"), "colour"),
        (lambda c: c["fig3"].update(extra=1), "extra"),
        (lambda c: c["fig3"]["mu_ratio"].update(min=60.0), "fig3.mu_ratio"),
    ],
)
def test_bad_config_names_field(mutate, field):
    cfg = _paper_config()
    mutate(cfg)
    with pytest.raises(ConfigError) as exc:
        validate_config(cfg, SCHEMA)
    msg = str(exc.value)
    assert field in msg and "\n" not in msg


@pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")
def test_snakemake_rejects_bad_config_before_running(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scene: bad\nnu: 0.7\n")
    p = subprocess.run(
        ["snakemake", "-n", "-c1", "--configfile", str(bad)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert p.returncode != 0
    assert "config error: nu: must be < 0.5, got 0.7" in p.stderr
    assert not (ROOT / "results" / "bad").exists()


@pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")
def test_fig5_target_needs_only_its_curves(tmp_path):
    p = subprocess.run(
        ["snakemake", "-n", "-c1", "-F", "fig5", "--configfile", "config/scenes/quick.yaml"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    text = p.stdout + p.stderr
    assert "kh_curve" in text and "fig5" in text
    for other in ("critical_uniform", "critical_growth", "accuracy_critical", "verify"):
        assert other not in text


def test_outputs_follow_the_umask(tmp_path):
    """Results are written atomically with the mode open() would give them (not mkstemp's
    0600): group-readable under umask 022 and 027, private under 077."""
    import os
    import stat

    from wrinkle.io import write_text

    old = os.umask(0o022)
    try:
        for mask, mode in ((0o022, 0o644), (0o027, 0o640), (0o077, 0o600)):
            os.umask(mask)
            out = write_text("x\n", tmp_path / f"m{mask:o}.md")
            assert stat.S_IMODE(out.stat().st_mode) == mode
    finally:
        os.umask(old)


def test_verify_inputs_are_checked_per_path(tmp_path):
    """``key=a.nc,b.nc`` lists (and empty ones, ``paths=``) as the workflow passes them."""
    import argparse

    from wrinkle.cli import preflight

    a = tmp_path / "a.nc"
    a.write_text("x")
    ns = argparse.Namespace(verb="verify", inputs=[f"w={a},{a}", "paths="], out_md=None)
    assert preflight(ns) is None
    ns.inputs = [f"w={a},{tmp_path / 'b.nc'}"]
    assert "b.nc" in preflight(ns)


def test_a_named_discretisation_is_its_mesh_and_degree(capsys):
    """``--discretisation 3p4`` runs what ``--mesh 3 --degree 4`` runs (the same eigenvalue to
    the last digit) and records its name; ``wave6p5`` (6 elements per wavelength, off the
    ladder of mesh levels) records no ladder level."""
    from wrinkle.fe.families import discretisation, identity

    eig = ["fe-eigen", "--mu-ratio", "10", "--growth-ratio", "1", "--length", "12"]
    eig += ["--depth", "40", "--modes", "1", "--json"]
    runs = [
        json.loads(run_cli(capsys, *eig, *extra)[1])
        for extra in (["--discretisation", "3p4"], ["--mesh", "3", "--degree", "4"])
    ]
    assert runs[0]["modes"][0]["g_f"] == runs[1]["modes"][0]["g_f"]
    assert runs[0]["discretisation"] == runs[1]["discretisation"] == "3p4"
    assert (runs[0]["mesh_level"], runs[0]["element_degree"]) == (3, 4)
    assert identity(3, 3) == {"discretisation": "3p3", "mesh_level": 3, "element_degree": 3}
    assert identity(discretisation("wave8").level, 4)["discretisation"] == "3p4"  # canonical
    assert identity(discretisation("wave6p5").level, 5) == {
        "discretisation": "wave6p5",
        "mesh_level": None,
        "element_degree": 5,
    }
    assert identity(0, 6)["discretisation"] == "0p6"  # a ladder level outside the catalogue
