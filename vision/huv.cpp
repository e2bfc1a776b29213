// Integer HUV conversion: the portable reference, its block form for the auto-vectoriser, and
// the dispatch to the vector kernels (AVX-512 / AVX2 in simd_x86.cpp, NEON in simd_neon.cpp).
#include "vision/huv.hpp"

#include "vision/autovec.hpp"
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

using autovec::kBlock;
using i16 = std::int16_t;

// kBlock pixels at a time, the same bytes as convert() (tested on every colour): split into
// planes, computed in 16-bit lanes where the values fit and the hue by a float division
// (exact, see docs/vision.md), interleaved again. What the vectoriser turns into vector code on
// x86-64 (SSE2) and arm64: the plane loops stay scalar on SSE2, which has no 3-way byte shuffle.
inline void convert_block(const std::uint8_t* __restrict s, std::uint8_t* __restrict o) {
    std::uint8_t r[kBlock], g[kBlock], b[kBlock];
    for (int i = 0; i < kBlock; ++i) {
        r[i] = s[3 * i];
        g[i] = s[3 * i + 1];
        b[i] = s[3 * i + 2];
    }
    std::uint8_t h[kBlock], u[kBlock], v[kBlock];
    for (int i = 0; i < kBlock; ++i) {
        const i16 R = r[i], G = g[i], B = b[i];
        // floor(x / 256) = floor(floor(x / 2) / 128) keeps every term within 16 bits: the
        // products sum to [-32640, 0] and the halves plus 64 B (or 64 R) + 64 to [-16256, 16384].
        const i16 tu = static_cast<i16>(-43 * R - 85 * G);
        const i16 tv = static_cast<i16>(-107 * G - 21 * B);
        const i16 uu = static_cast<i16>(128 + ((static_cast<i16>(tu >> 1) + 64 * B + 64) >> 7));
        const i16 vv = static_cast<i16>(128 + ((static_cast<i16>(tv >> 1) + 64 * R + 64) >> 7));
        u[i] = static_cast<std::uint8_t>(uu > 255 ? 255 : uu);
        v[i] = static_cast<std::uint8_t>(vv > 255 ? 255 : vv);
        const i16 mgb = G > B ? G : B;
        const i16 mx = R > mgb ? R : mgb;
        const i16 ngb = G < B ? G : B;
        const i16 mn = R < ngb ? R : ngb;
        const i16 d = static_cast<i16>(mx - mn);
        const i16 num_r = static_cast<i16>(G - B + (G < B ? 6 * d : 0));
        const i16 num_g = static_cast<i16>(2 * d + B - R);
        const i16 num_b = static_cast<i16>(4 * d + R - G);
        const i16 num = mx == R ? num_r : (mx == G ? num_g : num_b);
        // Grey (d = 0) has num = 0: 0 / 1 = 0, no branch.
        const float a = static_cast<float>(256 * static_cast<int>(num) + 3 * d);
        const float den = static_cast<float>(6 * d + (d == 0 ? 1 : 0));
        h[i] = static_cast<std::uint8_t>(static_cast<int>(a / den) & 255);
    }
    for (int i = 0; i < kBlock; ++i) {
        o[3 * i] = h[i];
        o[3 * i + 1] = u[i];
        o[3 * i + 2] = v[i];
    }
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
    if (from_x >= src.width) return;  // a vector path did every column
    for (int y = 0; y < src.height; ++y) {
        const Rgb8* s = src.row(y);
        Huv8* o = dst.row(y);
        int x = from_x;
        // Targets without IEEE float vectors (armhf) run the integer pixel form: faster there.
        if constexpr (autovec::kIntFloat)
            for (; x + kBlock <= src.width; x += kBlock) convert_block(autovec::bytes(s + x), autovec::bytes(o + x));
        for (; x < src.width; ++x) o[x] = convert(s[x].r, s[x].g, s[x].b);
    }
}

}  // namespace vision
