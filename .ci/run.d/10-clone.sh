#!/usr/bin/env bash
# CI step: the repository stands alone. Clone this checkout's HEAD into an empty temporary
# directory (no reference folder, no build/ beside it), build only the J48 (behaviors) and vision test
# binaries there and run them. A test or tool that reads anything outside the repository fails here.
# The checkout's objects and libraries of this same commit (when make test has built them) are
# copied into the clone after the checkout, so make there only links the two test binaries;
# with none it builds them from the clone's sources.
# Usage: bash .ci/run.d/10-clone.sh   (from anywhere; run by .ci/run after make test)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/soccer-clone.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
clone=$tmp/soccer
rev=$(git -C "$root" rev-parse HEAD)

fail() { echo "clone-test: FAILED: $*"; exit 1; }

# Source, build and test files must not name the team's reference folder (docs may mention it).
if git -C "$root" grep -n -I -e '\.\./shared/' -- \
     '*.cpp' '*.hpp' '*.h' '*.sh' '*.mk' '*.py' 'Makefile' ':!.ci/' >"$tmp/grep.txt"; then
  cat "$tmp/grep.txt"; fail "files above read outside the repository"
fi

git clone -q --no-hardlinks "$root" "$clone"
git -C "$clone" checkout -q --detach "$rev"
[ ! -e "$tmp/shared" ] || fail "$tmp/shared exists"
cd "$clone"
arch=$(uname -m | sed -e 's/^aarch64$/arm64/' -e 's/^armv7l$/armhf/')
bins="build/$arch/tests/test_behaviors build/$arch/tests/test_vision"
# Only a clean checkout's objects, up to date there, are this commit's; copied after the clone,
# they are newer than its sources.
if [ -d "$root/build/$arch/obj" ] && [ -z "$(git -C "$root" status --porcelain --untracked-files=no)" ] &&
   ! (cd "$root" && make -n --no-print-directory $bins 2>&1 | grep -q -e ' CXX ' -e ' AR ' -e ' LD '); then
  mkdir -p "build/$arch"
  # The precompiled header first: the test objects copied after it are newer, so they stay.
  [ ! -d "$root/build/$arch/pch" ] || cp -r "$root/build/$arch/pch" "build/$arch/"
  cp -r "$root/build/$arch/obj" "$root/build/$arch/lib" "build/$arch/"
  [ ! -d "$root/build/$arch/gen" ] || cp -r "$root/build/$arch/gen" "build/$arch/"
  echo "clone-test: objects of the checkout's build copied in (same commit, clean tree)"
fi
echo "clone-test: building $bins in $clone (HEAD $rev)"
nice -n 5 make --no-print-directory -j2 $bins >"$tmp/build.log" 2>&1 || { tail -40 "$tmp/build.log"; fail "build"; }
# Run from the clone's root, as make test does; tests/run_tests.sh prints the summary line.
sh tests/run_tests.sh "build/$arch" $bins >"$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; fail "tests"; }
grep -E '^test_(behaviors|vision): ' "$tmp/run.log"
echo "clone-test: J48 and vision suites pass in a clone with nothing beside it ($(tail -n 1 "$tmp/run.log"))"
