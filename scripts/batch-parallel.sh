#!/usr/bin/env bash
# The SLURM recipe on one workstation: N shards of a kneesim study as N processes with GNU
# parallel, then the merge.
#
#   scripts/batch-parallel.sh study.toml OUT [N]     # N defaults to the number of cores
#
# KNEESIM_BATCH: the batch binary (default: target/release/examples/batch).
set -euo pipefail
usage="usage: $0 STUDY.toml OUT [N]"
study=${1:?$usage}
out=${2:?$usage}
n=${3:-$(nproc)}
bin=${KNEESIM_BATCH:-target/release/examples/batch}
command -v parallel >/dev/null || { echo "GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
# A shard exits non-zero when one of its runs failed or stopped early; its records still count.
parallel --jobs "$n" --line-buffer --tagstring 'shard {}/'"$n" \
  "$bin" --study "$study" --out "$out" --shard {}/"$n" --threads 1 ::: $(seq 1 "$n") || true
exec "$bin" --merge --out "$out"
