#!/bin/sh
# The vision regression guard (make bench-check; docs/vision.md "Regression guard"): runs the
# stage benchmarks of bench_vision RUNS times, takes each stage's median same-run ratio to the
# OpenCV peer (OpenCV's whole pipeline / the stage), and compares it with the accepted table.
# A stage whose ratio fell by more than TOLERANCE percent (it got that much slower relative to
# the peer) is named and the exit status is 1. ACCEPT=1 writes the measured ratios as the new table.
# Usage: vision_bench_check.sh BENCH_BINARY TABLE
set -eu
bench=$1
table=$2
runs=${RUNS:-5}
tol=${TOLERANCE:-15}
filter='BM_(resize_160x120|huv_80x60|classify_bruce_80x60|resize_portable_160x120|huv_portable_80x60|classify_bruce_portable_80x60|regions_80x60|features_80x60|geometry_80x60|wall_profile_80x60|e2e_bruce_160x120|e2e_bruce_portable_160x120|opencv_e2e_160x120)$'
out=${TMPDIR:-/tmp}/vision-bench-check.$$
: >"$out"
i=1
while [ "$i" -le "$runs" ]; do
  echo "bench-check: run $i of $runs"
  "$bench" --benchmark_filter="$filter" --benchmark_min_time=0.2 | grep '^bench: vision.stage' >>"$out"
  i=$((i + 1))
done
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)
# Median per stage of the ratio (vision.stage_ratio.*) and of the time (vision.stage.*, us).
median_of() {
  awk -v kind="$1" '$2 ~ "^vision\\." kind "\\." { split($2, a, "."); s = a[3]; v[s] = v[s] " " $3 }
  END { for (s in v) { n = split(v[s], x, " "); for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++)
          if (x[j] < x[i]) { t = x[i]; x[i] = x[j]; x[j] = t }
        print s, (n % 2 ? x[(n + 1) / 2] : (x[n / 2] + x[n / 2 + 1]) / 2) } }' "$out" | sort
}
medians=$(median_of stage_ratio)
times=$(median_of stage)
rm -f "$out"
if [ "${ACCEPT:-0}" = 1 ]; then
  {
    echo "# Accepted per-stage costs of the vision pipeline as same-run ratios to the OpenCV peer"
    echo "# (OpenCV's whole 160x120 pipeline / the stage; higher is faster). Written by"
    echo "# make bench-check ACCEPT=1 on $(date -u +%Y-%m-%d), CPU: $cpu, median of $runs runs."
    echo "# stage ratio"
    echo "$medians"
  } >"$table"
  echo "bench-check: wrote $table"
  exit 0
fi
echo "bench-check: CPU $cpu; stage: now / accepted ratio to OpenCV (median of $runs runs), tolerance $tol%; median us"
echo "$times" >"$out.times"
echo "$medians" | awk -v tol="$tol" -v table="$table" -v times="$out.times" '
  BEGIN { while ((getline line < table) > 0) { if (line ~ /^#/ || line == "") continue; split(line, f, " "); acc[f[1]] = f[2] }
          while ((getline line < times) > 0) { split(line, f, " "); us[f[1]] = f[2] } }
  { s = $1; now = $2
    if (!(s in acc)) { printf "  %-15s %8.1f x  (not in the accepted table)\n", s, now; next }
    change = (acc[s] / now - 1) * 100   # how much more the stage costs relative to the peer
    flag = change > tol ? "  SLOWER" : ""
    printf "  %-15s %8.1f x / %8.1f x  %+6.1f%% cost  %8.3f us%s\n", s, now, acc[s], change, us[s], flag
    seen[s] = 1; n++; if (change > tol) { slow++; names = names " " s } }
  END { system("rm -f " times)
        for (s in acc) if (!(s in seen)) { printf "  %-15s not measured (in the accepted table)\n", s; slow++; names = names " " s }
        printf "bench-check: %d stages, %d more than %d%% slower relative to the peer or missing%s\n", n, slow, tol, (slow ? ":" names : "")
        exit slow ? 1 : 0 }'
