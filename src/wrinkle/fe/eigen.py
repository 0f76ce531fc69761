"""Bifurcation points of the flat (homogeneous) path of the FE model.

On the flat path the tangent ``K(g_f)`` is assembled at the exact homogeneous state. A
bifurcation point is a ``g_f`` where ``K`` is singular. Each one is located by a secant
iteration on the bordered system::

    [ K(g)  c ] [v]   [0]
    [ c^T   0 ] [s] = [1]          s(g) = 0  <=>  K(g) v = 0 with c^T v = 1,

where ``c`` picks the top-surface deflection weighted by ``cos(n pi X1/L)``; eliminating
``v`` gives ``s(g) = -1/(c^T K^-1 c)``, analytic through the root, from one symmetric
factorisation of ``K`` per iterate (which also gives the inertia). Starting values
come from the exact finite-model reference (:mod:`wrinkle.analytic.finite_depth`); the
count of negative pivots of ``K`` (Sylvester inertia) between and around the located points
then proves that none was missed. The mode is named from the surface profile of ``v``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from wrinkle.analytic.finite_depth import flat_path_spectrum
from wrinkle.fe.linalg import factorise
from wrinkle.fe.model import BilayerModel
from wrinkle.prestate import nominal_strain


class EigenError(RuntimeError):
    pass


@dataclass
class FlatMode:
    g_f: float
    eps_f: float
    eps_s: float
    waves: float  # n/2: number of waves over the width (half-integers allowed)
    g_ref: float  # exact finite-model value for the same n
    profile: np.ndarray = field(repr=False)  # top-surface u2 of the eigenvector (max |.| = 1)

    def to_dict(self):
        return {
            "g_f": self.g_f,
            "eps_f": self.eps_f,
            "eps_s": self.eps_s,
            "waves": self.waves,
            "g_ref": self.g_ref,
        }


def _cos_pattern(model: BilayerModel, n):
    top = model.top_nodes()
    x = model.X[top, 0]
    c = np.zeros(model.ndof)
    c[model.node_dof[top, 1]] = np.cos(n * math.pi * x / model.length)
    return c / np.linalg.norm(c)


def name_waves(model: BilayerModel, u, m_max=None):
    """Number of waves of a surface profile: the dominant ``cos(m pi X1/L)``, ``waves = m/2``."""
    x, w = model.surface_profile(u)
    if m_max is None:
        m_max = max(4, (len(x) - 1) // 2)
    basis = np.cos(np.outer(x, np.arange(m_max + 1)) * math.pi / model.length)
    coef, *_ = np.linalg.lstsq(basis, w, rcond=None)
    return 0.5 * int(np.argmax(np.abs(coef)))


def _bordered_sigma(model, g, c):
    """``s(g) = -1/(c^T K^-1 c)``: the bordered system's last unknown, from one symmetric
    factorisation of ``K`` (analytic through the root, where ``K^-1 c`` blows up); also
    returns ``v = K^-1 c`` and the inertia of ``K``."""
    f = factorise(model.tangent(model.flat_state(g), g))
    v = f.solve(c)
    return -1.0 / (c @ v), v, f.negative


def locate(model: BilayerModel, n, g_guess, rtol=1e-11, maxit=30):
    """FE bifurcation growth near ``g_guess`` of the mode with ``n`` half-waves."""
    c = _cos_pattern(model, n)
    g_a, g_b = g_guess, g_guess * (1 + 1e-4)
    s_a, _, _ = _bordered_sigma(model, g_a, c)
    s_b, v, _ = _bordered_sigma(model, g_b, c)
    for _ in range(maxit):
        if s_b == s_a:
            break
        step = s_b * (g_b - g_a) / (s_b - s_a)
        g_a, s_a = g_b, s_b
        g_b = g_b - step
        s_b, v, _ = _bordered_sigma(model, g_b, c)
        if abs(step) <= rtol * abs(g_b):
            break
    else:
        raise EigenError(f"secant for the n = {n} mode did not converge near g_f = {g_guess}")
    return g_b, v


def inertia(model: BilayerModel, g):
    """Number of negative eigenvalues of the flat-path tangent at ``g``."""
    return factorise(model.tangent(model.flat_state(g), g)).negative


def flat_bifurcations(model: BilayerModel, count=5, check=True):
    """The first ``count`` bifurcation points of the flat path, sorted by ``g_f``."""
    ref = flat_path_spectrum(
        model.length, model.depth, model.mu_ratio, model.growth_ratio, model.nu, count=count + 3
    )
    modes = []
    for g_ref, n in ref:
        g, v = locate(model, n, g_ref)
        x, w = model.surface_profile(v)
        modes.append(
            FlatMode(
                g_f=float(g),
                eps_f=float(nominal_strain(g)),
                eps_s=float(nominal_strain(model.growth_ratio * g)),
                waves=name_waves(model, v),
                g_ref=float(g_ref),
                profile=w / np.abs(w).max(),
            )
        )
    modes.sort(key=lambda m: m.g_f)
    modes = modes[:count]
    if check:
        gs = [m.g_f for m in modes]
        probes = [gs[0] * (1 - 1e-3)] + [
            0.5 * (a + b) for a, b in zip(gs[:-1], gs[1:], strict=True)
        ]
        for k, gp in enumerate(probes):
            neg = inertia(model, gp)
            if neg != k:
                raise EigenError(
                    f"inertia check failed: {neg} negative eigenvalues at g_f = {gp:.8g}, "
                    f"expected {k}: a bifurcation point was missed or duplicated"
                )
    return modes


def fe_eigen(mu_ratio, growth_ratio, length, depth, nu=0.49, modes=5, level=None, wavelength=None):
    """CLI-level driver: model, first ``modes`` flat-path points, dofs and run time."""
    from wrinkle.analytic.critical import local_minimum
    from wrinkle.fe.mesh import DEFAULT_LEVEL

    t0 = time.perf_counter()
    if wavelength is None:
        loc = local_minimum(mu_ratio, growth_ratio, nu)
        wavelength = 2 * math.pi / loc.kh if loc is not None else length / 4
        wavelength = min(wavelength, length)
    model = BilayerModel(
        mu_ratio,
        growth_ratio,
        length,
        depth,
        wavelength,
        nu,
        DEFAULT_LEVEL if level is None else level,
    )
    pts = flat_bifurcations(model, modes)
    return {
        "mu_ratio": mu_ratio,
        "growth_ratio": growth_ratio,
        "nu": nu,
        "length": length,
        "depth": depth,
        "modes": [p.to_dict() for p in pts],
        "dofs": model.ndof,
        "elements": len(model.mesh.conn),
        "runtime_s": time.perf_counter() - t0,
    }
