r"""Critical states of the growing bilayer from the exact condition :func:`bifurcation_det`.

- :func:`lowest_root` -- ``g_f(kh_f)``: the lowest positive root in ``g_f`` at fixed ``kh_f``
  (geometric scan from ``g_f = 0``, where the flat state is stable, then Brent to round-off).
- :func:`biot_growth` -- the ``kh_f -> 0`` value: substrate Biot point ``g_s = g_B(nu)``,
  ``g_f = g_B / r_g`` (none for ``r_g = 0``).
- :func:`local_minimum` -- the local minimum of ``g_f(kh_f)`` at ``kh_f > 0`` (sinusoidal mode).
- :func:`critical_state` -- the global minimum over ``kh_f in [0, inf)``, its mode, strains.
- :func:`biot_threshold` -- the growth ratio where the local minimum equals the Biot value.

All solvers are numba-compiled; a parameter point costs about a millisecond.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from wrinkle.analytic.stroh import bifurcation_det, biot_det
from wrinkle.bilayer import Bilayer
from wrinkle.material import lame_lambda
from wrinkle.prestate import nominal_strain

#: default search settings (documented in the accuracy study)
G_LO = 1e-6  # smallest g_f probed
G_HI = 50.0  # no root above this is reported (the strains are then > 98 %)
SCAN_RATIO = 1.12  # geometric scan ratio in g_f
KH_MIN, KH_MAX, KH_POINTS = 1e-3, 30.0, 64  # coarse log grid locating the local minimum
XTOL = 1e-14  # relative tolerance of roots in g_f
KH_TOL = 1e-9  # relative tolerance of the minimiser in kh_f


class CriticalStateError(RuntimeError):
    """A requested quantity cannot be computed reliably (message says which and why)."""


@njit(cache=True)
def _brent(kh, r_m, r_g, lf, ls, a, b, fa, fb, xtol):
    """Brent's method for a root of ``bifurcation_det(., kh)`` bracketed by ``[a, b]``."""
    c, fc = a, fa
    d = e = b - a
    for _ in range(200):
        if fb * fc > 0.0:
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2.0 * 2.2e-16 * abs(b) + 0.5 * xtol * abs(b)
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * m * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = m
                e = m
        else:
            d = m
            e = m
        a, fa = b, fb
        if abs(d) > tol:
            b += d
        else:
            b += tol if m > 0 else -tol
        fb = bifurcation_det(b, kh, r_m, r_g, lf, ls)
    return b


@njit(cache=True)
def _dip(kh, r_m, r_g, lf, ls, s0, a, b):
    """Golden-section minimum of ``s0 * det`` on ``[a, b]``; returns ``(g, value)``, stopping
    early once the value is <= 0 (a pair of close roots hidden between two scan points)."""
    cg = 0.3819660112501051
    x1 = a + cg * (b - a)
    x2 = b - cg * (b - a)
    f1 = s0 * bifurcation_det(x1, kh, r_m, r_g, lf, ls)
    f2 = s0 * bifurcation_det(x2, kh, r_m, r_g, lf, ls)
    for _ in range(60):
        if f1 <= 0.0:
            return x1, f1
        if f2 <= 0.0:
            return x2, f2
        if b - a <= 1e-12 * b:
            break
        if f1 < f2:
            b, x2, f2 = x2, x1, f1
            x1 = a + cg * (b - a)
            f1 = s0 * bifurcation_det(x1, kh, r_m, r_g, lf, ls)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = b - cg * (b - a)
            f2 = s0 * bifurcation_det(x2, kh, r_m, r_g, lf, ls)
    return (x1, f1) if f1 < f2 else (x2, f2)


