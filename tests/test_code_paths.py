"""Results independent of the CPU's MKL code path and of the sparse solver (issue: a flat-path
secant that converged on one CPU and not on another).

Each setting runs ``tests/code_path_probe.py`` in a fresh process: MKL's conditional numerical
reproducibility modes ``MKL_CBWR`` = SSE4_2, AVX2 and AVX512 (where the CPU has AVX-512), MKL's
own choice (unset), and SuperLU instead of PARDISO. Tolerances: ``g_f`` to 1e-9 relative (the
flat-path root's rounding noise is at most ~1e-10 relative, near a Biot threshold, see
:mod:`wrinkle.fe.eigen`), ``L_crw`` to 1e-6 relative (the minimiser's stencil resolves ~1e-7,
:mod:`wrinkle.fe.width`).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

PROBE = Path(__file__).with_name("code_path_probe.py")


def _cpu_flags():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def _settings():
    flags = _cpu_flags()
    out = [("default", {})]
    out += [(f"MKL_CBWR={c}", {"MKL_CBWR": c}) for c in ("SSE4_2", "AVX2")]
    if "avx512f" in flags:
        out.append(("MKL_CBWR=AVX512", {"MKL_CBWR": "AVX512"}))
    out.append(("superlu", {"WRINKLE_SOLVER": "superlu"}))
    return out


def _probe(extra):
    env = {k: v for k, v in os.environ.items() if k not in ("MKL_CBWR", "WRINKLE_SOLVER")}
    env.update(extra)
    res = subprocess.run(
        [sys.executable, str(PROBE)], env=env, capture_output=True, text=True, timeout=600
    )
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout)


@pytest.fixture(scope="module")
def results():
    return {name: _probe(extra) for name, extra in _settings()}


def test_pardiso_and_superlu_both_exercised(results):
    solvers = {r["solver"] for r in results.values()}
    assert "superlu" in solvers
    if sys.platform == "linux" and os.uname().machine == "x86_64":
        assert "pardiso" in solvers  # the mkl wheel is a dependency there


def test_the_settings_really_change_the_arithmetic(results):
    """Not vacuous: SuperLU (another factorisation) changes the last digits somewhere."""
    values = {
        name: tuple(np.ravel(r["table2_g_f"])) + (r["g_f_cr"], r["L_crw"])
        for name, r in results.items()
    }
    assert values["superlu"] != values["default"]


def test_table2_flat_path_points_agree_across_code_paths(results):
    ref = np.array(results["default"]["table2_g_f"])
    assert ref.shape == (3, 5)
    for name, r in results.items():
        g = np.array(r["table2_g_f"])
        assert np.max(np.abs(g / ref - 1)) <= 1e-9, name


def test_width_minimisation_agrees_across_code_paths(results):
    ref = results["default"]
    for name, r in results.items():
        assert abs(r["g_f_cr"] / ref["g_f_cr"] - 1) <= 1e-9, name
        assert abs(r["L_crw"] / ref["L_crw"] - 1) <= 1e-6, name
        # each run's own error bar covers the others
        assert abs(r["L_crw"] - ref["L_crw"]) <= r["L_crw_error"] + ref["L_crw_error"], name
        assert abs(r["g_f_cr"] - ref["g_f_cr"]) <= r["g_f_cr_noise"] + ref["g_f_cr_noise"], name


def _thread_and_path_settings():
    """The code paths of :func:`_settings` plus one thread and two threads (the factorisation
    and the numba assembly sum in another order)."""
    threads = [
        (f"{n} thread{'s' * (n > 1)}", {"MKL_NUM_THREADS": str(n), "NUMBA_NUM_THREADS": str(n)})
        for n in (1, 2)
    ]
    return threads + [s for s in _settings() if s[0] != "default"]


@pytest.mark.parametrize("name, extra", _thread_and_path_settings(), ids=lambda v: str(v))
def test_noisy_root_searches_hold_on_every_code_path(name, extra):
    """The noisy-function tests of the flat-path root (``tests/test_flat_root.py``: a proven
    bracket and the distance to the clean root for every seed, tolerances in units of the
    arithmetic's resolution measured in the same process) pass under every thread count and
    MKL code path, not only on the one this suite runs on (issue 44), 40 seeds each."""
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("MKL_CBWR", "WRINKLE_SOLVER", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")
    }
    env.update(extra, WRINKLE_TEST_SEEDS="40")
    test_file = Path(__file__).with_name("test_flat_root.py")
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            str(test_file),
            "-k",
            "noisier or noise_estimate or pole",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert res.returncode == 0, f"{name}: " + res.stdout[-3000:]
