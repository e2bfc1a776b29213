// The firmware's version: `git describe --always --dirty` of the tree it was built from, or
// "unknown" outside a git checkout. Written into logs and experiment results.
#pragma once

namespace fw {
const char* firmware_version();
}