@njit(cache=True)
def _lowest_root(kh, r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol):
    """Lowest root of ``bifurcation_det`` in ``(0, g_hi]``; NaN if none, -1 if not elliptic.

    Geometric scan from the stable state at ``g = 0``; every local minimum of ``|det|`` on the
    scan is searched for a hidden pair of roots (see :func:`_dip`)."""
    f0 = bifurcation_det(0.0, kh, r_m, r_g, lf, ls)
    s0 = 1.0 if f0 > 0 else -1.0
    a, fa = 0.0, f0
    ap, fap = 0.0, f0  # the point before a
    g = g_lo
    while g <= g_hi * ratio:
        fg = bifurcation_det(g, kh, r_m, r_g, lf, ls)
        if np.isnan(fg):
            return -1.0
        if fg * s0 <= 0.0:
            if fg == 0.0:
                return g
            return _brent(kh, r_m, r_g, lf, ls, a, g, fa, fg, xtol)
        if a > 0.0 and fa * s0 < fap * s0 and fa * s0 < fg * s0:
            x, fx = _dip(kh, r_m, r_g, lf, ls, s0, ap, g)
            if fx <= 0.0:
                return _brent(kh, r_m, r_g, lf, ls, ap, x, fap, s0 * fx, xtol)
        ap, fap = a, fa
        a, fa = g, fg
        g *= ratio
    return np.nan


@njit(cache=True)
def _tracked_root(kh, r_m, r_g, lf, ls, g_guess, g_lo, g_hi, ratio, xtol):
    """Lowest root near ``g_guess``: expand a bracket from the guess (up if the guess is on
    the stable side, down otherwise), refine, then confirm on a 4-point grid below the root
    that the flat state is stable there; otherwise fall back to the full scan."""
    f0 = bifurcation_det(0.0, kh, r_m, r_g, lf, ls)
    s0 = 1.0 if f0 > 0 else -1.0
    fg = bifurcation_det(g_guess, kh, r_m, r_g, lf, ls)
    if np.isnan(fg):
        return _lowest_root(kh, r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol)
    up = fg * s0 > 0.0
    a, fa = g_guess, fg
    step = 1e-4
    root = np.nan
    for _ in range(80):
        b = a * (1.0 + step) if up else a / (1.0 + step)
        fb = bifurcation_det(b, kh, r_m, r_g, lf, ls)
        if np.isnan(fb):
            break
        if (fb * s0 <= 0.0) if up else (fb * s0 > 0.0):
            if up:
                root = _brent(kh, r_m, r_g, lf, ls, a, b, fa, fb, xtol)
            else:
                root = _brent(kh, r_m, r_g, lf, ls, b, a, fb, fa, xtol)
            break
        a, fa = b, fb
        step = min(2.0 * step, ratio - 1.0)
        if a > g_hi or a < g_lo:
            break
    if not np.isfinite(root):
        return _lowest_root(kh, r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol)
    # below the root s0*det must stay positive and (here) decrease towards it; anything else
    # (a sign change, or a dip that could hide a pair of roots) sends us to the full scan
    prev = s0 * f0
    for q in (0.25, 0.5, 0.75, 0.9):
        fq = s0 * bifurcation_det(q * root, kh, r_m, r_g, lf, ls)
        if fq <= 0.0 or fq > prev:
            return _lowest_root(kh, r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol)
        prev = fq
    return root


@njit(cache=True)
def _curve(khs, r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol):
    """Lowest roots along ``khs``, each tracked from a secant prediction of its neighbours."""
    out = np.empty(khs.size)
    for i in range(khs.size):
        guess = np.nan
        if i >= 2 and out[i - 1] > 0 and out[i - 2] > 0:
            t = (khs[i] - khs[i - 1]) / (khs[i - 1] - khs[i - 2])
            guess = out[i - 1] + t * (out[i - 1] - out[i - 2])
            if not guess > 0.5 * out[i - 1]:
                guess = out[i - 1]
        elif i >= 1 and out[i - 1] > 0:
            guess = out[i - 1]
        if np.isfinite(guess):
            out[i] = _tracked_root(khs[i], r_m, r_g, lf, ls, guess, g_lo, g_hi, ratio, xtol)
        else:
            out[i] = _lowest_root(khs[i], r_m, r_g, lf, ls, g_lo, g_hi, ratio, xtol)
    return out


