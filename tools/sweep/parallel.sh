#!/bin/sh
# A sharded experiment sweep with GNU parallel, on this machine or over ssh, then the merged
# report. Every shard is `experiments ARGS --shard K/N --results DIR/shard_K.csv`; the report is
# `experiments report DIR/shard_*.csv`, the same table and run: line as one unsharded run.
#
# usage: tools/sweep/parallel.sh [-n SHARDS] [-j JOBS] [-d DIR] [-b EXPERIMENTS]
#                                [-S SSHLOGINS] -- EXPERIMENTS_ARGS...
#   -n SHARDS      shards (default 4)
#   -j JOBS        shards running at once on each host (default: its cores)
#   -d DIR         results directory, shared by every host (default out/sweep)
#   -b EXPERIMENTS the experiments binary, the same path on every host (default build/<arch>/bin/experiments)
#   -S SSHLOGINS   GNU parallel's --sshlogin list, e.g. "2/ws1,2/ws2,:" (":" is this machine); the
#                  hosts need this checkout, the binary and DIR at the same paths (NFS home)
# Example: tools/sweep/parallel.sh -n 8 -- --random 1000 --seed 3 --gain 0.6:1.5
set -eu
shards=4 jobs= dir=out/sweep bin= logins=
while getopts n:j:d:b:S:h opt; do
  case $opt in
    n) shards=$OPTARG ;; j) jobs=$OPTARG ;; d) dir=$OPTARG ;; b) bin=$OPTARG ;; S) logins=$OPTARG ;;
    h) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ "${1:-}" = "--" ] && shift
case $shards in ''|*[!0-9]*|0) echo "parallel.sh: -n \"$shards\": need a whole number >= 1" >&2; exit 2 ;; esac
command -v parallel >/dev/null || { echo "parallel.sh: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }
if [ -z "$bin" ]; then
  arch=$(uname -m | sed -e 's/^aarch64$/arm64/' -e 's/^armv7l$/armhf/')
  bin=build/$arch/bin/experiments
fi
[ -x "$bin" ] || { echo "parallel.sh: $bin: not built (make all)" >&2; exit 2; }
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
mkdir -p "$dir"
case $dir in /*) ;; *) dir=$(pwd)/$dir ;; esac
rm -f "$dir"/shard_*.csv "$dir"/shard_*.log
# Quote the sweep's own arguments once, for the shell each shard runs in.
args=
for a in "$@"; do args="$args '$(printf '%s' "$a" | sed "s/'/'\\\\''/g")'"; done
set -- --halt now,fail=1 --joblog "$dir/joblog.txt"
[ -n "$jobs" ] && set -- "$@" -j "$jobs"
[ -n "$logins" ] && set -- "$@" --sshlogin "$logins" --workdir "$(pwd)"
seq 0 $((shards - 1)) | parallel "$@" \
  "'$bin' $args --shard {}/$shards --results '$dir/shard_{}.csv' -j 1 --no-pictures --no-progress > '$dir/shard_{}.log' 2>&1" ||
  { echo "parallel.sh: a shard failed; see $dir/shard_*.log and $dir/joblog.txt" >&2; exit 1; }
"$bin" report "$dir"/shard_*.csv | tee "$dir/report.txt"
