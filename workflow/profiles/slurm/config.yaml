# SLURM profile: snakemake --profile workflow/profiles/slurm [--configfile ...] [target]
# Needs the executor plugin: pip install -e ".[slurm]" (snakemake-executor-plugin-slurm).
# Every job is one sbatch submission; snakemake itself stays on the login node and polls.
# Edit slurm_partition (and add slurm_account if your site needs one) before the first run;
# see environment-notes.md, "Running on a SLURM cluster".
executor: slurm
jobs: 50                      # at most this many jobs queued or running at once
latency-wait: 60              # shared file systems can show outputs late on the login node
printshellcmds: true
rerun-incomplete: true
keep-going: true              # one failed parameter point does not stop the others
retries: 1                    # resubmit a failed job once (e.g. a node failure)

# Defaults for every rule (runtime in minutes, memory in MB). cpus_per_task follows the rule's
# `threads:` (1 unless the rule says otherwise), so 2-thread rules ask for 2 CPUs.
default-resources:
  - slurm_partition="CHANGE_ME"   # your partition; delete the line for the cluster default
  # - slurm_account="CHANGE_ME"   # uncomment where sbatch needs -A
  - runtime=10
  - mem_mb=1000
  - cpus_per_task=threads

# Per rule, from results/paper/benchmarks/*.tsv (2-core machine) with head room. These override
# a rule's own `resources:`. Rules not listed (plots, analytic sweeps: seconds) get the defaults.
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
  multistability:             # Fig 9 on mesh level 4: imperfection-homotopy search + nudging at L = 5-7 L_crw
    runtime: 90
    mem_mb: 4500
    cpus_per_task: 1
