#!/bin/sh
# Runs every GoogleTest binary given, then each extra check command (after "--", counted as one
# test each), and prints one summary line: "tests: N passed, N failed".
# Usage: run_tests.sh BUILD_DIR TEST_BIN... [-- CHECK_COMMAND...]; non-zero exit on any failure.
#
# TEST_JOBS binaries (default 2) run at once, in the order given as places free up (put the long
# ones first), each into its own log, BUILD_DIR/test-logs/NAME.log (kept after the run). The
# binaries named in TEST_SERIAL (basenames, e.g. "test_hil test_p2os") run after them, one at a
# time with nothing else of this script's running: their tests have wall-clock deadlines (pty and
# serial-emulator links, the watchdog, signals to a running firmware). The check commands run last,
# one at a time. Results are printed in the order given, a failed binary's log in full, each line
# with the wall seconds the binary took.
if [ "${1:-}" = "--one" ]; then
  # one binary into its log; the log's last line is "run_tests: rc RC SECONDS"
  t=$2; log=$3/$(basename "$2").log
  start=$(date +%s)
  "$t" --gtest_brief=1 >"$log" 2>&1
  rc=$?
  echo "run_tests: rc $rc $(( $(date +%s) - start ))" >>"$log"
  exit 0
fi

build=$1; shift
jobs=${TEST_JOBS:-2}
logs=$build/test-logs
mkdir -p "$logs" || exit 1
passed=0; failed=0; broken=""
bins=""; par=""; ser=""
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  bins="$bins $1"
  case " ${TEST_SERIAL:-} " in
    *" $(basename "$1") "*) ser="$ser $1" ;;
    *) par="$par $1" ;;
  esac
  shift
done
[ "${1:-}" = "--" ] && shift

for t in $bins; do rm -f "$logs/$(basename "$t").log"; done
[ -z "$par" ] || printf '%s\n' $par | xargs -P "$jobs" -I '{}' sh "$0" --one '{}' "$logs"
for t in $ser; do sh "$0" --one "$t" "$logs"; done

for t in $bins; do
  name=$(basename "$t")
  log=$logs/$name.log
  last=$(tail -n 1 "$log" 2>/dev/null)
  case "$last" in
    "run_tests: rc "*) rc=$(echo "$last" | cut -d' ' -f3); secs=$(echo "$last" | cut -d' ' -f4) ;;
    *) rc=127; secs=0 ;;
  esac
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" 2>/dev/null | tail -n 1)
  # --gtest_brief prints one "[  FAILED  ] Suite.Name (N ms)" line per failed test
  f=$(grep -c '^\[  FAILED  \] [^0-9].* ([0-9]* ms)$' "$log" 2>/dev/null)
  p=${p:-0}; f=${f:-0}
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    # crashed or exited without a gtest summary: count the binary as one failure
    f=1; broken="$broken $name"
  fi
  [ "$f" -ne 0 ] && cat "$log"
  echo "$name: $p passed, $f failed ($secs s)"
  passed=$((passed + p)); failed=$((failed + f))
done

tmp=${TMPDIR:-/tmp}/soccer-tests.$$
for check in "$@"; do
  if sh -c "$check" >"$tmp" 2>&1; then
    passed=$((passed + 1)); tail -n 1 "$tmp"
  else
    failed=$((failed + 1)); cat "$tmp"; echo "check failed: $check"
  fi
done
rm -f "$tmp"
[ -n "$broken" ] && echo "crashed or no summary:$broken"
echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
