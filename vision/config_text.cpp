// Parsing and printing of the [vision] keys; strict: trailing junk or out-of-range values fail.
#include "vision/config_text.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace vision {

namespace {

const char* const kClassNames[kNumClasses] = {"ball", "goal", "line"};

bool parse_long(const char* s, long lo, long hi, long& out) {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (end == s || errno != 0) return false;
    while (*end == ' ' || *end == '\t') ++end;
    if (*end != '\0' || v < lo || v > hi) return false;
    out = v;
    return true;
}

bool parse_float(const char* s, float lo, float hi, float& out) {
    errno = 0;
    char* end = nullptr;
    const float v = std::strtof(s, &end);
    if (end == s || errno != 0) return false;
    while (*end == ' ' || *end == '\t') ++end;
    if (*end != '\0' || !(v >= lo && v <= hi)) return false;
    out = v;
    return true;
}

bool parse_levels(const char* s, std::uint8_t out[6]) {
    const char* p = s;
    for (int i = 0; i < 6; ++i) {
        errno = 0;
        char* end = nullptr;
        const long v = std::strtol(p, &end, 10);
        if (end == p || errno != 0 || v < 0 || v > 255) return false;
        out[i] = static_cast<std::uint8_t>(v);
        p = end;
        while (*p == ' ' || *p == '\t' || *p == ',') ++p;
    }
    return *p == '\0';
}

}  // namespace

bool set_vision_key(VisionConfig& cfg, const char* key, const char* value, const char** error) {
    auto fail = [&](const char* msg) {
        if (error) *error = msg;
        return false;
    };
    long n = 0;
    if (std::strcmp(key, "classifier") == 0) {
        if (std::strcmp(value, "linear") == 0) cfg.classifier = ClassifierKind::linear;
        else if (std::strcmp(value, "bruce") == 0) cfg.classifier = ClassifierKind::bruce;
        else if (std::strcmp(value, "alife") == 0) cfg.classifier = ClassifierKind::alife;
        else return fail("classifier must be linear, bruce or alife");
        return true;
    }
    for (int k = 0; k < kNumClasses; ++k) {
        const std::size_t len = std::strlen(kClassNames[k]);
        if (std::strncmp(key, kClassNames[k], len) != 0 || key[len] != '_') continue;
        const char* rest = key + len + 1;
        ClassThresholds& c = cfg.thresholds.cls[k];
        if (std::strcmp(rest, "lo") == 0 || std::strcmp(rest, "hi") == 0) {
            std::uint8_t v[6];
            if (!parse_levels(value, v)) return fail("expected six levels 0..255: R G B H U V");
            std::memcpy(rest[0] == 'l' ? c.lo : c.hi, v, 6);
            c.enabled = true;
            return true;
        }
        if (std::strcmp(rest, "min_area_px") == 0) {
            if (!parse_long(value, 0, 1 << 20, n)) return fail("min_area_px must be an integer 0..1048576");
            cfg.min_area_px[k] = static_cast<std::int32_t>(n);
            return true;
        }
        if (std::strcmp(rest, "enabled") == 0) {
            if (std::strcmp(value, "true") == 0) c.enabled = true;
            else if (std::strcmp(value, "false") == 0) c.enabled = false;
            else return fail("enabled must be true or false");
            return true;
        }
        // Not a class key after all (e.g. ball_radius_cm): the keys below decide.
    }
    if (std::strcmp(key, "resize_factor") == 0) {
        if (!parse_long(value, 1, 8, n)) return fail("resize_factor must be 1..8");
        cfg.resize_factor = static_cast<int>(n);
    } else if (std::strcmp(key, "ball_radius_cm") == 0) {
        if (!parse_float(value, 0.5f, 100, cfg.ball_radius_cm)) return fail("ball_radius_cm must be 0.5..100");
    } else if (std::strcmp(key, "line_height_cm") == 0) {
        if (!parse_float(value, 0, 200, cfg.line_height_cm)) return fail("line_height_cm must be 0..200");
    } else if (std::strcmp(key, "alife_seed") == 0) {
        if (!parse_long(value, 0, 0x7fffffffL, n)) return fail("alife_seed must be 0..2147483647");
        cfg.alife_seed = static_cast<std::uint64_t>(n);
    } else if (std::strcmp(key, "alife_agents") == 0) {
        if (!parse_long(value, 1, 2500, n)) return fail("alife_agents must be 1..2500");
        cfg.alife_agents = static_cast<int>(n);
    } else if (std::strcmp(key, "alife_steps_per_frame") == 0) {
        if (!parse_long(value, 1, 100, n)) return fail("alife_steps_per_frame must be 1..100");
        cfg.alife_steps_per_frame = static_cast<int>(n);
    } else {
        return fail("unknown [vision] key");
    }
    return true;
}

void write_vision_section(std::FILE* out, const VisionConfig& cfg) {
    static const char* const kKinds[] = {"linear", "bruce", "alife"};
    std::fprintf(out, "[vision]\n");
    std::fprintf(out, "classifier = %s\n", kKinds[static_cast<int>(cfg.classifier)]);
    std::fprintf(out, "; levels: R G B H U V (H: hue 0..255 for 0..360 deg; lo > hi = wrapped)\n");
    for (int k = 0; k < kNumClasses; ++k) {
        const ClassThresholds& c = cfg.thresholds.cls[k];
        // _enabled after _lo / _hi: setting those enables the class, so a disabled class must be
        // disabled after them to read back disabled.
        std::fprintf(out, "%s_lo = %d %d %d %d %d %d\n", kClassNames[k], c.lo[0], c.lo[1], c.lo[2], c.lo[3], c.lo[4], c.lo[5]);
        std::fprintf(out, "%s_hi = %d %d %d %d %d %d\n", kClassNames[k], c.hi[0], c.hi[1], c.hi[2], c.hi[3], c.hi[4], c.hi[5]);
        std::fprintf(out, "%s_enabled = %s\n", kClassNames[k], c.enabled ? "true" : "false");
        std::fprintf(out, "%s_min_area_px = %d\n", kClassNames[k], cfg.min_area_px[k]);
    }
    std::fprintf(out, "resize_factor = %d\n", cfg.resize_factor);
    std::fprintf(out, "ball_radius_cm = %g\n", cfg.ball_radius_cm);
    std::fprintf(out, "line_height_cm = %g\n", cfg.line_height_cm);
    std::fprintf(out, "alife_seed = %llu\n", static_cast<unsigned long long>(cfg.alife_seed));
    std::fprintf(out, "alife_agents = %d\n", cfg.alife_agents);
    std::fprintf(out, "alife_steps_per_frame = %d\n", cfg.alife_steps_per_frame);
}

}  // namespace vision
