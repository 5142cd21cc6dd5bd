#!/usr/bin/env bash
# Slurm job-array recipe: N shards of one config, then one merge.
#   sbatch --array=1-N scripts/slurm_array.sh CONFIG OUTROOT N        (each task runs one shard)
#   build/release/imubench merge OUTROOT/shard_* --out OUTROOT/merged  (after all tasks end)
# sbatch runs a copy of this script: the binary is $IMUBENCH, else build/release/imubench under the
# folder sbatch was called from. scripts/slurm_check.sh runs this recipe on a single-node Slurm.
#SBATCH --cpus-per-task=2
set -euo pipefail
config="$1"; outroot="$2"; n="$3"
k="${SLURM_ARRAY_TASK_ID:?run under sbatch --array=1-N}"
bin="${IMUBENCH:-${SLURM_SUBMIT_DIR:-.}/build/release/imubench}"
"$bin" run "$config" --shard "$k/$n" --out "$outroot/shard_$k" --threads "${SLURM_CPUS_PER_TASK:-2}" --progress=plain
