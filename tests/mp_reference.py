"""Independent extended-precision evaluation of the bifurcation condition (mpmath).

Different from the production code on purpose: moduli from mpmath differentiation of the
energy, the complex Stroh matrix N, substrate impedance from eigenvectors, film propagator
from the matrix exponential, condition det(P21 + P22 M) = 0 (docs/methods/fe.md).
"""

import mpmath as mp

mp.mp.dps = 40


def _energy(F11, F12, F21, F22, mu, lam):
    J = F11 * F22 - F12 * F21
    I1 = F11**2 + F12**2 + F21**2 + F22**2
    return mu / 2 * (I1 - 2) - mu * mp.log(J) + lam / 2 * mp.log(J) ** 2


def _b(g, mu, lam):
    a = 1 / (1 + g)
    return mp.findroot(lambda b: mu * (b**2 - 1) + lam * mp.log(b * a), 1 + g / 2)


def _moduli(g, mu, lam):
    a = 1 / (1 + g)
    b = _b(g, mu, lam)
    x0 = [a, mp.mpf(0), mp.mpf(0), b]  # F11, F12, F21, F22
    idx = {(0, 0): 0, (0, 1): 1, (1, 0): 2, (1, 1): 3}

    def A(i, a_, j, b_):
        orders = [0, 0, 0, 0]
        orders[idx[(i, a_)]] += 1
        orders[idx[(j, b_)]] += 1
        return mp.diff(lambda *F: _energy(*F, mu, lam), x0, tuple(orders))

    Q = mp.matrix([[A(i, 0, j, 0) for j in range(2)] for i in range(2)])
    R = mp.matrix([[A(i, 0, j, 1) for j in range(2)] for i in range(2)])
    T = mp.matrix([[A(i, 1, j, 1) for j in range(2)] for i in range(2)])
    return Q, R, T


def stroh_matrix(g, mu, lam):
    Q, R, T = _moduli(g, mu, lam)
    Ti = T**-1
    i = mp.mpc(0, 1)
    N = mp.matrix(4, 4)
    blocks = (-i * Ti * R.T, Ti, Q - R * Ti * R.T, -i * R * Ti)
    for bi, (r0, c0) in enumerate(((0, 0), (0, 2), (2, 0), (2, 2))):
        for r in range(2):
            for c in range(2):
                N[r0 + r, c0 + c] = blocks[bi][r, c]
    return N


def condition(gf, kh, r_m, r_g, nu):
    """det(P21 + P22 M) (complex); zero at bifurcation."""
    gf = mp.mpf(gf)
    lam_f = 2 * nu / (1 - 2 * mp.mpf(nu))
    lam_s = r_m * lam_f
    Ns = stroh_matrix(r_g * gf, mp.mpf(r_m), lam_s)
    Nf = stroh_matrix(gf, mp.mpf(1), lam_f)
    E, V = mp.eig(Ns)
    cols = [k for k in range(4) if mp.re(E[k]) > 0]
    assert len(cols) == 2
    Zu = mp.matrix([[V[r, c] for c in cols] for r in range(2)])
    Zt = mp.matrix([[V[r + 2, c] for c in cols] for r in range(2)])
    M = Zt * Zu**-1
    P = mp.expm(Nf * kh)
    P21 = mp.matrix([[P[2 + r, c] for c in range(2)] for r in range(2)])
    P22 = mp.matrix([[P[2 + r, 2 + c] for c in range(2)] for r in range(2)])
    return mp.det(P21 + P22 * M)


def root(g_guess, kh, r_m, r_g, nu):
    """Root in g_f near ``g_guess`` (the condition is real up to a constant phase)."""
    c0 = condition(g_guess, kh, r_m, r_g, nu)
    phase = c0 / abs(c0)

    def f(g):
        return mp.re(condition(g, kh, r_m, r_g, nu) / phase)

    return mp.findroot(
        f,
        (mp.mpf(g_guess) * (1 - mp.mpf("1e-4")), mp.mpf(g_guess) * (1 + mp.mpf("1e-4"))),
        solver="anderson",
    )
