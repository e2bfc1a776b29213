#!/bin/sh
# Runs every GoogleTest binary given, then each extra check command (after "--", counted as one
# test each), and prints one summary line: "tests: N passed, N failed".
# Usage: run_tests.sh BUILD_DIR TEST_BIN... [-- CHECK_COMMAND...]; non-zero exit on any failure.
build=$1; shift
passed=0; failed=0; broken=""
log=${TMPDIR:-/tmp}/soccer-tests.$$
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  t=$1; shift
  name=$(basename "$t")
  "$t" --gtest_brief=1 >"$log" 2>&1
  rc=$?
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  # --gtest_brief prints one "[  FAILED  ] Suite.Name (N ms)" line per failed test
  f=$(grep -c '^\[  FAILED  \] [^0-9].* ([0-9]* ms)$' "$log")
  p=${p:-0}; f=${f:-0}
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    # crashed or exited without a gtest summary: count the binary as one failure
    f=1; broken="$broken $name"
  fi
  [ "$f" -ne 0 ] && cat "$log"
  echo "$name: $p passed, $f failed"
  passed=$((passed + p)); failed=$((failed + f))
done
[ "$1" = "--" ] && shift
for check in "$@"; do
  if sh -c "$check" >"$log" 2>&1; then
    passed=$((passed + 1)); tail -n 1 "$log"
  else
    failed=$((failed + 1)); cat "$log"; echo "check failed: $check"
  fi
done
rm -f "$log"
[ -n "$broken" ] && echo "crashed or no summary:$broken"
echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
