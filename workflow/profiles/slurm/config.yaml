# SLURM profile: snakemake --profile workflow/profiles/slurm [--configfile ...] [target]
# Needs the executor plugin: pip install -e ".[slurm]" (snakemake-executor-plugin-slurm).
# Every job is one sbatch submission; snakemake itself stays on the login node and polls.
# Jobs go to the cluster's default partition; to choose one (and an account where sbatch
# needs -A), uncomment the lines below or pass --default-resources (environment-notes.md,
# "Running on a SLURM cluster"). Per-rule resources are the workflow's own, in
# workflow/profiles/default/config.yaml (read with any --profile).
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
