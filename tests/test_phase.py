"""Phase-diagram assembly and the study summary, on small synthetic inputs."""

import json

import numpy as np
import pytest

from wrinkle.analytic.critical import biot_growth, biot_threshold
from wrinkle.phase import phase_dataset, phase_of
from wrinkle.summary import benchmark_table


def _run(tmp_path, mu, rg, obs, points):
    d = tmp_path / f"mu_ratio~{mu:g}" / f"growth_ratio~{rg:g}"
    d.mkdir(parents=True, exist_ok=True)
    f = d / "width~4.json"
    summary = {
        "observable_path": [{"g_f_from": a, "g_f_to": b, "pattern": p} for a, b, p in obs],
        "bifurcation_points": [
            {"label": f"B{k + 1}", "g_f": g, "mode": m, "on_observable_path": True}
            for k, (g, m) in enumerate(points)
        ],
        "runtime_s": 1.0,
    }
    f.write_text("BLAS noise first\n" + json.dumps(summary))
    return f


def test_intervals_phases_and_analytic_points(tmp_path):
    a = _run(
        tmp_path,
        10,
        1,
        [
            (0.1, 0.12, "flat"),
            (0.12, 0.25, "sinusoidal"),
            (0.25, 0.3, "period-doubling"),
            (0.3, 0.4, "crease"),
        ],
        [(0.12, "sinusoidal"), (0.25, "period-doubling"), (0.3, "anti-symmetric")],
    )
    b = _run(
        tmp_path,
        1.5,
        1,
        [(0.45, 0.57, "flat"), (0.57, 1.0, "unstable: jump")],
        [(0.57, "sinusoidal")],
    )
    kink = biot_threshold(10.0)
    ds = phase_dataset([a, b], analytic=[(10.0, kink + 1.0)], kink_mu_ratios=[10.0])
    assert list(ds.mu_ratio.values) == [1.5, 10.0, 10.0]  # sorted by (mu, r_g)
    i = 1
    assert [str(p) for p in ds.phase.values[i] if p] == [
        "flat",
        "sinusoidal",
        "period doubling",
        "crease",
    ]
    assert ds.g_to.values[i, 3] == pytest.approx(1.0)  # last phase extends to the top
    # the flat phase starts at g_f = 0 (stable below the exploration's start), the others
    # where the exploration found them
    assert ds.g_from.values[i, 0] == 0.0 and ds.g_from.values[0, 0] == 0.0
    assert ds.g_from.values[i, 1] == pytest.approx(0.12)
    assert [str(p) for p in ds.phase.values[0] if p] == ["flat", "jump"]
    # above the kink: flat up to the exact Biot growth g_B / r_g, then crease
    assert str(ds.source.values[2]) == "analytic"
    assert ds.g_to.values[2, 0] == pytest.approx(biot_growth(kink + 1.0))
    assert float(ds.kink_growth_ratio.values[0]) == pytest.approx(kink)


def test_analytic_point_below_the_kink_is_refused(tmp_path):
    a = _run(tmp_path, 10, 1, [(0.1, 0.2, "flat")], [])
    with pytest.raises(ValueError, match="not above the Biot threshold"):
        phase_dataset([a], analytic=[(10.0, 2.0)])


def test_unknown_patterns_are_kept_verbatim():
    assert phase_of("period-quadrupling") == "period quadrupling"
    assert phase_of("3.5-wave") == "3.5-wave"


def test_benchmark_table_maps_jobs_to_figures(tmp_path):
    head = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    for rel, sec in (
        ("path/mu_ratio~10/growth_ratio~1/width~4.tsv", 60.0),
        ("path/mu_ratio~10/growth_ratio~2/width~4.tsv", 50.0),
        ("fig3.tsv", 2.0),
        ("accuracy_fe.tsv", 40.0),
    ):
        f = tmp_path / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(head + f"{sec}\t0:01:00\t300.5\t1\t1\t1\t0\t0\t90\t{sec}\n")
    rows = {r[1]: r for r in benchmark_table(tmp_path)}
    assert rows["path/mu_ratio~10/growth_ratio~1/width~4"][4] == "Fig 7"
    assert rows["path/mu_ratio~10/growth_ratio~2/width~4"][4] == "Fig 8"
    assert rows["fig3"][4] == "Fig 3" and rows["accuracy_fe"][4] == "accuracy studies"
    assert np.isclose(sum(r[2] for r in rows.values()), 152.0)


def test_a_grid_of_explorations_gives_boundary_surfaces(tmp_path):
    """The 3-D diagram's surfaces: on a full (mu_f/mu_s, r_g) grid each boundary k is the g_f
    where every point leaves its k-th phase, nan where a point's path ends earlier; the
    Figs 7-8 lines (one r_g, or a ragged set) are no grid; the figure is drawn with them."""
    from wrinkle.plots.phase import boundary_surfaces, grid_of, plot_phase3d

    files = []
    for mu in (2.5, 10.0):
        for rg in (0.0, 0.5, 1.0):
            g1 = 0.1 * mu**-0.5 * (1 + rg)  # any smooth onset
            obs = [(0.0, g1, "flat"), (g1, 2 * g1, "sinusoidal")]
            if mu == 10.0:  # the stiff ratio doubles before it creases
                obs.append((2 * g1, 3 * g1, "period-doubling"))
            files.append(_run(tmp_path, mu, rg, obs, [(g1, "sinusoidal")]))
    ds = phase_dataset(files)
    mus, rgs, case = grid_of(ds)
    assert list(mus) == [2.5, 10.0] and list(rgs) == [0.0, 0.5, 1.0]
    (onset, entered), (second, then) = boundary_surfaces(ds, case)
    expected = 0.1 * np.array([[2.5], [10.0]]) ** -0.5 * (1 + rgs)
    assert onset == pytest.approx(expected, rel=1e-12)
    assert set(entered.ravel()) == {"sinusoidal"}
    assert np.isnan(second[0]).all() and second[1] == pytest.approx(2 * expected[1])
    assert set(then[1]) == {"period doubling"} and set(then[0]) == {""}
    assert grid_of(phase_dataset(files[:5])) is None  # one point missing: no full grid
    assert grid_of(phase_dataset(files[2::3])) is None  # one r_g
    ds.to_netcdf(tmp_path / "grid.nc")
    phase_dataset(files[2::3]).to_netcdf(tmp_path / "line.nc")  # a Fig 7 line beside it
    plot_phase3d([tmp_path / "line.nc", tmp_path / "grid.nc"], tmp_path / "phase3d")
    assert (tmp_path / "phase3d.png").stat().st_size > 0