@njit(cache=True)
def _golden_min(r_m, r_g, lf, ls, a, b, g_guess, g_lo, g_hi, ratio, xtol, ktol):
    """Brent's minimiser (golden section + parabolic steps) of ``g_f(kh)`` on ``[a, b]``."""
    cgold = 0.3819660112501051
    x = w = v = a + cgold * (b - a)
    fx = _tracked_root(x, r_m, r_g, lf, ls, g_guess, g_lo, g_hi, ratio, xtol)
    fw = fv = fx
    d = e = 0.0
    for _ in range(200):
        xm = 0.5 * (a + b)
        tol1 = ktol * abs(x) + 1e-14
        tol2 = 2.0 * tol1
        if abs(x - xm) <= tol2 - 0.5 * (b - a):
            break
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            etemp = e
            e = d
            if abs(p) >= abs(0.5 * q * etemp) or p <= q * (a - x) or p >= q * (b - x):
                e = (a - x) if x >= xm else (b - x)
                d = cgold * e
            else:
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if xm - x >= 0 else -tol1
        else:
            e = (a - x) if x >= xm else (b - x)
            d = cgold * e
        u = x + d if abs(d) >= tol1 else x + (tol1 if d >= 0 else -tol1)
        fu = _tracked_root(u, r_m, r_g, lf, ls, fx, g_lo, g_hi, ratio, xtol)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, w, x = w, x, u
            fv, fw, fx = fw, fx, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, w = w, u
                fv, fw = fw, fu
            elif fu <= fv or v == x or v == w:
                v = u
                fv = fu
    return x, fx


def bifurcation_condition(g_f, kh, bilayer: Bilayer):
    """``f(g_f, r_m, r_g, kh_f)`` (dimensionless determinant; sign > 0 or < 0 in the stable
    state depending on the parameters; its zeros are the bifurcation points)."""
    r_m, lf, ls = bilayer.r_m, bilayer.lam_f, bilayer.lam_s
    return bifurcation_det(float(g_f), float(kh), r_m, bilayer.growth_ratio, lf, ls)


def lowest_root(kh, bilayer: Bilayer, *, ratio=SCAN_RATIO, xtol=XTOL):
    """``g_f(kh_f)``: the lowest bifurcation growth at wavenumber ``kh_f`` (NaN if none below
    ``G_HI``). Raises :class:`CriticalStateError` if a layer loses ellipticity first."""
    r_m, lf, ls = bilayer.r_m, bilayer.lam_f, bilayer.lam_s
    g = _lowest_root(float(kh), r_m, bilayer.growth_ratio, lf, ls, G_LO, G_HI, ratio, xtol)
    if g == -1.0:
        raise CriticalStateError(f"a layer loses strong ellipticity before bifurcation at kh={kh}")
    return g


def curve(khs, bilayer: Bilayer, *, ratio=SCAN_RATIO, xtol=XTOL):
    """``g_f`` on an array of ``kh_f`` (lowest root at each; root-tracked along the array)."""
    r_m, lf, ls = bilayer.r_m, bilayer.lam_f, bilayer.lam_s
    khs = np.ascontiguousarray(khs, dtype=float)
    if np.any(khs < 0):
        raise ValueError("kh values must be >= 0")
    out = _curve(khs, r_m, bilayer.growth_ratio, lf, ls, G_LO, G_HI, ratio, xtol)
    if np.any(out == -1.0):
        raise CriticalStateError("a layer loses strong ellipticity before bifurcation")
    return out


