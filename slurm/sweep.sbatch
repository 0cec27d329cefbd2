#!/usr/bin/env bash
# One shard of an etact sweep per task of a Slurm job array; merge the parts afterwards.
#
#   sbatch --array=0-31 slurm/sweep.sbatch SPEC.json PARTS_DIR
#   # when the array has finished:
#   etact sweep merge PARTS_DIR/part-*.parquet --out result.parquet
#
# Each task evaluates the designs i with i mod N = SLURM_ARRAY_TASK_ID (N the array's
# size) on the CPUs Slurm gave it; `etact sweep merge` checks that every part comes
# from the same spec, that no shard is missing or doubled and that each part's rows
# match its record. A task killed (node failure, time limit) leaves its part unwritten
# and its finished segments beside it; re-queued (--requeue, or submitted again with
# --array=K), it continues from them (--resume). ETACT names the binary (default: etact
# on the PATH).
#SBATCH --job-name=etact-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=etact-sweep-%A_%a.log
set -euo pipefail
spec=${1:?usage: sbatch --array=0-N slurm/sweep.sbatch SPEC.json PARTS_DIR}
parts=${2:?usage: sbatch --array=0-N slurm/sweep.sbatch SPEC.json PARTS_DIR}
mkdir -p "$parts"
"${ETACT:-etact}" sweep --spec "$spec" --shard slurm --resume --yes \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$parts/part-${SLURM_ARRAY_TASK_ID}.${ETACT_FORMAT:-parquet}"
