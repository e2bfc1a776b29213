// Box down-sampling: a fast path for the 2x2 case the firmware runs (vector kernels in
// simd_x86.cpp / simd_neon.cpp, the portable loop here), a general loop otherwise.
#include "vision/resize.hpp"

#include "vision/simd_neon.hpp"
#include "vision/simd_x86.hpp"

#include <cstdint>

namespace vision {

void resize2_portable(View<const Rgb8> src, View<Rgb8> dst, int from_x) {
    for (int y = 0; y < dst.height; ++y) {
        const Rgb8* a = src.row(2 * y);
        const Rgb8* b = src.row(2 * y + 1);
        Rgb8* o = dst.row(y);
        for (int x = from_x; x < dst.width; ++x) {
            const Rgb8* p = a + 2 * x;
            const Rgb8* q = b + 2 * x;
            // +2 rounds half up: the same as OpenCV's INTER_AREA on exact halves.
            o[x].r = static_cast<std::uint8_t>((p[0].r + p[1].r + q[0].r + q[1].r + 2) >> 2);
            o[x].g = static_cast<std::uint8_t>((p[0].g + p[1].g + q[0].g + q[1].g + 2) >> 2);
            o[x].b = static_cast<std::uint8_t>((p[0].b + p[1].b + q[0].b + q[1].b + 2) >> 2);
        }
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
