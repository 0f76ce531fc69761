#!/usr/bin/env bash
# The paper scene's long jobs through the SLURM profile, for their measured cost (the rules the
# quick scene and the dense points do not reach): three members of a p family, a Bloch FE
# check and one Fig 9 search (about ten minutes on 2 CPUs). From a clone of this repository on
# a running cluster; SLURM's accounting of these jobs is appended to OUT/sacct.txt, the run's
# log written to OUT/long.log:
#   tests/cluster/start-slurm.sh -- tests/cluster/long-jobs.sh OUT
set -euo pipefail
out=$1
mkdir -p "$out"
start=$(date +%Y-%m-%dT%H:%M:%S)
family=results/paper/convergence/mu_ratio~10/growth_ratio~0/width~4
status=0
snakemake --profile workflow/profiles/slurm \
  "$family/member~3p3.json" "$family/member~3p4.json" "$family/member~3p5.json" \
  results/paper/bloch/fe/mu_ratio~10/growth_ratio~1/width~4/mesh~3p4.json \
  results/paper/multistability/width~5.json > "$out/long.log" 2>&1 || status=$?
fields=$(python -c 'from wrinkle.cluster import SACCT_FIELDS; print(",".join(SACCT_FIELDS))')
sacct -P -n -a -S "$start" -o "$fields" >> "$out/sacct.txt"
exit $status
