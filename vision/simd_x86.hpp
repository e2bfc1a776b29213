// x86-64 vector kernels of the 2x2 resize, the HUV conversion and Bruce's lookup: AVX2 (16
// pixels a step) and AVX-512 BW + VBMI (32 / 64 pixels, byte permutes), each compiled for its
// target alone and called only when the CPU has it (run-time check); bit-identical to the
// portable code (tested). Other architectures get stubs that do nothing and return 0.
#pragma once
#include <cstdint>

#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision {
namespace simd {

bool have_avx2();
// Process the first (dst.width / 16) * 16 columns of every row; return how many columns were done
// (the caller finishes the rest). 0 when AVX2 is not available.
int resize2_avx2(View<const Rgb8> src, View<Rgb8> dst);
int huv_avx2(View<const Rgb8> src, View<Huv8> dst);

bool have_avx512vbmi();
// HUV 32 pixels a step (same arithmetic as huv_avx2 on twice the lanes).
int huv_avx512(View<const Rgb8> src, View<Huv8> dst);
// 2x2 resize with byte permutes straight from the interleaved rows, 10 output pixels a step.
int resize2_avx512(View<const Rgb8> src, View<Rgb8> dst);
// Bruce's lookup (six 256-entry tables, then ANDs) 64 pixels a step, then 16, with byte permutes
// as the table lookup. lut is [6][256] in channel order R G B H U V. Same return convention;
// 0 when the CPU lacks AVX-512 VBMI.
int bruce_avx512(const std::uint8_t (*lut)[256], View<const Rgb8> rgb, View<const Huv8> huv,
                 View<std::uint8_t> out);

}  // namespace simd
}  // namespace vision
