"""The result-tree comparison (python -m wrinkle.compare)."""

import numpy as np
import pytest
import xarray as xr

from wrinkle.compare import compare_trees, main, variable_difference


def _write(path, g, mode="period-doubling", runtime=1.0):
    path.parent.mkdir(parents=True, exist_ok=True)
    xr.Dataset(
        {
            "g_f": ("point", np.asarray(g, float), {"units": "1"}),
            "mode": ("point", np.array([mode] * len(g))),
            "runtime": ((), runtime, {"units": "s"}),
        }
    ).to_netcdf(path)


def test_differences_are_relative_to_the_reference_and_skip_run_times(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    _write(a / "x" / "one.nc", [0.2, 0.4])
    _write(b / "x" / "one.nc", [0.2, 0.4 + 2e-7], runtime=9.0)
    _write(a / "two.nc", [1.0])
    _write(b / "two.nc", [1.0], mode="anti-symmetric")
    _write(a / "only_a.nc", [1.0])
    rows, only_a, only_b = compare_trees(a, b, tol=1e-6)
    by = {r[0]: r for r in rows}
    assert by["x/one.nc"][1] == pytest.approx(5e-7)  # 2e-7 / max |a| = 0.4
    assert by["x/one.nc"][2] == {}  # below the tolerance, and the run time is not compared
    assert by["two.nc"][2] == {"mode": 1.0}
    assert only_a == ["only_a.nc"] and only_b == []
    assert main([str(a), str(b), "--tol", "1e-6"]) == 1
    assert main([str(a / "x"), str(b / "x"), "--tol", "1e-6"]) == 0
    assert main([str(a / "x"), str(b / "x"), "--tol", "1e-7"]) == 1


def test_shape_and_nan_changes_count_fully():
    assert variable_difference([1.0, 2.0], [1.0]) == 1.0
    assert variable_difference([1.0, np.nan], [1.0, 2.0]) == 1.0
    assert variable_difference([np.nan], [np.nan]) == 0.0
    assert variable_difference([np.inf, 1.0], [1.0, 1.0]) == 1.0
    assert variable_difference([np.inf, 1.0], [-np.inf, 1.0]) == 1.0
    assert variable_difference([np.inf, 1.0], [np.inf, 1.0 + 1e-9]) == pytest.approx(1e-9)
    assert variable_difference([0.0, 0.0], [0.0, 1e-3]) == pytest.approx(1e-3)


def test_a_missing_root_is_one_line(tmp_path, capsys):
    assert main([str(tmp_path / "nope"), str(tmp_path)]) == 2
    assert "not a directory" in capsys.readouterr().err