@njit(cache=True)
def _biot_root(mu, lam, xtol):
    f0 = biot_det(0.0, mu, lam)
    a, fa = 0.0, f0
    g = 0.01
    while g < 10.0:
        fg = biot_det(g, mu, lam)
        if fg * f0 <= 0.0:
            b, fb = g, fg
            for _ in range(200):  # bisection + secant (Illinois) to round-off
                c = b - fb * (b - a) / (fb - fa)
                fc = biot_det(c, mu, lam)
                if fc * fb < 0.0:
                    a, fa = b, fb
                else:
                    fa *= 0.5
                b, fb = c, fc
                if abs(b - a) <= xtol * abs(b) or fc == 0.0:
                    break
            return b
        a, fa = g, fg
        g += 0.01
    return np.nan


def biot_growth_substrate(nu=0.49):
    """Biot growth ``g_B(nu)`` of a traction-free half-space of this material (any ``mu``)."""
    return _biot_root(1.0, lame_lambda(1.0, nu), 1e-15)


def biot_growth(growth_ratio, nu=0.49):
    """``g_f`` of the Biot mode (``kh_f -> 0``): ``g_B / r_g``; ``None`` for ``r_g = 0``."""
    if growth_ratio <= 0:
        return None
    return biot_growth_substrate(nu) / growth_ratio


@dataclass
class LocalMinimum:
    g_f: float
    kh: float


def local_minimum(bilayer: Bilayer, *, kh_grid=None, ratio=SCAN_RATIO, xtol=XTOL, kh_tol=KH_TOL):
    """Lowest interior local minimum of ``g_f(kh_f)`` on ``kh_f > 0``, or ``None``.

    A coarse log grid locates the candidates; Brent's minimiser refines each to ``kh_tol``
    (``g_f`` then converges quadratically, to round-off).
    """
    r_m, lf, ls = bilayer.r_m, bilayer.lam_f, bilayer.lam_s
    if kh_grid is None:
        kh_grid = np.geomspace(KH_MIN, KH_MAX, KH_POINTS)
    g = curve(kh_grid, bilayer, ratio=ratio, xtol=xtol)
    best = None
    g_inf = biot_growth_substrate(bilayer.nu)  # film-surface limit of g_f(kh) as kh -> inf
    for j in range(1, len(kh_grid) - 1):
        if not (np.isfinite(g[j - 1]) and np.isfinite(g[j]) and np.isfinite(g[j + 1])):
            continue
        if g[j] < g[j - 1] and g[j] <= g[j + 1]:
            kh, gm = _golden_min(
                r_m,
                bilayer.growth_ratio,
                lf,
                ls,
                kh_grid[j - 1],
                kh_grid[j + 1],
                g[j],
                G_LO,
                G_HI,
                ratio,
                xtol,
                kh_tol,
            )
            lo_end, hi_end = kh_grid[j - 1], kh_grid[j + 1]
            at_end = kh <= lo_end * (1 + 1e-6) or kh >= hi_end * (1 - 1e-6)
            on_plateau = abs(gm - g_inf) <= 1e-8 * g_inf  # round-off ripple of the kh->inf tail
            if at_end or on_plateau:
                continue
            if best is None or gm < best.g_f:
                best = LocalMinimum(g_f=float(gm), kh=float(kh))
    return best


def sinusoidal_minimum(bilayer: Bilayer, purpose="this analysis"):
    """The local minimum and ``L_crw = 2 pi / kh`` (in h_f); a specific
    :class:`CriticalStateError` if ``g_f(kh)`` has no local minimum at ``kh_f > 0``."""
    loc = local_minimum(bilayer)
    if loc is None:
        raise CriticalStateError(
            f"no local minimum of g_f(kh) at kh_f > 0 for mu_ratio={bilayer.mu_ratio}, "
            f"growth_ratio={bilayer.growth_ratio}: no sinusoidal critical state for {purpose}"
        )
    return loc, 2.0 * math.pi / loc.kh


