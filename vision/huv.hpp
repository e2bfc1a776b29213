// RGB -> HUV (hue + BT.601 chroma) in integer arithmetic; the formula is in docs/vision.md.
#pragma once
#include "vision/classifier.hpp"
#include "vision/image.hpp"
#include "vision/simd.hpp"

namespace vision {

// H: hue on 0..255 for 0..360 degrees (red 0, yellow 43, green 85, cyan 128, blue 171,
//    magenta 213), rounded, 256 wraps to 0; grey pixels (max == min) get H = 0.
// U = 128 + round((-43 R - 85 G + 128 B) / 256), V = 128 + round((128 R - 107 G - 21 B) / 256)
//    (BT.601 Cb/Cr coefficients scaled by 256; each row sums to 0, so grey maps to 128).
Huv8 rgb_to_huv(Rgb8 p);

// Whole image; sizes of src and dst must agree (false otherwise, dst untouched). Runs the
// vector path `isa` when this build and CPU have it (AVX-512 rows finish their last 16-pixel
// block with AVX2), else the portable code (identical results); *used says which ran.
bool rgb_to_huv(View<const Rgb8> src, View<Huv8> dst, Isa isa, Isa* used = nullptr);
// The same on best_isa().
bool rgb_to_huv(View<const Rgb8> src, View<Huv8> dst);

// The portable code alone, for columns from_x.. of every row (tests compare the vector paths with it).
void rgb_to_huv_portable(View<const Rgb8> src, View<Huv8> dst, int from_x = 0);

}  // namespace vision
