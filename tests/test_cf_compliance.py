"""netCDF outputs pass the CF-1.11 compliance checker with no error (high-priority failure).

Always on a dataset written by :func:`wrinkle.io.write_dataset` (coordinates, a flag
variable, NaN data); on every file of ``results/quick`` when it exists, which `.ci/run`
requires after running the quick scene (``WRINKLE_REQUIRE_QUICK=1``)."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from wrinkle.io import write_dataset

ROOT = Path(__file__).resolve().parents[1]
QUICK = ROOT / "results" / "quick"

pytest.importorskip("compliance_checker")


def errors(path):
    """The checker's high-priority failures of ``path``: ``[(section, messages)]``."""
    out = subprocess.run(
        ["compliance-checker", "--test=cf:1.11", "--format=json", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    report = json.loads(out.stdout)["cf:1.11"]
    return [
        (x["name"], x["msgs"]) for x in report["high_priorities"] if x["value"][0] < x["value"][1]
    ]


def test_a_written_dataset_is_cf_compliant(tmp_path):
    mode = np.array([0, 1, 0])
    ds = xr.Dataset(
        {
            "mode": (
                ("mu_ratio",),
                mode,
                {
                    "units": "1",
                    "long_name": "mode",
                    "flag_values": "0 1",
                    "flag_meanings": "sinusoidal biot",
                },
            ),
            "g_f": (("mu_ratio",), [0.1, np.nan, 0.3], {"units": "1", "long_name": "g_f"}),
        },
        coords={"mu_ratio": ("mu_ratio", [1.0, 2.0, 3.0], {"units": "1", "long_name": "mu"})},
    )
    path = write_dataset(ds, tmp_path / "t.nc")
    assert errors(path) == []
    back = xr.open_dataset(path)
    assert back.attrs["Conventions"] == "CF-1.11" and back.attrs["history"]
    assert back["mode"].attrs["flag_values"].dtype == mode.dtype


def quick_files():
    return sorted(QUICK.rglob("*.nc")) if QUICK.is_dir() else []


def test_the_quick_scene_files_are_cf_compliant():
    files = quick_files()
    if not files:
        if os.environ.get("WRINKLE_REQUIRE_QUICK"):
            pytest.fail("results/quick has no netCDF files: run the quick scene first")
        pytest.skip("no quick-scene results here (.ci/run checks them after the scene)")
    bad = {str(f.relative_to(ROOT)): e for f in files if (e := errors(f))}
    assert not bad, bad
