"""Fig 3: eps_cr and L_crw/h_f vs mu_f/mu_s (uniform growth): exact and both asymptotics."""

from __future__ import annotations

from wrinkle.io import open_dataset
from wrinkle.plots import new_figure, panel_letters, save, style


def plot(uniform_nc, stem, fe_nc=None):
    ds = open_dataset(uniform_nc)
    fig, ax = new_figure(ncols=2, height=2.7)
    a, b = ax[0]
    m = ds.mu_ratio
    a.plot(m, ds.eps_f_cr, "k-", label="exact")
    a.plot(m, ds.eps_cr_asym_first, "--", color=style.BLUE, label="first-order asymptotic")
    a.plot(m, ds.eps_cr_asym_higher, "-.", color=style.CYCLE[1], label="higher-order asymptotic")
    b.plot(m, ds.L_crw_over_hf, "k-", label="exact")
    b.plot(m, ds.L_crw_over_hf_asym_first, "--", color=style.BLUE, label="first-order asymptotic")
    b.plot(
        m, ds.L_crw_over_hf_asym_higher, "-.", color=style.CYCLE[1], label="higher-order asymptotic"
    )
    if fe_nc:
        fes = [open_dataset(p) for p in fe_nc]
        mu = [f.attrs["mu_ratio"] for f in fes]
        a.plot(
            mu, [float(f.eps_f_cr) for f in fes], "^", color=style.CYCLE[2], mfc="none", label="FE"
        )
        b.plot(
            mu,
            [float(f.L_crw_over_hf) for f in fes],
            "^",
            color=style.CYCLE[2],
            mfc="none",
            label="FE",
        )
    a.set(
        xlabel=r"$\mu_\mathrm{f}/\mu_\mathrm{s}$", ylabel=r"$\varepsilon_\mathrm{cr}$", xscale="log"
    )
    b.set(
        xlabel=r"$\mu_\mathrm{f}/\mu_\mathrm{s}$",
        ylabel=r"$L_\mathrm{crw}/h_\mathrm{f}$",
        xscale="log",
        ylim=(0, None),
    )
    a.legend()
    fig.suptitle(rf"uniform growth ($r_\mathrm{{g}} = 1$), $\nu = {ds.attrs['nu']}$")
    panel_letters(ax)
    return save(fig, stem)
