// Per-trial conditions drawn from the trial's own seed.
#include "firmware/conditions.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace fw {

namespace {

std::uint64_t mix(std::uint64_t& s) {  // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
double uniform(std::uint64_t& s) { return static_cast<double>(mix(s) >> 11) * (1.0 / 9007199254740992.0); }
double draw(const ConditionRange& r, std::uint64_t& s) { return r.lo + (r.hi - r.lo) * uniform(s); }

}  // namespace

bool parse_condition_range(const char* text, double min, ConditionRange& out) {
    char* end = nullptr;
    const double lo = std::strtod(text, &end);
    if (end == text) return false;
    double hi = lo;
    if (*end == ':') {
        const char* b = end + 1;
        hi = std::strtod(b, &end);
        if (end == b) return false;
    }
    if (*end != '\0' || !std::isfinite(lo) || !std::isfinite(hi) || lo < min || hi < lo) return false;
    out.lo = lo;
    out.hi = hi;
    return true;
}

void draw_conditions(const ConditionRanges& r, TrialSpec& spec) {
    // Every draw is made whether its range is given or not: one condition's range does not move
    // another's draws.
    std::uint64_t s = spec.seed ^ 0xC0D17105C0D17105ull;
    const double gain = draw(r.gain, s);
    const double noise = draw(r.noise_dn, s);
    const double latency_ms = draw(r.latency_ms, s);
    const double blur = uniform(s);
    const double slip = draw(r.slip_sigma, s);
    spec.gain = r.gain.given() ? gain : 1.0;
    spec.read_noise_dn = r.noise_dn.given() ? noise : -1;
    spec.latency_us = r.latency_ms.given() ? static_cast<std::int64_t>(std::llround(latency_ms * 1000)) : -1;
    spec.blur = r.blur_fraction >= 0 ? (blur < r.blur_fraction ? 1 : 0) : -1;
    spec.slip_sigma = r.slip_sigma.given() ? slip : -1;
}

void describe_conditions(const ConditionRanges& r, const Config& cfg, char* buf, std::size_t size) {
    char g[48], n[48], l[48], b[48], sl[48];
    const auto range = [](char* out, std::size_t k, const ConditionRange& x, double dflt, const char* unit, double scale) {
        if (!x.given())
            std::snprintf(out, k, "%g%s (config)", dflt * scale, unit);
        else if (x.lo == x.hi)
            std::snprintf(out, k, "%g%s", x.lo, unit);
        else
            std::snprintf(out, k, "%g:%g%s", x.lo, x.hi, unit);
    };
    range(g, sizeof g, r.gain, cfg.sim.camera.gain, "", 1);
    range(n, sizeof n, r.noise_dn, cfg.sim.camera.read_noise_dn, " DN", 1);
    range(l, sizeof l, r.latency_ms, static_cast<double>(cfg.sim.camera.latency_us), " ms", 1e-3);
    range(sl, sizeof sl, r.slip_sigma, cfg.sim.world.robot.slip_sigma, "", 1);
    if (r.blur_fraction < 0)
        std::snprintf(b, sizeof b, "%s (config)", cfg.sim.camera.motion_blur ? "on" : "off");
    else
        std::snprintf(b, sizeof b, "on in %g%% of trials", 100 * r.blur_fraction);
    std::snprintf(buf, size, "conditions per trial: gain %s, read noise %s, latency %s, motion blur %s, wheel slip %s", g,
                  n, l, b, sl);
}

}  // namespace fw
