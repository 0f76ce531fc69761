"""Symmetric indefinite ``L D L^T`` with inertia by MKL PARDISO (``mtype = -2``), via ctypes.

PARDISO's supernodal ``L D L^T`` (METIS nested dissection, Bunch-Kaufman pivoting inside
supernodes) factorises the 14.5k-dof bilayer tangents about 4x faster than SuperLU's ``L U``
(``benchmarks/bench_solvers.py``). Inertia: by Sylvester's law the 1x1 and 2x2 pivots of
``D`` carry it, reported as ``iparm(22)`` / ``iparm(23)`` (positive / negative eigenvalues). A
factorisation that needed perturbed pivots (``iparm(14) > 0``: a pivot below ``1e-8 |K|``
replaced), where the inertia and the solve can be wrong, is refused (``None``), so that the
caller falls back to SuperLU, which reports a singular matrix instead.

The analysis (ordering and symbolic factorisation, ~5x a numerical factorisation) depends on
the sparsity structure only: it is done once per solver handle, and handles are pooled per
structure and reused once the factorisation that held one is garbage-collected.

The library is MKL's runtime ``libmkl_rt`` from the ``mkl`` wheel (a dependency on x86-64
Linux), in ``sys.prefix/lib`` or the user base's ``lib``; ``WRINKLE_MKL_RT`` names another
file, ``WRINKLE_SOLVER=superlu`` disables PARDISO.
"""

from __future__ import annotations

import ctypes
import glob
import os
import site
import sys
import weakref

import numpy as np
import scipy.sparse as sp

_INT = ctypes.c_int32
_PTR_INT = ctypes.POINTER(_INT)
_PTR_DBL = ctypes.POINTER(ctypes.c_double)
_lib = None
_tried = False


def _library():
    global _lib, _tried
    if _tried:
        return _lib
    _tried = True
    if os.environ.get("WRINKLE_SOLVER", "").lower() == "superlu":
        return None
    named = os.environ.get("WRINKLE_MKL_RT")
    # the mkl wheel's data directory: the environment's prefix, or the user base for --user
    found = [
        sorted(glob.glob(f"{base}/lib/libmkl_rt.so*"), key=len)
        for base in (sys.prefix, site.getuserbase())
    ]
    paths = [named] if named else [p for group in found for p in group]
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
            lib.pardiso.restype = None
            lib.pardiso.argtypes = (
                [ctypes.POINTER(ctypes.c_int64)]
                + [_PTR_INT] * 5
                + [
                    _PTR_DBL,
                    _PTR_INT,
                    _PTR_INT,
                    _PTR_INT,
                    _PTR_INT,
                    _PTR_INT,
                    _PTR_INT,
                    _PTR_DBL,
                    _PTR_DBL,
                    _PTR_INT,
                ]
            )
            _lib = lib
            break
        except (OSError, AttributeError):
            continue
    return _lib


def available() -> bool:
    """Whether PARDISO can be used (the MKL runtime was found and not disabled)."""
    return _library() is not None


class PardisoError(RuntimeError):
    pass


def _iparm():
    """Solver settings (0-based indices of the 1-based ``iparm`` of the MKL manual)."""
    ip = np.zeros(64, dtype=np.int32)
    ip[0] = 1  # settings supplied, not defaults
    ip[1] = 2  # METIS nested dissection
    ip[7] = 0  # iterative refinement only with perturbed pivots (refused here anyway)
    ip[9] = 8  # pivot perturbation threshold 1e-8
    ip[10] = 0  # no scaling
    ip[12] = 0  # no weighted matching
    ip[17] = -1  # report nonzeros of the factor
    ip[20] = 1  # Bunch-Kaufman 1x1 / 2x2 pivoting
    ip[34] = 1  # zero-based indices
    return ip


