"""Fig 9: stable n-tupling states off the natural loading path (mu_f/mu_s = 10, r_g = 2.5,
L = 5, 6, 7 L_crw), their surfaces, and the modal-nudging check."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from wrinkle.io import open_dataset, save_figure


def plot(tree_ncs, stem):
    n = len(tree_ncs)
    fig, ax = plt.subplots(2, n, figsize=(3.6 * n, 6.0), layout="constrained", squeeze=False)
    for k, f in enumerate(tree_ncs):
        ds = open_dataset(f)
        a, b = ax[0, k], ax[1, k]
        br, g, amp, neg = (
            ds[v].values for v in ("branch", "g_f", "amplitude", "negative_eigenvalues")
        )
        roles = ds.branch_role.values
        for bid in np.unique(br):
            s = br == bid
            role = str(roles[bid])
            if role == "flat":
                continue
            col = {"observable": "k", "beyond": "0.5"}.get(role, "tab:blue")
            a.plot(g[s], amp[s], "-" if role == "observable" else "--", color=col, lw=0.8)
            st = s & (neg == 0) & (role not in ("observable",))
            if st.any():
                a.plot(
                    np.where(st, g, np.nan),
                    np.where(st, amp, np.nan),
                    "-",
                    color="tab:green",
                    lw=2.2,
                )
        for j in range(ds.sizes.get("bifurcation", 0)):
            sel = br == int(ds.bif_branch.values[j])
            if not sel.any():
                continue
            i = np.argmin(np.abs(g[sel] - float(ds.bif_g_f.values[j])))
            a.plot(ds.bif_g_f.values[j], amp[sel][i], "o", mfc="w", mec="k", ms=3.5)
        L = float(ds.attrs["length"]) / float(ds.attrs["L_crw"])
        a.set_title(
            f"(a{k + 1}) L = {L:.0f} L_crw: green = stable off the loading path", fontsize=8
        )
        a.set_xlabel(r"$g_\mathrm{f}$")
        a.set_ylabel(r"amplitude $/h_\mathrm{f}$")
        ns = ds.sizes.get("stable", 0)
        for j in range(ns):
            x, y = ds.stable_surface_x.values[j], ds.stable_surface_y.values[j]
            b.plot(x, y - y.max() - 3.0 * j, "k-", lw=0.8)
            b.text(
                x.max(),
                -3.0 * j,
                f" {ds.stable_name.values[j]}\n"
                f" g_f {float(ds.stable_g_from.values[j]):.4f}-"
                f"{float(ds.stable_g_to.values[j]):.4f}",
                fontsize=6,
                va="top",
            )
        if ns == 0:
            b.text(
                0.5,
                0.5,
                "no stable state off the loading path found",
                ha="center",
                transform=b.transAxes,
                fontsize=8,
            )
        nud = ds.sizes.get("nudge", 0)
        if nud:
            lines = [
                f"delta {float(ds.nudge_delta.values[j]):g}: corr target "
                f"{float(ds.nudge_corr_target.values[j]):.3f}, natural "
                f"{float(ds.nudge_corr_natural.values[j]):.3f}"
                for j in range(nud)
            ]
            b.set_title("(b) stable surfaces; nudging: " + "; ".join(lines), fontsize=6)
        b.set_yticks([])
        b.set_xlabel(r"$x_1 / h_\mathrm{f}$")
    return save_figure(fig, stem)
