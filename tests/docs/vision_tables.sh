#!/bin/sh
# Regenerates the accuracy tables of docs/vision.md from what the code produces, so they cannot
# drift: every block between
#   <!-- generated: KIND ARGS -->   and   <!-- end generated -->
# is replaced by the table build/<arch>/bin/vision_accuracy gives for it. KINDs:
#   full ARGS           the nine-row table of one run (`vision_accuracy ARGS`)
#   sweep G,G,... ARGS  one row per gain G of `vision_accuracy ARGS --gain G` (Bruce and ALife IoU)
#   calibrated G,G,...  Bruce IoU per gain with thresholds calibrated by tools/calibrate on
#                       other frames (the commands are printed in the block's caption)
# Usage (from the repository root, after `make all`):
#   sh tests/docs/vision_tables.sh           check: exit 1 and a diff when docs/vision.md differs
#   sh tests/docs/vision_tables.sh --write   rewrite docs/vision.md
# The figures are pixel counts from seeded simulations: the same on any machine and load.
set -eu
mode=${1:-}
doc=docs/vision.md
arch=$(uname -m | sed -e 's/^aarch64$/arm64/' -e 's/^armv7l$/armhf/')
bin=${BIN:-build/$arch/bin}
[ -x "$bin/vision_accuracy" ] || { echo "vision_tables: $bin/vision_accuracy missing (make all)"; exit 2; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vision-tables.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# The nine-row table of one run.
full() {
  echo "| classifier | class | pixel recall | pixel precision | IoU | found / frames with >= 10 px of it | objects reported with 0 px of it |"
  echo "|---|---|---|---|---|---|---|"
  "$bin/vision_accuracy" "$@" | awk '
    $1 == "linear" || $1 == "bruce" || $1 == "alife" {
      name = $1 == "bruce" ? "Bruce" : ($1 == "alife" ? "ALife" : "linear")
      printf "| %s | %s | %s | %s | %s | %s | %s |\n", name, $2, $3, $4, $5, $6, $7 }'
}

# IoU of classifier $1 for ball, goal, line from a run's output on stdin: "b / g / l".
iou3() { awk -v c="$1" '$1 == c { v[$2] = $5 } END { printf "%s / %s / %s", v["ball"], v["goal"], v["line"] }'; }
found() { awk -v c="$1" -v k="$2" '$1 == c && $2 == k { print $6 }'; }

sweep() {
  gains=$1; shift
  echo "| gain G | Bruce IoU ball / goal / line | Bruce line found | ALife IoU ball / goal / line |"
  echo "|---|---|---|---|"
  for g in $(echo "$gains" | tr ',' ' '); do
    "$bin/vision_accuracy" "$@" --gain "$g" >"$tmp/run"
    echo "| $g | $(iou3 bruce <"$tmp/run") | $(found bruce line <"$tmp/run") | $(iou3 alife <"$tmp/run") |"
  done
}

calibrated() {
  gains=$1
  "$bin/vision_accuracy" 20 5 99 --gain 0.7:1.4 --noise 1:4 --dump "$tmp/s" >/dev/null
  pairs=$(for img in "$tmp"/s_?????.png; do printf '%s %s ' "$img" "${img%.png}_labels.png"; done)
  # shellcheck disable=SC2086
  "$bin/calibrate" "$tmp/cal.ini" $pairs >/dev/null 2>&1
  echo "| gain | Bruce IoU ball / goal / line (calibrated) | goal found |"
  echo "|---|---|---|"
  for g in $(echo "$gains" | tr ',' ' '); do
    "$bin/vision_accuracy" 40 10 1 --gain "$g" --noise 1:4 --config "$tmp/cal.ini" >"$tmp/run"
    echo "| $g | $(iou3 bruce <"$tmp/run") | $(found bruce goal <"$tmp/run") |"
  done
}

# Copy the doc, replacing each generated block.
out=$tmp/vision.md
: >"$out"
in_block=0
while IFS= read -r line || [ -n "$line" ]; do
  case $line in
    "<!-- generated: "*" -->")
      printf '%s\n' "$line" >>"$out"
      spec=${line#"<!-- generated: "}; spec=${spec%" -->"}
      # shellcheck disable=SC2086
      set -- $spec
      kind=$1; shift
      case $kind in
        full) full "$@" >>"$out" ;;
        sweep) sweep "$@" >>"$out" ;;
        calibrated) calibrated "$@" >>"$out" ;;
        *) echo "vision_tables: $doc: unknown block kind '$kind'"; exit 2 ;;
      esac
      in_block=1 ;;
    "<!-- end generated -->")
      in_block=0; printf '%s\n' "$line" >>"$out" ;;
    *) [ "$in_block" = 1 ] || printf '%s\n' "$line" >>"$out" ;;
  esac
done <"$doc"
[ "$in_block" = 0 ] || { echo "vision_tables: $doc: a generated block is not closed"; exit 2; }

if [ "$mode" = "--write" ]; then
  cp "$out" "$doc"
  echo "vision_tables: $doc rewritten"
elif diff -u "$doc" "$out" >"$tmp/diff"; then
  echo "vision_tables: $doc matches the code ($(grep -c '^<!-- generated: ' "$doc") tables)"
else
  cat "$tmp/diff"
  echo "vision_tables: $doc differs from what the code produces: run sh tests/docs/vision_tables.sh --write"
  exit 1
fi
