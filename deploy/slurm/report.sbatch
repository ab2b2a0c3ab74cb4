#!/bin/bash
# The report of a sharded nyquist study, built from the shared cache alone
# once every shard has finished (deploy/slurm/submit makes it depend on the
# array with --dependency=afterok:<array job>). It fails, listing the
# missing jobs, if the cache lacks any.
#   sbatch --dependency=afterok:ARRAY_JOB deploy/slurm/report.sbatch STUDY_FILE [nyquist study options]
# NYQUIST names the nyquist binary (default: nyquist on PATH).
#SBATCH --job-name=nyquist-report
#SBATCH --output=nyquist-report-%j.out
set -euo pipefail
if [[ $# -lt 1 ]]; then
    echo "usage: sbatch report.sbatch STUDY_FILE [nyquist study options]" >&2
    exit 2
fi
study=$1
shift
exec "${NYQUIST:-nyquist}" study "$study" --quiet --report-only "$@"
