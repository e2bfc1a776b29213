// Integer HUV conversion: the portable reference, and the dispatch to the vector kernels
// (AVX-512 / AVX2 in simd_x86.cpp, NEON in simd_neon.cpp).
#include "vision/huv.hpp"

#include "vision/simd_neon.hpp"
#include "vision/simd_x86.hpp"

#include <cstdint>

namespace vision {

namespace {

// m[d] = ceil(2^30 / 6d): floor(a * m / 2^30) = floor(a / 6d) exactly for every numerator
// a = 256 n + 3d < 2^19 here, because a * 6d < 2^30 bounds the error below one step.
struct HueRecip {
    std::uint64_t m[256];
    HueRecip() {
        m[0] = 0;  // grey: n = 0 and d = 0 give a = 0, hence H = 0 without a branch
        for (std::uint64_t d = 1; d < 256; ++d) m[d] = ((std::uint64_t{1} << 30) + 6 * d - 1) / (6 * d);
    }
};
const HueRecip kRecip;

// Written with selects rather than branches: on noisy pixels the hue sector is unpredictable.
inline Huv8 convert(int r, int g, int b) {
    Huv8 o;
    // Arithmetic shift of a value in [-32640, 32640] + 128: floor((x + 128) / 256) = round.
    // Only pure blue (U) / pure red (V) reach 256: clamp that one level.
    const int u = 128 + ((-43 * r - 85 * g + 128 * b + 128) >> 8);
    const int v = 128 + ((128 * r - 107 * g - 21 * b + 128) >> 8);
    o.u = static_cast<std::uint8_t>(u > 255 ? 255 : u);
    o.v = static_cast<std::uint8_t>(v > 255 ? 255 : v);
    const int mgb = g > b ? g : b;
    const int mx = r > mgb ? r : mgb;
    const int ngb = g < b ? g : b;
    const int mn = r < ngb ? r : ngb;
    const int d = mx - mn;
    // Position on the hue circle in units of d: sector start (0, 2, 4) * d + offset.
    const int num_r = g - b + (g < b ? 6 * d : 0);
    const int num_g = 2 * d + b - r;
    const int num_b = 4 * d + r - g;
    const int num = mx == r ? num_r : (mx == g ? num_g : num_b);
    // round(256 num / 6d), halves up, as an exact multiply-shift division (the vector paths get
    // the same result from a float division, see docs/vision.md).
    const std::uint64_t a = static_cast<std::uint64_t>(256 * num + 3 * d);
    const unsigned h = static_cast<unsigned>((a * kRecip.m[d]) >> 30);
    o.h = static_cast<std::uint8_t>(h & 255u);  // 256 (just below 360 degrees) wraps to 0
    return o;
}

}  // namespace

Huv8 rgb_to_huv(Rgb8 p) { return convert(p.r, p.g, p.b); }

bool rgb_to_huv(View<const Rgb8> src, View<Huv8> dst, Isa isa, Isa* used) {
    if (src.width != dst.width || src.height != dst.height) return false;
    int done = 0;
    if (isa == Isa::avx512 && isa_available(Isa::avx512)) {
        // AVX-512 takes blocks of 32, AVX2 the next block of 16, the portable code the rest.
        done = simd::huv_avx512(src, dst);
        const View<const Rgb8> s2{src.data + done, src.width - done, src.height, src.stride};
        const View<Huv8> d2{dst.data + done, dst.width - done, dst.height, dst.stride};
        if (done < src.width) done += simd::huv_avx2(s2, d2);
    } else if (isa == Isa::avx2 && isa_available(Isa::avx2)) {
        done = simd::huv_avx2(src, dst);
    } else if (isa == Isa::neon && isa_available(Isa::neon)) {
        done = simd::huv_neon(src, dst);
    }
    if (used) *used = done > 0 ? isa : Isa::portable;
    rgb_to_huv_portable(src, dst, done);
    return true;
}

bool rgb_to_huv(View<const Rgb8> src, View<Huv8> dst) { return rgb_to_huv(src, dst, best_isa()); }

void rgb_to_huv_portable(View<const Rgb8> src, View<Huv8> dst, int from_x) {
    for (int y = 0; y < src.height; ++y) {
        const Rgb8* s = src.row(y);
        Huv8* o = dst.row(y);
        for (int x = from_x; x < src.width; ++x) o[x] = convert(s[x].r, s[x].g, s[x].b);
    }
}

}  // namespace vision
