// Tests run from the repository's root (make test). A config file a test writes elsewhere (a
// temporary directory) has its relative paths resolved from its own directory, as the firmware
// does for every config file, so such a test names repository files absolutely.
#pragma once
#include <unistd.h>

#include <string>

inline std::string repo_path(const std::string& relative) {
    char buf[4096];
    return getcwd(buf, sizeof buf) ? std::string(buf) + "/" + relative : relative;
}
