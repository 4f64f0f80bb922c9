#!/usr/bin/env bash
# Merges the shards OUT/shard_* of a comparison into OUT (compare.json, .csv, .md, .rrd);
# submitted by submit-compare.sh to run after the array (afterok).
#SBATCH --job-name=nac-sim-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
out=$1
exec "${NAC_SIM:-nac-sim}" compare --merge "$out"/shard_*/ --out "$out"
