#!/usr/bin/env bash
# gnbench-dataset over a Slurm job array: each array task writes its shard of the trajectories,
# and a merge job that depends on the array gathers them into one dataset, file for file the
# unsharded one. Submit from the repository root (or set GNBENCH_BIN to the folder of
# gnbench-dataset):
#
#   jid=$(sbatch --parsable --array=0-15 scripts/slurm/dataset.sbatch OUT \
#           --maps MAPS_DIR --areas area_1,area_5b,area_6 --trajectories 2371 --seed 1)
#   sbatch --dependency=afterok:$jid scripts/slurm/dataset.sbatch --merge OUT
#
# OUT gets shards/I/ from array task I, then manifest.json and traj_*.npz from the merge (the
# shard folders may be deleted after it). Any other gnbench-dataset option may follow OUT
# (--width/--height, --learner gtl --models MODELS_DIR, ...). The array must be contiguous.
#SBATCH --job-name=gnbench-dataset
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=gnbench-dataset-%A_%a.log
set -euo pipefail
bin=${GNBENCH_BIN:-${SLURM_SUBMIT_DIR:-.}/build}
if [[ "${1:-}" == "--merge" ]]; then
  out=${2:?usage: dataset.sbatch --merge OUT}
  mapfile -t shards < <(find "$out/shards" -mindepth 1 -maxdepth 1 -type d | sort -V)
  exec "$bin/gnbench-dataset" merge --out "$out" "${shards[@]}"
fi
out=${1:?usage: dataset.sbatch OUT [gnbench-dataset options]}
shift
: "${SLURM_ARRAY_TASK_ID:?run it as an array job: sbatch --array=0-N-1 ...}"
i=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
n=${SLURM_ARRAY_TASK_COUNT}
if (( SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 != n )); then
  echo "dataset.sbatch: the array must be contiguous (--array=0-$((n - 1)))" >&2
  exit 2
fi
mkdir -p "$out/shards"
workers=(--workers "${SLURM_CPUS_PER_TASK:-1}")
[[ " $* " == *" --workers "* ]] && workers=()
exec "$bin/gnbench-dataset" "$@" "${workers[@]}" --shard "$i/$n" \
  --out "$out/shards/$i"
