#!/usr/bin/env bash
# Runs a comparison on a Slurm cluster: one array task per shard, then a dependent merge job.
#   scripts/slurm/submit-compare.sh SHARDS OUT [compare options...]
# e.g. scripts/slurm/submit-compare.sh 10 cmp --task baseball --seeds 10 --episodes 600
# Prints the two job ids (array, merge). OUT must be on a file system every node sees.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 2 ]; then
  echo "usage: $0 SHARDS OUT [compare options...]" >&2
  exit 2
fi
shards=$1
out=$2
shift 2
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
array=$(sbatch --parsable --array=1-"$shards" --chdir="$out" --output="$out/logs/shard_%a.log" \
  "$here/compare.sbatch" "$out" "$@")
merge=$(sbatch --parsable --dependency=afterok:"${array%%;*}" --chdir="$out" \
  --output="$out/logs/merge.log" "$here/merge.sbatch" "$out")
echo "$array $merge"
