#!/usr/bin/env bash
# A few points of the dense 3-D diagram's grid (config/scenes/dense.yaml) and two of the paper
# scene's larger jobs through the SLURM profile, from a clone of this repository on a running
# cluster; SLURM's accounting of these jobs is appended to OUT/sacct.txt (the fields of
# wrinkle.cluster.SACCT_FIELDS), the run's log written to OUT/dense.log:
#   tests/cluster/start-slurm.sh -- tests/cluster/dense-points.sh OUT
set -euo pipefail
out=$1
mkdir -p "$out"
start=$(date +%Y-%m-%dT%H:%M:%S)
points=()
for p in 20:0.25 1.5:0.75 50:1.25 5:0.5; do # new grid points (none is in the paper scene)
  points+=("results/paper/path/mu_ratio~${p%%:*}/growth_ratio~${p#*:}/width~4.json")
done
status=0
snakemake --profile workflow/profiles/slurm "${points[@]}" \
  results/paper/accuracy/path_error_vs_runtime.nc results/paper/table2.md \
  --configfile config/scenes/dense.yaml > "$out/dense.log" 2>&1 || status=$?
fields=$(python -c 'from wrinkle.cluster import SACCT_FIELDS; print(",".join(SACCT_FIELDS))')
sacct -P -n -a -S "$start" -o "$fields" >> "$out/sacct.txt"
exit $status
