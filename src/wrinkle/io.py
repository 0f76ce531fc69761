"""netCDF output with units, long names and provenance; atomic writes.

Every dataset written by :func:`write_dataset` follows CF-1.11: the global attributes
``Conventions``, ``title``, ``history``, ``source``, ``references`` and ``comment``, plus
``wrinkle_version``, ``git_commit``, ``config`` (the resolved configuration as JSON),
``runtime_s`` and ``created``; coordinates carry no ``_FillValue`` and ``flag_values`` have
the data type of their variable. Files are written to a temporary name in the target
directory and moved into place with :func:`os.replace`, so an interrupted run never leaves a
half-written file under the final name.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import os
import pickle
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from wrinkle import __version__

CONVENTIONS = "CF-1.11"
#: the paper this repository reproduces (no DOI or arXiv id is given in its source)
REFERENCES = (
    "Shen, Fu, Pirrera, Groh: Wrinkling of differentially growing bilayers with similar film "
    "and substrate moduli"
)


def git_commit() -> str:
    """Commit of the source tree (``unknown`` outside a git checkout); ``+dirty`` if modified."""
    here = Path(__file__).resolve().parent
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10
        ).stdout.strip()
        if not sha:
            return "unknown"
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return sha + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(config: dict | None = None, runtime_s: float | None = None) -> dict:
    """Provenance attributes for a dataset."""
    commit = git_commit()
    created = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    attrs = {
        "Conventions": CONVENTIONS,
        "source": f"wrinkle {__version__} (git {commit})",
        "history": f"{created}: written by wrinkle {__version__} (git {commit})",
        "references": REFERENCES,
        "comment": "lengths in units of the reference film thickness h_f; moduli in mu_f",
        "wrinkle_version": __version__,
        "git_commit": commit,
        "config": json.dumps(config or {}, sort_keys=True, default=str),
        "created": created,
    }
    if runtime_s is not None:
        attrs["runtime_s"] = float(runtime_s)
    return attrs


def _default_file_mode() -> int:
    """``0o666`` less the process umask: the mode ``open()`` would give a new file."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str | None = None):
    """Yield a temporary path next to ``path``; move it onto ``path`` only on success, with
    the mode a plain ``open()`` would give it (``mkstemp`` makes it 0600 whatever the umask,
    which would hide results from the group on a shared cluster directory)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=suffix or path.suffix or ".tmp", dir=path.parent
    )
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, _default_file_mode())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_dataset(ds: xr.Dataset, path, config=None, runtime_s=None) -> Path:
    """Write ``ds`` to netCDF atomically with provenance attributes."""
    ds = ds.copy()
    ds.attrs.setdefault("title", "wrinkle output")
    ds.attrs.update(provenance(config, runtime_s))
    for name, var in ds.variables.items():
        if "units" not in var.attrs:
            raise ValueError(f"variable {name!r} lacks a 'units' attribute")
        flags = var.attrs.get("flag_values")
        if isinstance(flags, str):  # "0 1" -> values of the variable's own type
            var.attrs["flag_values"] = np.array(flags.split(), dtype=var.dtype)
    encoding = {name: {"_FillValue": None} for name in ds.coords}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return Path(path)


def write_text(text: str, path) -> Path:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def save_figure(fig, stem) -> list[Path]:
    """Save a matplotlib figure as ``stem.pdf`` and ``stem.png`` (atomically)."""
    out = []
    for ext in ("pdf", "png"):
        target = Path(f"{stem}.{ext}")
        with atomic_path(target, suffix=f".{ext}") as tmp:
            fig.savefig(tmp, format=ext, dpi=150, bbox_inches="tight")
        out.append(target)
    return out


def open_dataset(path) -> xr.Dataset:
    """Open a netCDF file written by :func:`write_dataset` (loaded into memory)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def load_summary(p) -> dict:
    """A ``wrinkle ... --json`` summary file (BLAS may print to stdout before the JSON). A
    missing or malformed file raises ValueError naming it."""
    try:
        t = Path(p).read_text()
        return json.loads(t[t.index("{") :])
    except (OSError, ValueError) as exc:
        raise ValueError(f"{p}: not a readable run summary ({exc})") from None


def write_pickle(obj, path, kind: str, key: dict) -> Path:
    """Write an intermediate result of one workflow run atomically: ``obj`` with its
    ``kind`` and the ``key`` of the problem it belongs to (:func:`load_pickle` checks both).
    Only for files this code wrote in the same run (a pickle runs code when loaded)."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            pickle.dump({"kind": kind, "key": key, "value": obj}, fh, protocol=5)
    return Path(path)


def load_pickle(path, kind: str, key: dict, flag: str):
    """The object :func:`write_pickle` wrote to ``path``; a file of another kind, or of
    another problem than ``key``, raises ValueError naming ``flag`` and the first field that
    differs."""
    try:
        with open(path, "rb") as fh:
            d = pickle.load(fh)
    except Exception as exc:  # (a file of other code: any class or module it names may be gone)
        raise ValueError(f"{flag}: {path}: not readable ({type(exc).__name__}: {exc})") from None
    if not isinstance(d, dict) or d.get("kind") != kind or not isinstance(d.get("key"), dict):
        got = d.get("kind") if isinstance(d, dict) else type(d).__name__
        raise ValueError(f"{flag}: {path}: a {got!r}, not a {kind!r}")
    for k, v in key.items():
        if d["key"].get(k) != v:
            raise ValueError(f"{flag}: {path}: computed for {k} = {d['key'].get(k)!r}, not {v!r}")
    return d["value"]
