#!/usr/bin/env bash
# Merges the shards of a kneesim batch (see batch-array.sbatch) into OUT/summary.csv,
# OUT/average.json, OUT/report.md and OUT/figures/. Fails, naming them, if runs are missing.
#
#   sbatch --dependency=afterany:<array jobid> scripts/batch-merge.sbatch OUT
#SBATCH --job-name=kneesim-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=kneesim-merge-%j.out
set -euo pipefail
out=${1:?usage: sbatch $0 OUT}
bin=${KNEESIM_BATCH:-target/release/examples/batch}
exec "$bin" --merge --out "$out"
