#!/usr/bin/env bash
# Submits a kneesim study as a SLURM array of N shards plus a merge job that runs after it.
#
#   scripts/batch-slurm.sh study.toml OUT N
set -euo pipefail
usage="usage: $0 STUDY.toml OUT N"
study=${1:?$usage}
out=${2:?$usage}
n=${3:?$usage}
here=$(cd "$(dirname "$0")" && pwd)
job=$(sbatch --parsable --array=1-"$n" "$here/batch-array.sbatch" "$study" "$out")
job=${job%%;*}
merge=$(sbatch --parsable --dependency=afterany:"$job" "$here/batch-merge.sbatch" "$out")
echo "array job $job ($n shards), merge job ${merge%%;*}; results in $out"
