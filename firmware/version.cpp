#include "firmware/version.hpp"

#include "version.h"  // generated into build/<arch>/gen/ by mk/version.mk

namespace fw {
const char* firmware_version() { return "soccer 1 (git " SOCCER_VERSION ")"; }
}  // namespace fw
