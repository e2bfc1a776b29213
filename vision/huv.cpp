// Integer HUV conversion. The hue division is replaced by a table of reciprocals of 6*delta so
// that the per-pixel cost is a multiply and a shift.
#include "vision/huv.hpp"

#include <cstdint>

namespace vision {

namespace {

// recip[d] = round(2^24 * 256 / (6 d)), d = max - min in 1..255.
struct HueRecip {
    std::uint32_t r[256];
    HueRecip() {
        r[0] = 0;
        for (std::uint32_t d = 1; d < 256; ++d) {
            const std::uint64_t num = (std::uint64_t{256} << 24);
            r[d] = static_cast<std::uint32_t>((num + 3 * d) / (6 * d));
        }
    }
};
const HueRecip kRecip;

inline Huv8 convert(int r, int g, int b) {
    Huv8 o;
    // Arithmetic shift of a value in [-32640, 32640] + 128: floor((x + 128) / 256) = round.
    // Only pure blue (U) / pure red (V) reach 256: clamp that one level.
    const int u = 128 + ((-43 * r - 85 * g + 128 * b + 128) >> 8);
    const int v = 128 + ((128 * r - 107 * g - 21 * b + 128) >> 8);
    o.u = static_cast<std::uint8_t>(u > 255 ? 255 : u);
    o.v = static_cast<std::uint8_t>(v > 255 ? 255 : v);
    int mx = r > g ? r : g;
    mx = mx > b ? mx : b;
    int mn = r < g ? r : g;
    mn = mn < b ? mn : b;
    const int d = mx - mn;
    if (d == 0) {
        o.h = 0;
        return o;
    }
    // Position on the hue circle in units of delta: sector start (0, 2, 4) * delta + offset.
    int num;
    if (mx == r) {
        num = g - b;  // -d..d around red
        if (num < 0) num += 6 * d;
    } else if (mx == g) {
        num = 2 * d + (b - r);
    } else {
        num = 4 * d + (r - g);
    }
    const std::uint64_t h = (static_cast<std::uint64_t>(num) * kRecip.r[d] + (1u << 23)) >> 24;
    o.h = static_cast<std::uint8_t>(h & 255u);
    return o;
}

}  // namespace

Huv8 rgb_to_huv(Rgb8 p) { return convert(p.r, p.g, p.b); }

bool rgb_to_huv(View<const Rgb8> src, View<Huv8> dst) {
    if (src.width != dst.width || src.height != dst.height) return false;
    for (int y = 0; y < src.height; ++y) {
        const Rgb8* s = src.row(y);
        Huv8* o = dst.row(y);
        for (int x = 0; x < src.width; ++x) o[x] = convert(s[x].r, s[x].g, s[x].b);
    }
    return true;
}

}  // namespace vision