@dataclass
class CriticalState:
    """Critical state of the infinite bilayer (lengths in units of h_f)."""

    mu_ratio: float
    growth_ratio: float
    nu: float
    g_f_cr: float
    kh_cr: float
    eps_f_cr: float
    eps_s_cr: float
    mode: str  # "sinusoidal" | "biot"
    g_f_local: float | None
    kh_local: float | None
    L_crw_over_hf: float | None
    g_f_biot: float | None
    runtime_s: float = 0.0

    def to_dict(self):
        return asdict(self)


def critical_state(bilayer: Bilayer, **kw) -> CriticalState:
    """Global minimum of ``g_f(kh_f)`` over ``[0, inf)``: the local minimum (sinusoidal mode,
    ``L_crw = 2 pi / kh``) or the ``kh_f = 0`` Biot value, whichever is lower."""
    t0 = time.perf_counter()
    loc = local_minimum(bilayer, **kw)
    g_b = biot_growth(bilayer.growth_ratio, bilayer.nu)
    # kh -> inf: g_f(kh) tends to the film's own surface (Biot) instability g_B(nu); it can
    # only be critical if r_g < 1 and no sinusoidal minimum exists.
    g_inf = biot_growth_substrate(bilayer.nu)
    lowest = min(x for x in (None if loc is None else loc.g_f, g_b, np.inf) if x is not None)
    if g_inf < lowest:
        raise CriticalStateError(
            f"for mu_ratio={bilayer.mu_ratio}, growth_ratio={bilayer.growth_ratio} the infimum "
            "of g_f(kh) is the "
            f"film-surface mode at kh_f -> inf (g_f = {g_inf:.6g}); not a wrinkling state"
        )
    if loc is None and g_b is None:
        raise CriticalStateError(
            f"no bifurcation below g_f = {G_HI} for mu_ratio={bilayer.mu_ratio}, growth_ratio=0"
        )
    # a local minimum within round-off of the Biot value is the flat curve of a homogeneous
    # half-space (mu_f = mu_s, r_g = 1): no preferred wavelength, report the Biot mode
    if loc is not None and (g_b is None or loc.g_f < g_b * (1.0 - 1e-9)):
        g_cr, kh_cr, mode = loc.g_f, loc.kh, "sinusoidal"
    else:
        g_cr, kh_cr, mode = g_b, 0.0, "biot"
    return CriticalState(
        mu_ratio=bilayer.mu_ratio,
        growth_ratio=bilayer.growth_ratio,
        nu=bilayer.nu,
        g_f_cr=float(g_cr),
        kh_cr=float(kh_cr),
        eps_f_cr=float(nominal_strain(g_cr)),
        eps_s_cr=float(nominal_strain(bilayer.growth_ratio * g_cr)),
        mode=mode,
        g_f_local=None if loc is None else loc.g_f,
        kh_local=None if loc is None else loc.kh,
        L_crw_over_hf=None if loc is None else 2.0 * math.pi / loc.kh,
        g_f_biot=g_b,
        runtime_s=time.perf_counter() - t0,
    )


def biot_threshold(mu_ratio, nu=0.49, r_max=50.0, xtol=1e-12):
    """Growth ratio ``r_g`` at which the local minimum equals the Biot value ``g_B/r_g``
    (``None`` if the Biot mode never becomes critical for ``r_g <= r_max``)."""
    from scipy.optimize import brentq

    g_b0 = biot_growth_substrate(nu)

    def h(rg):
        loc = local_minimum(Bilayer(mu_ratio, rg, nu))
        if loc is None:
            return 1.0  # no sinusoidal minimum: Biot is critical
        return math.log(loc.g_f / (g_b0 / rg))

    lo, hi = 1e-3, None
    grid = np.geomspace(0.05, r_max, 40)
    prev = lo
    hprev = h(lo)
    if hprev > 0:
        return None
    for rg in grid:
        hv = h(rg)
        if hv > 0:
            hi = rg
            break
        prev, hprev = rg, hv
    if hi is None:
        return None
    return brentq(h, prev, hi, xtol=xtol, rtol=1e-13)
