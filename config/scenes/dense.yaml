# Dense 3-D phase diagram: the paper scene plus an exploration at every point of a 6 x 6 grid
# of (mu_f/mu_s, r_g), drawn in the 3-D diagram as phase-boundary surfaces; merged over
# config/config.yaml, into the same results/paper (the paper scene's explorations at grid
# points are reused, every other point is one `path` job of 1-5 min: a cluster's work,
# docs/usage.md "A dense 3-D diagram"):
#   snakemake --profile workflow/profiles/slurm --configfile config/scenes/dense.yaml \
#     results/paper/figures/phase3d.pdf
# Growth ratios stay below the smallest Biot threshold of the grid (r_g = 1.38 at
# mu_f/mu_s = 1.5), where the FE explorations hold (above it: the analytic crease, Fig 8).
scene: paper
path:
  grid:
    mu_ratios: [1.5, 2.5, 5.0, 10.0, 20.0, 50.0]
    growth_ratios: [0.0, 0.25, 0.5, 0.75, 1.0, 1.25]
