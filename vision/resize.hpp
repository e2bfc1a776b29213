// Integer box down-sampling of RGB images (160x120 capture -> 80x60 work image, any factor).
#pragma once
#include "vision/image.hpp"
#include "vision/simd.hpp"

namespace vision {

// dst(x, y) = rounded mean of the factor x factor block at (x*factor, y*factor) of src, per
// channel. dst must be exactly (src.width / factor) x (src.height / factor); leftover source
// columns/rows (when the size is not a multiple) are ignored. Returns false (dst untouched) on a
// size mismatch or factor < 1. factor 1 copies.
// Factor 2 runs the vector path `isa` when this build and CPU have it, else the portable code
// (identical results); *used (if given) says which ran. Other factors are portable code.
bool resize_box(View<const Rgb8> src, int factor, View<Rgb8> dst, Isa isa, Isa* used = nullptr);
// The same on best_isa().
bool resize_box(View<const Rgb8> src, int factor, View<Rgb8> dst);

// The portable 2x2 code alone, for output columns from_x.. (tests compare the vector paths with it).
void resize2_portable(View<const Rgb8> src, View<Rgb8> dst, int from_x = 0);

}  // namespace vision
