// AVX2 versions of the 2x2 resize and the HUV conversion, chosen at run time on x86-64 CPUs
// that have AVX2; bit-identical to the portable code (tested). Other targets: not compiled.
#pragma once
#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision {
namespace simd {

bool have_avx2();
// Process the first (dst.width / 16) * 16 columns of every row; return how many columns were done
// (the caller finishes the rest). 0 when AVX2 is not available.
int resize2_avx2(View<const Rgb8> src, View<Rgb8> dst);
int huv_avx2(View<const Rgb8> src, View<Huv8> dst);

}  // namespace simd
}  // namespace vision
