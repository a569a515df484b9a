#!/usr/bin/env bash
# gnbench-eval over a Slurm job array: each array task runs its shard of the task list, and a
# merge job that depends on the array writes the reports, byte-identical to one unsharded run.
# Submit from the repository root (or set GNBENCH_BIN to the folder of gnbench-eval):
#
#   jid=$(sbatch --parsable --array=0-7 scripts/slurm/eval.sbatch OUT \
#           --maps MAPS_DIR --models MODELS_DIR --area area_3 --agent gtl --tasks authors --seed 1)
#   sbatch --dependency=afterok:$jid scripts/slurm/eval.sbatch --merge OUT
#
# OUT gets shards/I/ from array task I and the reports (report.json, report.md, episodes.csv,
# tasks.json, pictures/) from the merge. Any other gnbench-eval option may follow OUT. The array
# must be contiguous (--array=0-N-1, or any A-B): shard I of N is the task's place in it.
#SBATCH --job-name=gnbench-eval
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=gnbench-eval-%A_%a.log
set -euo pipefail
bin=${GNBENCH_BIN:-${SLURM_SUBMIT_DIR:-.}/build}
if [[ "${1:-}" == "--merge" ]]; then
  out=${2:?usage: eval.sbatch --merge OUT}
  shift 2
  mapfile -t shards < <(find "$out/shards" -mindepth 1 -maxdepth 1 -type d | sort -V)
  exec "$bin/gnbench-eval" merge --out "$out" "$@" "${shards[@]}"
fi
out=${1:?usage: eval.sbatch OUT [gnbench-eval options]}
shift
: "${SLURM_ARRAY_TASK_ID:?run it as an array job: sbatch --array=0-N-1 ...}"
i=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
n=${SLURM_ARRAY_TASK_COUNT}
if (( SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 != n )); then
  echo "eval.sbatch: the array must be contiguous (--array=0-$((n - 1)))" >&2
  exit 2
fi
mkdir -p "$out/shards"
workers=(--workers "${SLURM_CPUS_PER_TASK:-1}")
[[ " $* " == *" --workers "* ]] && workers=()
exec "$bin/gnbench-eval" "$@" "${workers[@]}" --shard "$i/$n" \
  --out "$out/shards/$i"
