#!/usr/bin/env bash
# A sharded stability chart as a SLURM job array.
#
#   pendula chart MODEL --x NAME=FROM:TO:N --y NAME=FROM:TO:M [--set ...] --prepare plan.json
#   sbatch --array=1-64 scripts/chart-slurm.sh plan.json parts/
#   pendula merge parts/part-*.json --out chart.json --plot chart.png
#
# Each task computes shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT
# (rows I, I + N, ... of the y values) from the plan alone: no Symbolica, no
# lock, so any number of tasks may share a node. PENDULA is the pendula
# binary (default: pendula on PATH); the plan needs the same pendula version.
#SBATCH --job-name=pendula-chart
#SBATCH --cpus-per-task=1
#SBATCH --output=pendula-chart-%A_%a.log
set -euo pipefail
plan=${1:?usage: chart-slurm.sh PLAN PARTS_DIR}
parts=${2:?usage: chart-slurm.sh PLAN PARTS_DIR}
i=${SLURM_ARRAY_TASK_ID:?run under sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array=1-N}
mkdir -p "$parts"
exec "${PENDULA:-pendula}" chart --plan "$plan" --shard "$i/$n" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$parts/part-$(printf '%05d' "$i").json"
