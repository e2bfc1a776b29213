// AVX2 versions of the 2x2 resize and the HUV conversion, chosen at run time on x86-64 CPUs
// that have AVX2; bit-identical to the portable code (tested). Other targets: not compiled.
#pragma once
#include <cstdint>

#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision {
namespace simd {

// false: every vision stage uses its portable code (benchmarks of the portable path, tests).
void set_enabled(bool on);
bool have_avx2();
// Process the first (dst.width / 16) * 16 columns of every row; return how many columns were done
// (the caller finishes the rest). 0 when AVX2 is not available.
int resize2_avx2(View<const Rgb8> src, View<Rgb8> dst);
int huv_avx2(View<const Rgb8> src, View<Huv8> dst);

// Bruce's lookup (six 256-entry tables, then ANDs) 16 pixels at a time with AVX-512 VBMI byte
// permutes as the table lookup. lut is [6][256] in channel order R G B H U V. Same return
// convention; 0 when the CPU lacks AVX-512 VBMI.
bool have_avx512vbmi();
// HUV 32 pixels a step (same arithmetic as huv_avx2 on twice the lanes).
int huv_avx512(View<const Rgb8> src, View<Huv8> dst);
// 2x2 resize with byte permutes straight from the interleaved rows, 10 output pixels a step.
int resize2_avx512(View<const Rgb8> src, View<Rgb8> dst);
int bruce_avx512(const std::uint8_t (*lut)[256], View<const Rgb8> rgb, View<const Huv8> huv,
                 View<std::uint8_t> out);

}  // namespace simd
}  // namespace vision
