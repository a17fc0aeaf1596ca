#!/usr/bin/env bash
# One shard of a kneesim batch or parameter study per SLURM array task.
#
#   cargo build --release --example batch            # once, on the login node
#   sbatch --array=1-8 scripts/batch-array.sbatch study.toml OUT
#   sbatch --dependency=afterany:<jobid> scripts/batch-merge.sbatch OUT
#   (scripts/batch-slurm.sh study.toml OUT 8 does both)
#
# Task k of an array of N tasks runs `batch --shard k/N` (shards are every N-th run of the
# study's plan), writing OUT/<run>/ and OUT/records/<run>.json; OUT must be on a file system
# every node sees. The array must be one contiguous range (1-N or 0-(N-1); a `%limit` is fine,
# a step is not). A task exits non-zero if one of its runs failed or was stopped by a health
# check; its results are still recorded, so merge with `afterany`, not `afterok`.
#
# KNEESIM_BATCH: the batch binary (default: target/release/examples/batch of the submit dir).
#SBATCH --job-name=kneesim-batch
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=2G
#SBATCH --output=kneesim-batch-%A_%a.out
set -euo pipefail
usage="usage: sbatch --array=1-N $0 STUDY.toml OUT"
study=${1:?$usage}
out=${2:?$usage}
bin=${KNEESIM_BATCH:-target/release/examples/batch}
: "${SLURM_ARRAY_TASK_ID:?submit as an array job: $usage}"
count=${SLURM_ARRAY_TASK_COUNT:?}
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
echo "kneesim batch: array task ${SLURM_ARRAY_TASK_ID} of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname): shard ${shard}/${count}"
exec "$bin" --study "$study" --out "$out" --shard "${shard}/${count}" --threads "${SLURM_CPUS_PER_TASK:-1}"
