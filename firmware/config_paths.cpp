// The path keys and their resolution.
#include "firmware/config_paths.hpp"

#include <unistd.h>

namespace fw {
namespace {

// Every key whose value is a file path (add new ones here).
std::string* (*const kPathKeys[])(Config&) = {
    [](Config& c) { return &c.behaviors.avoid_model; },
    [](Config& c) { return &c.recorder.dir; },
    [](Config& c) { return &c.camera.replay_path; },
};
constexpr int kPathCount = sizeof kPathKeys / sizeof kPathKeys[0];
static_assert(kPathCount <= ConfigPaths::kMax, "raise ConfigPaths::kMax");

bool relative(const std::string& p) { return !p.empty() && p[0] != '/'; }

std::string current_dir() {
    char buf[4096];
    return getcwd(buf, sizeof buf) ? std::string(buf) : std::string(".");
}

}  // namespace

std::string directory_of(const std::string& file) {
    const std::size_t slash = file.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return file.substr(0, slash);
}

ConfigPaths take_paths(Config& cfg) {
    ConfigPaths saved;
    for (int i = 0; i < kPathCount; ++i) {
        std::string* v = kPathKeys[i](cfg);
        saved.value[i] = *v;
        v->clear();  // a text key cannot be set empty from a file: empty afterwards = not given
    }
    return saved;
}

void resolve_paths(Config& cfg, const ConfigPaths& defaults, const char* config_file) {
    const std::string dir = directory_of(config_file);
    for (int i = 0; i < kPathCount; ++i) {
        std::string* v = kPathKeys[i](cfg);
        if (v->empty())
            *v = defaults.value[i];
        else if (relative(*v) && dir != ".")
            *v = dir + "/" + *v;
    }
}

void absolute_paths(Config& cfg) {
    const std::string cwd = current_dir();
    for (int i = 0; i < kPathCount; ++i) {
        std::string* v = kPathKeys[i](cfg);
        if (relative(*v)) *v = cwd + "/" + *v;
    }
}

}  // namespace fw
