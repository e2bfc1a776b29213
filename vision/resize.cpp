// Box down-sampling: a fast path for the 2x2 case the firmware runs (vector kernels in
// simd_x86.cpp / simd_neon.cpp, the portable loops here, written for the auto-vectoriser), a
// general loop otherwise.
#include "vision/resize.hpp"

#include "vision/autovec.hpp"
#include "vision/simd_neon.hpp"
#include "vision/simd_x86.hpp"

#include <cstdint>

namespace vision {

namespace {

using autovec::kBlock;

// One output pixel, the reference form (and the tail of every row).
inline void resize2_pixel(const Rgb8* p, const Rgb8* q, Rgb8& o) {
    // +2 rounds half up: the same as OpenCV's INTER_AREA on exact halves.
    o.r = static_cast<std::uint8_t>((p[0].r + p[1].r + q[0].r + q[1].r + 2) >> 2);
    o.g = static_cast<std::uint8_t>((p[0].g + p[1].g + q[0].g + q[1].g + 2) >> 2);
    o.b = static_cast<std::uint8_t>((p[0].b + p[1].b + q[0].b + q[1].b + 2) >> 2);
}

// kBlock output pixels from 2 kBlock pixels of two rows (a, b), split into planes first: the
// split and the final interleave are LD3 / ST3 where the target has them (arm64, NEON).
inline void resize2_block_planes(const std::uint8_t* __restrict a, const std::uint8_t* __restrict b,
                                 std::uint8_t* __restrict o) {
    std::uint16_t r[2 * kBlock], g[2 * kBlock], bl[2 * kBlock];
    for (int k = 0; k < 2 * kBlock; ++k) {
        r[k] = static_cast<std::uint16_t>(a[3 * k] + b[3 * k]);
        g[k] = static_cast<std::uint16_t>(a[3 * k + 1] + b[3 * k + 1]);
        bl[k] = static_cast<std::uint16_t>(a[3 * k + 2] + b[3 * k + 2]);
    }
    for (int i = 0; i < kBlock; ++i) {
        o[3 * i] = static_cast<std::uint8_t>((r[2 * i] + r[2 * i + 1] + 2) >> 2);
        o[3 * i + 1] = static_cast<std::uint8_t>((g[2 * i] + g[2 * i + 1] + 2) >> 2);
        o[3 * i + 2] = static_cast<std::uint8_t>((bl[2 * i] + bl[2 * i + 1] + 2) >> 2);
    }
}

// The same with the pixels left interleaved (SSE2 has no byte shuffle for a 3-way split): the
// two rows' byte sums in one unit-stride loop, then each output byte from its two neighbours.
inline void resize2_block_interleaved(const std::uint8_t* __restrict a, const std::uint8_t* __restrict b,
                                      std::uint8_t* __restrict o) {
    std::uint16_t s[6 * kBlock];
    for (int k = 0; k < 6 * kBlock; ++k) s[k] = static_cast<std::uint16_t>(a[k] + b[k]);
    for (int i = 0; i < kBlock; ++i) {
        o[3 * i] = static_cast<std::uint8_t>((s[6 * i] + s[6 * i + 3] + 2) >> 2);
        o[3 * i + 1] = static_cast<std::uint8_t>((s[6 * i + 1] + s[6 * i + 4] + 2) >> 2);
        o[3 * i + 2] = static_cast<std::uint8_t>((s[6 * i + 2] + s[6 * i + 5] + 2) >> 2);
    }
}

}  // namespace

// Blocks of kBlock pixels where the target's vectoriser handles them (autovec.hpp), one pixel at
// a time otherwise (a scalar target runs the pixel form fastest) and for each row's tail.
void resize2_portable(View<const Rgb8> src, View<Rgb8> dst, int from_x) {
    if (from_x >= dst.width) return;  // a vector path did every column
    for (int y = 0; y < dst.height; ++y) {
        const Rgb8* a = src.row(2 * y);
        const Rgb8* b = src.row(2 * y + 1);
        Rgb8* o = dst.row(y);
        int x = from_x;
        if constexpr (autovec::kLanes3 || autovec::kIntFloat) {
            for (; x + kBlock <= dst.width; x += kBlock) {
                if constexpr (autovec::kLanes3)
                    resize2_block_planes(autovec::bytes(a + 2 * x), autovec::bytes(b + 2 * x), autovec::bytes(o + x));
                else
                    resize2_block_interleaved(autovec::bytes(a + 2 * x), autovec::bytes(b + 2 * x), autovec::bytes(o + x));
            }
        }
        for (; x < dst.width; ++x) resize2_pixel(a + 2 * x, b + 2 * x, o[x]);
    }
}

namespace {

void resize_n(View<const Rgb8> src, int f, View<Rgb8> dst) {
    const int n = f * f;
    for (int y = 0; y < dst.height; ++y) {
        Rgb8* o = dst.row(y);
        for (int x = 0; x < dst.width; ++x) {
            int sr = 0, sg = 0, sb = 0;
            for (int dy = 0; dy < f; ++dy) {
                const Rgb8* p = src.row(y * f + dy) + x * f;
                for (int dx = 0; dx < f; ++dx) {
                    sr += p[dx].r;
                    sg += p[dx].g;
                    sb += p[dx].b;
                }
            }
            o[x].r = static_cast<std::uint8_t>((sr + n / 2) / n);
            o[x].g = static_cast<std::uint8_t>((sg + n / 2) / n);
            o[x].b = static_cast<std::uint8_t>((sb + n / 2) / n);
        }
    }
}

}  // namespace

bool resize_box(View<const Rgb8> src, int factor, View<Rgb8> dst, Isa isa, Isa* used) {
    if (factor < 1 || dst.width != src.width / factor || dst.height != src.height / factor)
        return false;
    Isa ran = Isa::portable;
    if (factor == 2) {
        int done = 0;
        if (isa == Isa::avx512 && isa_available(Isa::avx512)) done = simd::resize2_avx512(src, dst);
        if (isa == Isa::avx2 && isa_available(Isa::avx2)) done = simd::resize2_avx2(src, dst);
        if (isa == Isa::neon && isa_available(Isa::neon)) done = simd::resize2_neon(src, dst);
        if (done > 0) ran = isa;
        resize2_portable(src, dst, done);
    } else {
        resize_n(src, factor, dst);
    }
    if (used) *used = ran;
    return true;
}

bool resize_box(View<const Rgb8> src, int factor, View<Rgb8> dst) {
    return resize_box(src, factor, dst, best_isa());
}

}  // namespace vision
