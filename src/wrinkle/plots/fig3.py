"""Fig 3: eps_cr and L_crw/h_f vs mu_f/mu_s (uniform growth): exact and both asymptotics."""

from __future__ import annotations

from wrinkle.io import open_dataset, save_figure
from wrinkle.plots import new_figure, panel_letters


def plot(uniform_nc, stem, fe_nc=None):
    ds = open_dataset(uniform_nc)
    fig, ax = new_figure(ncols=2)
    a, b = ax[0]
    m = ds.mu_ratio
    a.plot(m, ds.eps_f_cr, "k-", label="exact")
    a.plot(m, ds.eps_cr_asym_first, "b--", label="first-order asymptotic")
    a.plot(m, ds.eps_cr_asym_higher, "r-.", label="higher-order asymptotic")
    b.plot(m, ds.L_crw_over_hf, "k-", label="exact")
    b.plot(m, ds.L_crw_over_hf_asym_first, "b--", label="first-order asymptotic")
    b.plot(m, ds.L_crw_over_hf_asym_higher, "r-.", label="higher-order asymptotic")
    if fe_nc:
        fes = [open_dataset(p) for p in fe_nc]
        mu = [f.attrs["mu_ratio"] for f in fes]
        a.plot(mu, [float(f.eps_f_cr) for f in fes], "g^", mfc="none", label="FE")
        b.plot(mu, [float(f.L_crw_over_hf) for f in fes], "g^", mfc="none", label="FE")
    a.set(xlabel=r"$\mu_f/\mu_s$", ylabel=r"$\varepsilon_{cr}$", xscale="log")
    b.set(xlabel=r"$\mu_f/\mu_s$", ylabel=r"$L_{crw}/h_f$", xscale="log", ylim=(0, None))
    a.legend(fontsize=7)
    fig.suptitle(rf"uniform growth ($r_g = 1$), $\nu = {ds.attrs['nu']}$", fontsize=9)
    panel_letters(ax)
    return save_figure(fig, stem)
