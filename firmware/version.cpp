#include "firmware/version.hpp"

#include "version.h"  // generated into build/<arch>/gen/ by mk/version.mk

namespace fw {
const char* firmware_version() { return SOCCER_VERSION; }
}  // namespace fw
