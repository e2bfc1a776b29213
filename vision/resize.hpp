// Integer box down-sampling of RGB images (160x120 capture -> 80x60 work image, any factor).
#pragma once
#include "vision/image.hpp"

namespace vision {

// dst(x, y) = rounded mean of the factor x factor block at (x*factor, y*factor) of src, per
// channel. dst must be exactly (src.width / factor) x (src.height / factor); leftover source
// columns/rows (when the size is not a multiple) are ignored. Returns false (dst untouched) on a
// size mismatch or factor < 1. factor 1 copies.
bool resize_box(View<const Rgb8> src, int factor, View<Rgb8> dst);

}  // namespace vision
