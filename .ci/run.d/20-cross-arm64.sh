#!/usr/bin/env bash
# CI: the core tests cross-compiled for arm64 and run under qemu-user (docs/build.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
make cross-deps CROSS_DEPS_ARCHES=arm64
start=$(date +%s)
# Line tables only: CI runs the tests, nobody debugs these objects; the code is the same as -g's.
make cross-test ARCH=arm64 OPT="-O2 -g1"
echo "cross-test arm64: $(( $(date +%s) - start )) s"