class _Handle:
    """One PARDISO instance (its internal memory ``pt``), analysed for one structure."""

    def __init__(self, structure):
        self.pt = np.zeros(64, dtype=np.int64)
        self.iparm = _iparm()
        self.structure = structure
        self._call(11, structure.dummy_values)

    def _call(self, phase, a, b=None, x=None):
        n = self.structure.n
        b = np.zeros(1) if b is None else b
        x = np.zeros(1) if x is None else x
        err = _INT(0)
        _library().pardiso(
            self.pt.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)),
            ctypes.byref(_INT(1)),  # maxfct
            ctypes.byref(_INT(1)),  # mnum
            ctypes.byref(_INT(-2)),  # real symmetric indefinite
            ctypes.byref(_INT(phase)),
            ctypes.byref(_INT(n)),
            a.ctypes.data_as(_PTR_DBL),
            self.structure.indptr.ctypes.data_as(_PTR_INT),
            self.structure.indices.ctypes.data_as(_PTR_INT),
            ctypes.cast(None, _PTR_INT),  # perm
            ctypes.byref(_INT(1)),  # nrhs
            self.iparm.ctypes.data_as(_PTR_INT),
            ctypes.byref(_INT(0)),  # msglvl
            b.ctypes.data_as(_PTR_DBL),
            x.ctypes.data_as(_PTR_DBL),
            ctypes.byref(err),
        )
        if err.value != 0:
            raise PardisoError(f"PARDISO phase {phase} failed with error {err.value}")

    def release(self):
        if _lib is not None and self.pt.any():
            self._call(-1, self.structure.dummy_values)
            self.pt[:] = 0


class _Structure:
    """The upper triangle (CSR, zero-based) of one sparsity pattern, with the positions of
    its entries in the full matrix's data array, and a pool of analysed handles."""

    def __init__(self, K: sp.csr_matrix):
        self.key = (K.shape[0], K.nnz, K.indptr.copy(), K.indices.copy())
        marker = sp.csr_matrix((np.arange(K.nnz, dtype=float) + 1.0, K.indices, K.indptr))
        U = sp.triu(marker, format="csr")
        U.sort_indices()
        self.n = K.shape[0]
        self.indptr = U.indptr.astype(np.int32)
        self.indices = U.indices.astype(np.int32)
        self.positions = U.data.astype(np.int64) - 1
        self.dummy_values = np.ones(self.positions.size)
        self.free: list[_Handle] = []

    def matches(self, K):
        n, nnz, indptr, indices = self.key
        return (
            K.shape[0] == n
            and K.nnz == nnz
            and np.array_equal(K.indptr, indptr)
            and np.array_equal(K.indices, indices)
        )


_structures: list[_Structure] = []


def _structure(K):
    for s in _structures:
        if s.matches(K):
            return s
    s = _Structure(K)
    _structures.append(s)
    for old in _structures[:-4]:  # a process works with few meshes at a time
        for h in old.free:
            h.release()
    del _structures[:-4]
    return s


class PardisoFactor:
    """A numerical factorisation: ``solve(b)``, ``negative`` eigenvalues, ``positive`` ones."""

    def __init__(self, handle, values):
        self._handle = handle
        self._values = values  # PARDISO reads the matrix again in the solve
        ip = handle.iparm
        self.negative = int(ip[22])
        self.positive = int(ip[21])
        self.perturbed = int(ip[13])
        self.factor_nnz = int(ip[17])
        pool = handle.structure.free
        self._finalizer = weakref.finalize(self, pool.append, handle)

    def solve(self, b):
        b = np.ascontiguousarray(b, dtype=float)
        if b.ndim != 1:
            return np.column_stack([self.solve(b[:, j]) for j in range(b.shape[1])])
        x = np.empty_like(b)
        self._handle._call(33, self._values, b, x)
        return x


def factorise(K) -> PardisoFactor | None:
    """``L D L^T`` of the symmetric sparse ``K``; ``None`` if PARDISO is unavailable or had to
    perturb pivots (near-singular ``K``: inertia not reliable)."""
    if not available():
        return None
    K = sp.csr_matrix(K)
    K.sort_indices()
    s = _structure(K)
    handle = s.free.pop() if s.free else _Handle(s)
    values = np.ascontiguousarray(K.data[s.positions])
    try:
        handle._call(22, values)
    except PardisoError:
        s.free.append(handle)
        return None
    f = PardisoFactor(handle, values)
    if f.perturbed or f.negative + f.positive != s.n:
        return None  # (its finalizer returns the handle to the pool)
    return f
