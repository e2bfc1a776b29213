// NEON kernels of the 2x2 resize and the HUV conversion (arm64, and armhf built with NEON) and of
// Bruce's lookup (arm64: TBL over 64-byte table quarters), chosen at build time; bit-identical to
// the portable code (tested, under qemu-user in `make vision-cross-test`). Other builds get stubs
// that return 0.
#pragma once
#include <cstdint>

#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision {
namespace simd {

// This build has the NEON kernels (resize and HUV; bruce_neon only where have_neon_tbl()).
bool have_neon();
bool have_neon_tbl();
// Same convention as the x86 kernels: the first (width / 16) * 16 columns of every row, the
// count returned, the caller finishes the rest.
int resize2_neon(View<const Rgb8> src, View<Rgb8> dst);
int huv_neon(View<const Rgb8> src, View<Huv8> dst);
int bruce_neon(const std::uint8_t (*lut)[256], View<const Rgb8> rgb, View<const Huv8> huv,
               View<std::uint8_t> out);

}  // namespace simd
}  // namespace vision
