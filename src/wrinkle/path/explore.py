"""The observable path of the bilayer: always stay on the stable branch as ``g_f`` grows.

Start on the flat path; at each point where the followed branch loses stability, pinpoint it,
name its eigenmode from the surface profile, switch onto the bifurcated branch and keep the
stable child (if none is stable the observable path ends there: the system jumps). Repeat up
to ``max_depth`` bifurcations, a growth limit, element inversion or a step budget.

Mode names, relative to the branch being followed (parent with ``N`` waves over the width):
``sinusoidal`` (off the flat path), ``biot`` (a half cosine over the width off the flat path),
``period-doubling`` / ``period-quadrupling`` (dominant wavelength 2x / 4x the parent's),
``anti-symmetric`` (surface profile odd about the mid-width, the crease precursor).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.continuation import Params, continuation, switch
from wrinkle.prestate import nominal_strain


@dataclass
class BifurcationRecord:
    label: str
    g_f: float
    eps_f: float
    eps_s: float
    kind: str
    mode: str
    waves: float
    branch: int
    on_observable_path: bool = True
    stable_branch: bool | None = None

    def to_dict(self):
        return dict(self.__dict__)


@dataclass
class Exploration:
    branches: list = field(default_factory=list)  # (branch id, parent id, Branch)
    points: list = field(default_factory=list)  # BifurcationRecord
    observable: list = field(default_factory=list)  # (g_from, g_to, pattern)
    stop: str = ""
    runtime_s: float = 0.0


def mode_name(prob: BilayerProblem, phi, parent_waves):
    """Name an eigenmode from the harmonic content of its surface profile.

    ``c_m`` are the coefficients of ``cos(m pi X1/L)`` (``m/2`` waves). Off the flat path the
    dominant ``m`` names it (``m = 1``: Biot half cosine). On a wrinkled branch with ``M``
    half-waves the period of the eigenmode is set by the greatest common divisor ``d`` of the
    significant ``m`` (a 1-wave modulation of a 4-wave pattern shows up at 3 and 5 waves):
    ``M/d = 2`` period doubling, ``4`` quadrupling, ``3`` tripling; an odd ``d`` that does
    not divide ``M`` with a profile odd about the mid-width is ``anti-symmetric``.
    """
    m = prob.model
    u = prob.to_u(phi)
    x, w = m.surface_profile(u)
    mmax = max(8, (len(x) - 1) // 2)
    basis = np.cos(np.outer(x, np.arange(mmax + 1)) * math.pi / m.length)
    coef, *_ = np.linalg.lstsq(basis, w, rcond=None)
    amp = np.abs(coef)
    waves = 0.5 * int(np.argmax(amp))
    if parent_waves is None:
        return ("biot" if waves == 0.5 else "sinusoidal"), waves
    sig = [k for k in range(1, mmax + 1) if amp[k] > 0.25 * amp.max()]
    d = 0
    for k in sig:
        d = math.gcd(d, k)
    M = int(round(2 * parent_waves))
    rev = w[::-1]
    odd = np.linalg.norm(w - rev) > np.linalg.norm(w + rev)
    names = {
        1: "sinusoidal",
        2: "period-doubling",
        3: "period-tripling",
        4: "period-quadrupling",
        5: "period-quintupling",
    }
    if (
        d
        and M % d == 0
        and M // d in names
        and not (odd and d % 2 == 1 and M % 2 == 0 and M // d not in (2, 4))
    ):
        return names[M // d], waves
    return ("anti-symmetric" if odd else f"{waves:g}-wave"), waves


def surface_amplitude(prob: BilayerProblem, x, g):
    m = prob.model
    _, w = m.surface_profile(prob.to_u(x) - m.flat_state(g))
    return float(0.5 * (w.max() - w.min()))


def observable_path(
    prob: BilayerProblem, g_start, g_end, max_depth=4, amp_step=0.02, max_steps=150, log=sys.stderr
):
    t0 = time.perf_counter()
    out = Exploration()

    def progress(bid):
        def cb(i, pt):
            if log is not None and i % 5 == 0:
                print(
                    f"  branch {bid} step {i:4d}  g_f = {pt.p:.6f}  neg = {pt.negative}",
                    file=log,
                    flush=True,
                )

        return cb

    g_scale = g_end - g_start
    prm = Params(
        ds=0.02 * g_scale,
        ds_max=0.05 * g_scale,
        p_max=g_end,
        max_steps=max_steps,
        stop_at_instability=True,
    )
    br = continuation(
        prob, prob.to_x(prob.model.flat_state(g_start)), g_start, prm, progress=progress(0)
    )
    out.branches.append((0, -1, br))
    bid, parent_waves, pattern, g_from = 0, None, "flat", g_start
    label = 0
    while True:
        ev = next((e for e in br.events if e.negative_before == 0 and e.negative_after > 0), None)
        if ev is None:
            out.observable.append((g_from, float(br.points[-1].p), pattern))
            out.stop = br.stop
            break
        label += 1
        name, waves = mode_name(prob, ev.null_vectors[0], parent_waves)
        rec = BifurcationRecord(
            label=f"B{label}",
            g_f=ev.p,
            eps_f=nominal_strain(ev.p),
            eps_s=nominal_strain(prob.model.growth_ratio * ev.p),
            kind=ev.kind,
            mode=name,
            waves=waves,
            branch=bid,
        )
        out.points.append(rec)
        out.observable.append((g_from, ev.p, pattern))
        if log is not None:
            print(
                f"{rec.label}: g_f = {ev.p:.6f} ({ev.kind}, {name}, {waves:g} waves)",
                file=log,
                flush=True,
            )
        if ev.kind != "bifurcation" or label >= max_depth:
            out.stop = "limit point" if ev.kind != "bifurcation" else "max depth"
            break
        per = abs(prob.surface_amplitude(ev.u + ev.null_vectors[0], ev.p, waves)) or 1.0
        # start with a step of amplitude ~amp_step, then let the step grow to the flat-path
        # scale (on the wrinkled branch the arclength is dominated by g_f)
        sub = Params(
            ds=amp_step / per,
            ds_max=0.02 * g_scale,
            ds_min=1e-12,
            p_max=g_end,
            max_steps=max_steps,
            stop_at_instability=True,
        )
        # probe both directions +-phi for a few steps (mirror images are not followed twice),
        # then follow the first stable child with the full budget
        kids = switch(prob, ev, sub, eps=amp_step / per, max_steps=3)
        stable = [k for k in kids if len(k.points) > 1 and k.points[-1].stable]
        rec.stable_branch = bool(stable)
        if not stable:
            for k in kids:
                out.branches.append((len(out.branches), bid, k))
            out.stop = f"no stable branch at {rec.label}: the observable path jumps"
            break
        start = stable[0].points[-1]
        br = continuation(
            prob, start.u, start.p, sub, t0=start.tangent, progress=progress(len(out.branches))
        )
        br.points = stable[0].points[:-1] + br.points
        out.branches.append((len(out.branches), bid, br))
        bid = len(out.branches) - 1
        parent_waves = waves
        pattern, g_from = name, ev.p
    out.runtime_s = time.perf_counter() - t0
    return out


def to_dataset(ex: Exploration, prob: BilayerProblem, config=None):
    """netCDF-ready dataset: every branch point (branch id, g_f, amplitude, energy, negative
    eigenvalues), every bifurcation point, the observable path."""
    import xarray as xr

    bid, parent, g, amp, energy, neg = [], [], [], [], [], []
    for i, par, br in ex.branches:
        for pt in br.points:
            bid.append(i)
            parent.append(par)
            g.append(pt.p)
            amp.append(surface_amplitude(prob, pt.u, pt.p))
            energy.append(prob.model.energy(prob.to_u(pt.u), pt.p))
            neg.append(pt.negative)
    P = ex.points

    def var(dim, data, units, long_name):
        return ((dim,), np.asarray(data), {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        {
            "branch": var("point", bid, "1", "branch id (0 = flat path)"),
            "parent": var("point", parent, "1", "parent branch id"),
            "g_f": var("point", g, "1", "film growth factor"),
            "amplitude": var("point", amp, "1", "half peak-to-peak surface deflection / h_f"),
            "energy": var("point", energy, "1", "total energy per unit depth (mu_f h_f^2)"),
            "negative_eigenvalues": var("point", neg, "1", "inertia of the tangent"),
            "bif_g_f": var("bifurcation", [r.g_f for r in P], "1", "bifurcation growth"),
            "bif_waves": var("bifurcation", [r.waves for r in P], "1", "eigenmode waves"),
            "bif_mode": var(
                "bifurcation", np.array([r.mode for r in P], dtype=object), "1", "eigenmode name"
            ),
            "bif_label": var(
                "bifurcation", np.array([r.label for r in P], dtype=object), "1", "label"
            ),
            "obs_from": var("interval", [o[0] for o in ex.observable], "1", "g_f from"),
            "obs_to": var("interval", [o[1] for o in ex.observable], "1", "g_f to"),
            "obs_pattern": var(
                "interval",
                np.array([o[2] for o in ex.observable], dtype=object),
                "1",
                "observed pattern",
            ),
        }
    )
    ds.attrs.update(
        stop=ex.stop,
        runtime_s=ex.runtime_s,
        dofs=prob.model.ndof,
        length=prob.model.length,
        depth=prob.model.depth,
        title="observable path (continuation with branch switching)",
    )
    return ds
