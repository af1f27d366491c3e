#!/bin/bash
# A walkthrough rendered as a Slurm job array: task i of N renders `--chunk i/N` (whole
# keyframe segments, see README "Render farms") into one shared folder. Frames appear only
# by atomic rename, and --resume keeps the ones that exist, so a requeued or rerun task
# renders only what is missing. The frames equal those of one run over the whole walkthrough.
#
#   sbatch --array=1-8 tools/slurm/walkthrough-array.sbatch
#   WT_OUT=/shared/atrium/%04d.exr WT_ARGS="--scene atrium --size 1280x720" sbatch --array=1-8 ...
#
# WT_ARGS: the render options, the same for every task (not --chunk, --frames, --out,
# --threads or --resume, which this script sets); WT_THREADS overrides the CPUs Slurm gives.
# N (the array's size) may be at most the number of initial segments (frames / --key-every,
# rounded up); `walkthrough info` prints the frame count. Run from the project root (sbatch
# starts the job in the folder it was submitted from) or set WT_BIN.
#SBATCH --job-name=walkthrough
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --output=walkthrough-%A_%a.log
#SBATCH --requeue

set -euo pipefail

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" || -z "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
  echo "walkthrough-array.sbatch: submit it as an array job: sbatch --array=1-N $0" >&2
  exit 2
fi
# --chunk is 1-based: the array must be 1-N with step 1 (not 0-based, not 1-N:2), unless
# WT_CHUNKS gives N, to rerun some tasks of an earlier array: WT_CHUNKS=8 sbatch --array=3,5 ...
CHUNKS=${WT_CHUNKS:-$SLURM_ARRAY_TASK_COUNT}
if [[ -z "${WT_CHUNKS:-}" ]] &&
   { [[ -n "${SLURM_ARRAY_TASK_MIN:-}" && "${SLURM_ARRAY_TASK_MIN}" != 1 ]] ||
     [[ -n "${SLURM_ARRAY_TASK_MAX:-}" && "${SLURM_ARRAY_TASK_MAX}" != "${SLURM_ARRAY_TASK_COUNT}" ]]; }; then
  echo "walkthrough-array.sbatch: use --array=1-N, or set WT_CHUNKS=N (tasks ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}, ${SLURM_ARRAY_TASK_COUNT} of them)" >&2
  exit 2
fi

WT_BIN=${WT_BIN:-build/tools/walkthrough}
WT_OUT=${WT_OUT:-out/farm/%04d.exr}
# Word splitting of WT_ARGS is intended: it holds several options.
# shellcheck disable=SC2086
exec "$WT_BIN" render ${WT_ARGS:-} \
  --chunk "${SLURM_ARRAY_TASK_ID}/${CHUNKS}" \
  --threads "${WT_THREADS:-${SLURM_CPUS_PER_TASK:-0}}" \
  --out "$WT_OUT" --resume
