# Local profile: snakemake --profile workflow/profiles/default
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: false

# Per rule, from results/paper/benchmarks/*.tsv (2-core machine) with head room: read on every
# run (Snakemake's workflow profile), used by a cluster executor (workflow/profiles/slurm) and
# by `--resources mem_mb=...` locally. Rules not listed (plots, analytic sweeps: seconds) get
# the executor's defaults.
set-resources:
  path:                       # one exploration (continuation + branch switching), 0.3-2.5 min, <= 1.6 GB
    runtime: 30
    mem_mb: 2500
    cpus_per_task: 1
  c1:                         # c1 = 0 boundary, 2 worker processes, ~25 s, ~650 MB
    runtime: 15
    mem_mb: 2000
    cpus_per_task: 2
  fe_verdicts:                # FE verdicts of Fig 6, 2 worker processes, ~35 s, ~700 MB
    runtime: 20
    mem_mb: 2000
    cpus_per_task: 2
  fe_width:                   # one FE point of Figs 3-4, ~5 s, ~260 MB
    runtime: 10
    mem_mb: 1000
  table2:                     # FE flat-path bifurcations, ~40 s, ~320 MB
    runtime: 15
    mem_mb: 1000
  accuracy_fe_data:           # FE convergence study up to mesh level 4, ~50 s, ~400 MB
    runtime: 20
    mem_mb: 2000
  verify:
    runtime: 10
    mem_mb: 1000
  accuracy_path_data:         # path accuracy study, mesh levels 1-4 x 3 step sizes: ~3 min, 2.1 GB
    runtime: 60
    mem_mb: 3000
  convergence_member:         # one member of a p family at L = 4 L_crw, max depth 4: p = 3 25-45 s,
    runtime: 30               # p = 4 50-110 s, p = 5 100-150 s, p = 6 260-530 s; memory by
                              # degree in the rule (peaks: p <= 5 5.3 GB, p = 6 7.5 GB)
    cpus_per_task: 1
  multistability:             # Fig 9 on mesh level 4: imperfection-homotopy search + nudging at L = 5-7 L_crw
    runtime: 90
    mem_mb: 4500
    cpus_per_task: 1
