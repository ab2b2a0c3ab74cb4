#!/bin/bash
# One shard of a nyquist study, as one task of a Slurm job array.
#   sbatch --array=1-N deploy/slurm/study.sbatch STUDY_FILE [nyquist study options]
# Task I of the array renders shard I/N (N = SLURM_ARRAY_TASK_COUNT) into the
# cache folder given with --cache (a folder every node sees); it writes no
# report. deploy/slurm/submit submits the array and the report job together.
# NYQUIST names the nyquist binary (default: nyquist on PATH).
#SBATCH --job-name=nyquist-shard
#SBATCH --output=nyquist-shard-%A_%a.out
set -euo pipefail
if [[ -z ${SLURM_ARRAY_TASK_ID:-} || -z ${SLURM_ARRAY_TASK_COUNT:-} ]]; then
    echo "study.sbatch: not a job array task (submit with sbatch --array=1-N)" >&2
    exit 2
fi
if [[ ${SLURM_ARRAY_TASK_MIN:-1} != 1 || ${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT} != "$SLURM_ARRAY_TASK_COUNT" ]]; then
    echo "study.sbatch: the array must be 1-N without gaps (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}, $SLURM_ARRAY_TASK_COUNT tasks)" >&2
    exit 2
fi
if [[ $# -lt 1 ]]; then
    echo "usage: sbatch --array=1-N study.sbatch STUDY_FILE [nyquist study options]" >&2
    exit 2
fi
study=$1
shift
threads=()
if [[ -n ${SLURM_CPUS_PER_TASK:-} ]]; then
    threads=(--threads "$SLURM_CPUS_PER_TASK")
fi
echo "nyquist shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT on $(hostname) (job ${SLURM_ARRAY_JOB_ID:-?})"
exec "${NYQUIST:-nyquist}" study "$study" --quiet --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "${threads[@]}" "$@"
