#!/usr/bin/env bash
# The sweep on a real batch scheduler: a one-node Slurm cluster, a job array, the merged report.
set -euo pipefail
make --no-print-directory test-slurm
