#!/usr/bin/env bash
# A sharded stability chart with GNU parallel, on this machine or over ssh
# (the plan, the parts and pendula on a folder every host sees).
#
#   pendula chart MODEL --x NAME=FROM:TO:N --y NAME=FROM:TO:M [--set ...] --prepare plan.json
#   scripts/chart-parallel.sh plan.json parts/ 64 [node1,node2,...]
#   pendula merge parts/part-*.json --out chart.json --plot chart.png
#
# Shards need no Symbolica and take no lock, so parallel runs as many at once
# as each host has cores (-j, one thread each). PENDULA is the pendula binary
# (default: pendula on PATH); the plan needs the same pendula version.
set -euo pipefail
plan=${1:?usage: chart-parallel.sh PLAN PARTS_DIR SHARDS [HOSTS]}
parts=${2:?usage: chart-parallel.sh PLAN PARTS_DIR SHARDS [HOSTS]}
n=${3:?usage: chart-parallel.sh PLAN PARTS_DIR SHARDS [HOSTS]}
hosts=${4:-:}
mkdir -p "$parts"
seq 1 "$n" | parallel -S "$hosts" --workdir "$PWD" \
  "${PENDULA:-pendula}" chart --plan "$plan" --shard {}/"$n" --threads 1 \
  --out "$parts"/part-'{=$_=sprintf("%05d",$_)=}'.json
