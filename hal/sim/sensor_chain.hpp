// The simulated camera's sensor chain in integers, shared by its parts (not for other rooms):
// the fixed-point scales and BT.601 weights, the counter-based noise tables, the level and
// material table indices of four pixels, and the SSSE3 byte packer that the AVX-512 rows fall
// back on. sim_camera.cpp builds the tables from them, sim_sensor.cpp runs the SSE2 rows,
// sim_sensor_portable.cpp the plain C++ ones, sim_sensor_avx512.cpp the AVX-512 ones.
#pragma once
#include <cstdint>
#include <cstring>

#include "hal/sim/render.hpp"

namespace hal::sim::sensor {

// Sensor noise is counter-based: pixel i of channel c in frame k reads entry o_j(k) + c P + i of
// two fixed tables of Gaussian samples (P = pixels per frame, o_j from a hash of the seed and
// k), and sums the two. So a frame is a pure function of (seed, frame, pixel), the samples load
// eight at a time, and no pixel waits on another. Within a frame no entry is used twice (the
// windows are 3 P long); two frames share an entry only at one spatial shift and one table at
// a time, so consecutive frames' noise is unrelated at every pixel.
constexpr int kNoiseOffsets = 1 << 16;
constexpr int kNoiseLen = kNoiseOffsets + 3 * kCapturePixels;
constexpr double kNoiseUnit = 3000.0;  // table units per standard deviation
struct NoiseTables {
    std::int16_t t[2][kNoiseLen];
    double var_sum;  // variance of t[0][i] + t[1][j], table units^2
    NoiseTables();
};
// Built once (~0.5 MB, ~5 ms), shared by every camera.
const NoiseTables& noise_tables();

// The sensor chain in integers. A level table entry holds DN x 2^7 and the noise std; one
// 16-bit multiply-add per pixel (SSE2 pmaddwd) gives DN x 2^20 + std x noise sample. The chain
// then runs in int16 lanes at DN x 2^6 (kQ), clamped to -128..384 DN so that luma, chroma and
// the chroma sums of the 4:2:2 stage never overflow 16 bits.
constexpr int kLutDnBits = 7, kMaddBits = 20, kQ = 6;
constexpr int kMatLevels = 4096;
constexpr int kQLo = -(128 << kQ), kQHi = (384 << kQ) - 1;
constexpr int kYBias = 128 << kQ;  // makes the channels unsigned for the luma multiplies
// BT.601 weights and inverse, as 16-bit fractions (luma weights sum to 65536).
constexpr int kYr = 19595, kYg = 38470, kYb = 7471;
constexpr int kCb = 9241, kCr = 11682;          // 0.282, 0.3565 x 2^15 (per pixel of a pair)
constexpr int kRcr = 26411;                      // 1.403 = 1 + 26411 / 2^16
constexpr int kGcb = 22544, kGcr = 18743;        // 0.344; 0.714 = 1 - 18743 / 2^16
constexpr int kBcb = 14877;                      // 1.773 = 2 - 14877 / 2^16
static_assert(kYr + kYg + kYb == 65536, "luma weights sum to one");

// Linear levels of four grid pixels -> table indices (clamped both ways: a lens posed outside
// the field sees nonsense, never out of the table).
inline vec::i4 level_index(const float* rad, vec::f4 gv) {
    const vec::f4 lin = vec::vmin(vec::vmax(vec::load(rad) * gv, vec::f4{} + 0.0f), vec::f4{} + 4095.0f);
    return __builtin_convertvector(lin + 0.5f, vec::i4);
}

// Light of four grid pixels times gain x vignetting / table step, and their materials ->
// material table rows.
inline vec::i4 mat_index(const float* e, const std::int32_t* m, vec::f4 gf) {
    const vec::f4 x = vec::vmin(vec::vmax(vec::load(e) * gf, vec::f4{} + 0.0f),
                                vec::f4{} + static_cast<float>(kMatLevels - 1));
    vec::i4 k;
    std::memcpy(&k, m, sizeof k);
    return __builtin_convertvector(x, vec::i4) + k * kMatLevels;
}

#if defined(__SSE2__)
// Planar channel bytes of n pixels (n a multiple of 16) -> n packed 3-byte pixels at dst, with
// SSSE3 byte shuffles; call only where the CPU has SSSE3.
__attribute__((target("ssse3"))) void pack_rgb_ssse3(const std::uint8_t* r, const std::uint8_t* g,
                                                    const std::uint8_t* b, int n, std::uint8_t* dst);
#endif

}  // namespace hal::sim::sensor
