"""Verification rows built from exploration summaries (no FE)."""

import json

from wrinkle.verify import level_check_rows

CFG = {
    "path": {"mesh": 2},
    "accuracy_path": {
        "level_check": {
            "mu_ratio": 10.0,
            "growth_ratio": 1.0,
            "width_over_lcrw": 4,
            "mesh": 3,
            "max_depth": 4,
        }
    },
}


def _summary(path, modes, gs):
    pts = [
        {"mode": m, "g_f": g, "on_observable_path": True} for m, g in zip(modes, gs, strict=True)
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    # BLAS may print to stdout before the JSON: the reader skips to the first brace
    path.write_text("warning\n" + json.dumps({"runtime_s": 1.0, "bifurcation_points": pts}))
    return str(path)


def test_level_check_row_compares_the_observable_sequences(tmp_path):
    fine = _summary(tmp_path / "chk.json", ["sinusoidal", "period-doubling"], [0.119, 0.233])
    base = tmp_path / "path/mu_ratio~10/growth_ratio~1/width~4.json"
    other = _summary(tmp_path / "path/mu_ratio~2/growth_ratio~1/width~4.json", ["x"], [0.4])
    _summary(base, ["sinusoidal", "period-doubling", "anti-symmetric"], [0.119, 0.247, 0.249])
    (row,) = level_check_rows(fine, [other, str(base)], CFG)
    assert row["status"] == "pass" and "0.2470" in row["note"] and "0.2330" in row["note"]
    _summary(base, ["sinusoidal", "anti-symmetric"], [0.119, 0.232])
    (row,) = level_check_rows(fine, [other, str(base)], CFG)
    assert row["status"] == "fail"
    assert level_check_rows(fine, [other], CFG) == []  # the point was not explored


def test_a_restabilised_stretch_on_the_observable_path_is_not_off_it():
    from wrinkle.verify import _off_path_only

    obs = [0.1218, 0.156347, 0.157559]
    d = {
        "bifurcation_points": [{"g_f": g, "on_observable_path": True} for g in obs],
        "stable_off_observable_path": [
            # unstable at g*, stable exactly between B2 and B3: the observable doubling branch
            {"shape": "a", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": False},
            # stable at g*: off the path whatever its range
            {"shape": "b", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": True},
            {"shape": "c", "g_f_from": 0.14942, "g_f_to": 0.14975, "stable_at_g_star": False},
        ],
    }
    assert [s["shape"] for s in _off_path_only(d)] == ["b", "c"]
