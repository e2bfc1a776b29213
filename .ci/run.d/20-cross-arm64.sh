#!/usr/bin/env bash
# CI: the core tests cross-compiled for arm64 and run under qemu-user (docs/build.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
make cross-deps CROSS_DEPS_ARCHES=arm64
start=$(date +%s)
make cross-test ARCH=arm64
echo "cross-test arm64: $(( $(date +%s) - start )) s"
