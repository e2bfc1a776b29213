// What GCC's (and Clang's) auto-vectoriser can do on the target a file is compiled for, so the
// portable loops of resize.cpp and huv.cpp take the shape it vectorises there (docs/vision.md,
// "The portable path"). Internal to vision/: these are properties of the compiler's target, not
// of the CPU the program later runs on (x86-64 always has SSE2, arm64 always Advanced SIMD).
#pragma once
#include <cstdint>

#include "vision/classifier.hpp"
#include "vision/image.hpp"

namespace vision::autovec {

static_assert(sizeof(Rgb8) == 3 && sizeof(Huv8) == 3, "pixels are read as 3-byte groups");

// Pixels a block of the portable loops handles: a fixed trip count, so the vectoriser's cheap
// cost model (GCC's default at -O2) needs no epilogue and no run-time checks.
inline constexpr int kBlock = 16;

// 16-byte integer vectors and IEEE float vectors (so a float division vectorises exactly):
// x86-64 (SSE2) and arm64. armv7's NEON floats are not IEEE, and armhf's baseline has no NEON.
#if defined(__SSE2__) || defined(__aarch64__)
inline constexpr bool kIntFloat = true;
#else
inline constexpr bool kIntFloat = false;
#endif

// Integer vectors with interleaved 3-element loads and stores (LD3 / ST3), so an RGB row can be
// split into planes inside the vector code: arm64 and armhf with NEON. SSE2 has no byte shuffle,
// so there a 3-channel split stays scalar and the loops keep the pixels interleaved.
#if defined(__aarch64__) || defined(__ARM_NEON)
inline constexpr bool kLanes3 = true;
#else
inline constexpr bool kLanes3 = false;
#endif

inline const std::uint8_t* bytes(const Rgb8* p) { return reinterpret_cast<const std::uint8_t*>(p); }
inline std::uint8_t* bytes(Rgb8* p) { return reinterpret_cast<std::uint8_t*>(p); }
inline std::uint8_t* bytes(Huv8* p) { return reinterpret_cast<std::uint8_t*>(p); }

}  // namespace vision::autovec
