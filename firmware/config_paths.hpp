// Keys that name files (models, logs): a relative path given in a config file is relative to
// that file's directory, so an installed firmware started from anywhere finds its model; a path
// the file does not give keeps its default, relative to the current directory.
#pragma once
#include <string>

#include "firmware/config.hpp"

namespace fw {

// The path keys' values before a file is read (load_config keeps them aside, empties the keys,
// reads the file, then resolve_paths puts back what the file did not set).
struct ConfigPaths {
    static constexpr int kMax = 8;
    std::string value[kMax];
};
ConfigPaths take_paths(Config& cfg);
void resolve_paths(Config& cfg, const ConfigPaths& defaults, const char* config_file);
// Every relative path key made absolute against the current directory (no config file given).
void absolute_paths(Config& cfg);
// "dir/of/file" of "dir/of/file/soccer.ini"; "." for a bare file name.
std::string directory_of(const std::string& file);

}  // namespace fw
