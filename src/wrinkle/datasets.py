"""Helpers of the parameter studies: xarray variables with units and long names, the
critical-state fields as variables, and process pools whose workers run one BLAS thread."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import numpy as np

MODE_CODES = {"sinusoidal": 0, "biot": 1}


def optional(x):
    return float("nan") if x is None else float(x)


def variable(dims, data, units, long_name, **extra):
    """One data variable of an xarray Dataset: ``(dims, values, {units, long_name, ...})``."""
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **extra})


def number(x):
    """``x`` as a float, ``None`` (a JSON null) as nan."""
    return np.nan if x is None else float(x)


def state_fields(states):
    return {
        "g_f_cr": ("1", "critical film growth factor g_f,cr"),
        "kh_cr": ("1", "critical wavenumber k h_f (0 = Biot mode)"),
        "eps_f_cr": ("1", "critical nominal strain of the film g_f/(1+g_f)"),
        "eps_s_cr": ("1", "critical nominal strain of the substrate g_s/(1+g_s)"),
        "g_f_local": ("1", "g_f at the local minimum kh_f > 0 (sinusoidal mode)"),
        "kh_local": ("1", "kh_f at the local minimum"),
        "L_crw_over_hf": ("1", "critical wrinkle wavelength 2 pi/kh_local in units of h_f"),
        "g_f_biot": ("1", "g_f of the Biot mode (kh_f -> 0)"),
        "runtime_s": ("s", "wall time of this critical state"),
    }


def states_to_vars(dim, states):
    out = {}
    for name, (units, long_name) in state_fields(states).items():
        vals = [optional(getattr(s, name)) for s in states]
        out[name] = variable((dim,), vals, units, long_name)
    out["mode"] = variable(
        (dim,),
        [MODE_CODES[s.mode] for s in states],
        "1",
        "critical mode",
        flag_values="0 1",
        flag_meanings="sinusoidal biot",
    )
    return out


def single_threaded_pool(workers):
    """Process pool whose workers run one BLAS thread each: the c1 solves call LAPACK, and
    two processes with two spinning BLAS threads each on two cores run ~8x slower."""
    import multiprocessing as mp
    import os

    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # read by the freshly spawned interpreters
    return ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"))
