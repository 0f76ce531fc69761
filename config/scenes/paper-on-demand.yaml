# The paper scene with the on-demand refinement families in its report (p6: the p family's
# bar checked one degree up; film, wave, depth: the error budget against the p family; at
# Fig 9's widths the p family with the ties' states followed, multistability.families: the
# onset and end of each state's stable range with error bars; the Fig 9 searches again on
# level 3: the deflated one at every width, the dent layouts aimed at the paper's quintupling,
# septupling and 4 + 3 blocks);
# merged over config/config.yaml, into the same results/paper:
#   snakemake -c2 --configfile config/scenes/paper-on-demand.yaml   (about an hour more)
scene: paper
convergence:
  in_report: true             # the p families at the decisive points too
  on_demand_in_report: true
multistability:
  check_deflation: [3]
  check_searches:
    - {width: 5, blocks: [5], mesh: 3}
    - {width: 7, blocks: [7], mesh: 3, layouts: [[0, 4, 7]]}
