// The firmware's version: "soccer 1 (git DESCRIBE)", DESCRIBE being `git describe --always
// --dirty` of the tree it was built from, or "unknown" outside a git checkout. Written into logs and experiment results.
#pragma once

namespace fw {
const char* firmware_version();
}
