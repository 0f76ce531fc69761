# SLURM profile: snakemake --profile workflow/profiles/slurm [--configfile ...] [target]
# Needs the executor plugin: pip install -e ".[slurm]" (snakemake-executor-plugin-slurm).
# Every job is one sbatch submission; snakemake itself stays on the login node and polls.
# Jobs go to the cluster's default partition; to choose one (and an account where sbatch
# needs -A), uncomment the lines below or pass --default-resources (environment-notes.md,
# "Running on a SLURM cluster"). Per-rule resources: set-resources below (over the rules' own
# resources:), checked against what the jobs measured on a one-node cluster
# (docs/performance.md, "Jobs on a SLURM cluster"; tests/test_cluster.py).
executor: slurm
jobs: 50                      # at most this many jobs queued or running at once
latency-wait: 60              # shared file systems can show outputs late on the login node
printshellcmds: true
rerun-incomplete: true
keep-going: true              # one failed parameter point does not stop the others
retries: 1                    # resubmit a failed job once (e.g. a node failure, a scancel)
# Job states from squeue, not sacct: the plugin (2.8.0) matches the state it reads exactly, and
# sacct reports a cancelled job as "CANCELLED by <uid>", so with sacct a job killed by scancel
# is taken to be running forever and the run never ends (environment-notes.md). squeue reports
# "CANCELLED"; it keeps finished jobs for the cluster's MinJobAge (300 s by default), longer
# than the plugin's polling interval (at most 180 s).
slurm-status-command: squeue
# a failed job's log printed with its error, the SLURM log among them: with squeue the error
# names SLURM's state (TIMEOUT, OUT_OF_MEMORY, FAILED), the log SLURM's reason ("exceeded
# memory limit (... > ...), being killed", "CANCELLED ... DUE TO TIME LIMIT")
show-failed-logs: true

# Defaults for every rule (runtime in minutes, memory in MB). cpus_per_task follows the rule's
# `threads:` (1 unless the rule says otherwise), so 2-thread rules ask for 2 CPUs.
default-resources:
  # - slurm_partition="short"    # a partition other than the cluster's default
  # - slurm_account="proj123"    # where sbatch needs -A
  - runtime=10
  - mem_mb=1000
  - cpus_per_task=threads

# Per rule (runtime in minutes, memory in MB): at least 1.5 times the peak memory and twice
# the longest run time its jobs measured on the one-node cluster (sacct; docs/performance.md),
# and for the rules the cluster runs did not reach (Fig 9's searches, the families' members),
# from the paper scene's local benchmarks (results/paper/benchmarks/*.tsv) with head room.
# Rules not listed (plots, analytic sweeps: seconds) get the defaults above.
set-resources:
  path:                       # one exploration (continuation + branch switching)
    runtime: 30
    mem_mb: 2500
    cpus_per_task: 1
  c1:                         # c1 = 0 boundary, 2 worker processes
    runtime: 15
    mem_mb: 2000
    cpus_per_task: 2
  fe_verdicts:                # FE verdicts of Fig 6, 2 worker processes
    runtime: 20
    mem_mb: 2000
    cpus_per_task: 2
  fe_width:                   # one FE point of Figs 3-4
    runtime: 10
    mem_mb: 1000
  table2:                     # FE flat-path bifurcations
    runtime: 15
    mem_mb: 1500
  accuracy_fe_data:           # FE convergence study up to mesh level 4
    runtime: 20
    mem_mb: 2000
  verify:
    runtime: 10
    mem_mb: 1000
  accuracy_path_data:         # path accuracy study, mesh levels 1-4 x 3 step sizes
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
