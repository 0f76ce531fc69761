# The paper scene with the on-demand refinement families in its report (p6: the p family's
# bar checked one degree up; film, wave, depth: the error budget against the p family; at
# Fig 9's widths the p family with the ties' states followed, multistability.families: the
# onset and end of each state's stable range with error bars);
# merged over config/config.yaml, into the same results/paper:
#   snakemake -c2 --configfile config/scenes/paper-on-demand.yaml   (about an hour more)
scene: paper
convergence:
  on_demand_in_report: true
