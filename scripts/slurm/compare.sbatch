#!/usr/bin/env bash
# One shard of a comparison per array task; submit with submit-compare.sh, or by hand:
#   sbatch --array=1-N scripts/slurm/compare.sbatch OUT [compare options...]
# Task K of N runs `nac-sim compare OPTIONS --shard K/N --out OUT/shard_K` (the pairs whose index
# is K − 1 modulo N); merge.sbatch combines the shards into exactly the unsharded result.
# NAC_SIM names the binary (default: nac-sim on PATH).
# Preemption and time limits: Slurm sends SIGTERM (and, with --signal, 60 s before the limit);
# nac-sim checkpoints every running run and exits 143, and --requeue puts the task back in the
# queue, where the same command skips the finished runs and resumes the others.
#SBATCH --job-name=nac-sim-compare
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=TERM@60
set -euo pipefail
out=$1
shift
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
exec "${NAC_SIM:-nac-sim}" compare "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$k/$n" --out "$out/shard_$k"
