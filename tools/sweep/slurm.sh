#!/bin/sh
# Submits a sharded experiment sweep to Slurm: a job array of SHARDS tasks (slurm.sbatch, one
# shard each) and a report job that runs when every task has succeeded
# (--dependency=afterok), writing DIR/report.txt.
#
# usage: tools/sweep/slurm.sh [-n SHARDS] [-d DIR] [-b EXPERIMENTS] [-p PARTITION] -- EXPERIMENTS_ARGS...
#   -n SHARDS       array tasks (default 16)
#   -d DIR          results directory on a filesystem every node sees (default out/sweep)
#   -b EXPERIMENTS  the experiments binary (default build/<arch>/bin/experiments)
#   -p PARTITION    Slurm partition (default: the cluster's)
# Prints the two job ids; `squeue` shows them, DIR/report.txt holds the report afterwards.
set -eu
shards=16 dir=out/sweep bin= part=
while getopts n:d:b:p:h opt; do
  case $opt in
    n) shards=$OPTARG ;; d) dir=$OPTARG ;; b) bin=$OPTARG ;; p) part=$OPTARG ;;
    h) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ "${1:-}" = "--" ] && shift
case $shards in ''|*[!0-9]*|0) echo "slurm.sh: -n \"$shards\": need a whole number >= 1" >&2; exit 2 ;; esac
command -v sbatch >/dev/null || { echo "slurm.sh: sbatch not found (not a Slurm submit host)" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "$bin" ]; then
  arch=$(uname -m | sed -e 's/^aarch64$/arm64/' -e 's/^armv7l$/armhf/')
  bin=build/$arch/bin/experiments
fi
[ -x "$bin" ] || { echo "slurm.sh: $bin: not built (make all)" >&2; exit 2; }
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
mkdir -p "$dir"
case $dir in /*) ;; *) dir=$(pwd)/$dir ;; esac
rm -f "$dir"/shard_*.csv
for a in "$@"; do case $a in *[[:space:]]*) echo "slurm.sh: arguments with spaces are not passed through Slurm: \"$a\"" >&2; exit 2 ;; esac; done
set -- "$@"
p=
[ -n "$part" ] && p="--partition=$part"
# The tasks run in this directory (relative paths such as --config resolve as here), their
# output goes to DIR.
array=$(SWEEP_BIN=$bin SWEEP_DIR=$dir SWEEP_ARGS="$*" sbatch --parsable $p --chdir="$(pwd)" \
        --output="$dir/soccer-sweep-%A_%a.out" --array=0-$((shards - 1)) --export=ALL "$here/slurm.sbatch")
array=${array%%;*}
report=$(sbatch --parsable $p --chdir="$(pwd)" --dependency=afterok:"$array" --job-name=soccer-sweep-report \
         --output="$dir/report.out" --wrap="'$bin' report '$dir'/shard_*.csv > '$dir/report.txt'")
echo "array job $array ($shards shards), report job $report -> $dir/report.txt"
