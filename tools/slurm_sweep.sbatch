#!/usr/bin/env bash
# A sensitivity sweep as a Slurm job array, one shard per task; merge once every task is done.
#
#   sbatch --array=0-7 tools/slurm_sweep.sbatch study.yaml shards/
#   ./build/skiskill sweep merge study.yaml shards/* --out study/
#
# Arguments: the sweep file and a folder for the shards (default: shards). The shard count is the
# array's size; each task uses the CPUs Slurm gave it (1 when SLURM_CPUS_PER_TASK is unset).
#SBATCH --job-name=skiskill-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=skiskill-sweep-%A_%a.log
set -euo pipefail
sweep=${1:?usage: sbatch --array=0-N tools/slurm_sweep.sbatch SWEEP.yaml [SHARDS_DIR]}
shards=${2:-shards}
skiskill=${SKISKILL:-./build/skiskill}
index=${SLURM_ARRAY_TASK_ID:-0}
count=${SLURM_ARRAY_TASK_COUNT:-1}
jobs=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$shards"
exec "$skiskill" sweep "$sweep" --out "$shards/$index" --shard "$index/$count" --jobs "$jobs" --no-figures
