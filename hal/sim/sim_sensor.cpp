// The simulated camera's sensor chain, row by row: gain x vignetting, the level table (gamma and
// the noise std), counter-based noise, 4:2:2 chroma and packing, in SSE2 (SSSE3 packing where
// the CPU has it); sim_sensor_portable.cpp: the same integers in plain C++, sim_sensor_avx512.cpp:
// in AVX-512 rows.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "hal/sim/rng.hpp"
#include "hal/sim/sensor_chain.hpp"
#include "hal/sim/sim_camera.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <tmmintrin.h>  // pshufb, used only behind a run-time SSSE3 check
#endif

namespace hal::sim {
namespace sensor {

NoiseTables::NoiseTables() {
    Rng g(0x5EED0015Eull);  // fixed: the camera seed picks the windows, not the samples
    var_sum = 0;
    for (auto& tab : t) {
        double ss = 0;
        for (std::int16_t& x : tab) {
            const double q = std::max(-16383.0, std::min(16383.0, std::round(kNoiseUnit * g.normal())));
            x = static_cast<std::int16_t>(q);
            ss += q * q;
        }
        var_sum += ss / kNoiseLen;
    }
}

const NoiseTables& noise_tables() {
    static const NoiseTables tables;  // built once (~0.5 MB, ~5 ms), shared by every camera
    return tables;
}

#if defined(__SSE2__)
// Planar channel bytes of n pixels (n a multiple of 16) -> n packed 3-byte pixels at dst, 16
// pixels (48 bytes) at a time with byte shuffles: 9 pshufb + 6 por + 3 stores, against ~50
// unpack, mask and shift operations of the SSE2 way. Bytes stay inside [dst, dst + 3n).
__attribute__((target("ssse3"))) void pack_rgb_ssse3(const std::uint8_t* r, const std::uint8_t* g,
                                                    const std::uint8_t* b, int n, std::uint8_t* dst) {
    // Output byte j of a 48-byte block is channel j % 3 of pixel j / 3; -128 (0x80) gives 0.
    alignas(16) static const auto masks = [] {
        struct M { std::int8_t m[3][3][16]; } t{};  // [output register][channel][byte]
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 16; ++i)
                for (int c = 0; c < 3; ++c) {
                    const int j = 16 * k + i;
                    t.m[k][c][i] = static_cast<std::int8_t>(j % 3 == c ? j / 3 : -128);
                }
        return t;
    }();
    auto mk = [&](int k, int c) {
        return _mm_loadu_si128(reinterpret_cast<const __m128i*>(masks.m[k][c]));
    };
    const __m128i m00 = mk(0, 0), m01 = mk(0, 1), m02 = mk(0, 2);
    const __m128i m10 = mk(1, 0), m11 = mk(1, 1), m12 = mk(1, 2);
    const __m128i m20 = mk(2, 0), m21 = mk(2, 1), m22 = mk(2, 2);
    for (int u = 0; u < n; u += 16) {
        const __m128i R = _mm_load_si128(reinterpret_cast<const __m128i*>(r + u));
        const __m128i G = _mm_load_si128(reinterpret_cast<const __m128i*>(g + u));
        const __m128i B = _mm_load_si128(reinterpret_cast<const __m128i*>(b + u));
        __m128i* d = reinterpret_cast<__m128i*>(dst + 3 * u);
        _mm_storeu_si128(d, _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(R, m00), _mm_shuffle_epi8(G, m01)),
                                         _mm_shuffle_epi8(B, m02)));
        _mm_storeu_si128(d + 1, _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(R, m10), _mm_shuffle_epi8(G, m11)),
                                             _mm_shuffle_epi8(B, m12)));
        _mm_storeu_si128(d + 2, _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(R, m20), _mm_shuffle_epi8(G, m21)),
                                             _mm_shuffle_epi8(B, m22)));
    }
}
#endif

}  // namespace sensor

using namespace sensor;
namespace {

using vec::f4;
using vec::i4;
static_assert(vision::kCaptureWidth % 16 == 0, "rows run 8 pixels at a time, at scale 1 and 2");

#if defined(__SSE2__)
// Pixels 0x00BBGGRR (n a multiple of 4) -> n packed 3-byte pixels at dst.
void write_rgb(const std::uint32_t* px, int n, std::uint8_t* dst) {
    // Four pixels -> 12 bytes in one register: pairs into 6-byte halves of 64-bit lanes, then
    // the upper half moved down 2 bytes. A 16-byte store writes 4 bytes the next one
    // overwrites; the row's last four go out as 8 + 4 bytes so nothing past the row is touched.
    const __m128i lo48 = _mm_set_epi32(0, 0, 0x0000FFFF, -1), hi48 = _mm_set_epi32(0x0000FFFF, -1, 0, 0);
    const __m128i m24 = _mm_set1_epi64x(0x0000000000FFFFFFll), m24h = _mm_set1_epi64x(0x0000FFFFFF000000ll);
    for (int u = 0; u < n; u += 4) {
        const __m128i x = _mm_load_si128(reinterpret_cast<const __m128i*>(px + u));
        const __m128i w = _mm_or_si128(_mm_and_si128(x, m24), _mm_and_si128(_mm_srli_epi64(x, 8), m24h));
        const __m128i q = _mm_or_si128(_mm_and_si128(w, lo48), _mm_srli_si128(_mm_and_si128(w, hi48), 2));
        std::uint8_t* d = dst + 3 * u;
        if (u + 4 < n) {
            _mm_storeu_si128(reinterpret_cast<__m128i*>(d), q);
        } else {
            _mm_storel_epi64(reinterpret_cast<__m128i*>(d), q);
            const std::uint32_t tail = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(q, 8)));
            std::memcpy(d + 8, &tail, 4);
        }
    }
}

// Checked once: every x86-64 built since ~2006 has SSSE3, but the SSE2 baseline does not promise it.
bool have_ssse3() {
    static const bool yes = __builtin_cpu_supports("ssse3");
    return yes;
}
#endif

}  // namespace

// Gain x vignetting, the level table (gamma and the noise std), noise, 4:2:2 chroma, packing;
// in int16 lanes from the table on (see kQ).
void SimCamera::sensor_row(const float* R, const float* G, const float* B, int v, const Exposure& x,
                           CameraFrame& out, MaterialRow fr) const {
#if !defined(__SSE2__)
    sensor_row_portable(R, G, B, v, x, out, fr);
#else
    if (portable_) {
        sensor_row_portable(R, G, B, v, x, out, fr);
        return;
    }
    if (avx512_sensor_ && renderer_.scale() == 1 && !pack_sse2_) {
        sensor_row_avx512(R, G, B, v, x, out, fr);
        return;
    }
    const int GW = renderer_.grid_width(), S = renderer_.scale();
    const int base = v * GW, P = GW * renderer_.grid_height();
    const bool yuyv = cfg_.yuyv_chroma;
    const float* const vig = vignette_.data() + base;
    const std::int32_t* const lut = level_lut_;
    const NoiseTables& nt = noise_tables();
    const std::int16_t* const n1 = nt.t[0] + x.noise_at[0] + base;
    const std::int16_t* const n2 = nt.t[1] + x.noise_at[1] + base;
    alignas(16) std::int16_t q[3][vision::kCaptureWidth];
    const __m128i A = _mm_set1_epi16(1 << (kMaddBits - kLutDnBits));
    const __m128i rnd = _mm_set1_epi32(1 << (kMaddBits - kQ - 1));
    const __m128i lo = _mm_set1_epi16(kQLo), hi = _mm_set1_epi16(kQHi);
    auto gather = [&](i4 idx) __attribute__((always_inline)) {
        // Indices two at a time (movq + a shift), as in mat4 below.
        __m128i ix;
        std::memcpy(&ix, &idx, sizeof ix);
        const std::uint64_t i01 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(ix));
        const std::uint64_t i23 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(ix, ix)));
        const __m128i a = _mm_unpacklo_epi32(_mm_cvtsi32_si128(lut[static_cast<std::uint32_t>(i01)]),
                                             _mm_cvtsi32_si128(lut[i01 >> 32]));
        const __m128i b = _mm_unpacklo_epi32(_mm_cvtsi32_si128(lut[static_cast<std::uint32_t>(i23)]),
                                             _mm_cvtsi32_si128(lut[i23 >> 32]));
        return _mm_unpacklo_epi64(a, b);
    };
    // With noise off the table's std is 0, so the samples read add nothing (no branch here).
    auto finish = [&](__m128i t0, __m128i t1, int c, int u) __attribute__((always_inline)) {
        const __m128i w = _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(n1 + c * P + u)),
                                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(n2 + c * P + u)));
        // DN x 2^20 + std x noise, then to DN x 2^kQ (rounded), clamped.
        __m128i d0 = _mm_madd_epi16(t0, _mm_unpacklo_epi16(A, w));
        __m128i d1 = _mm_madd_epi16(t1, _mm_unpackhi_epi16(A, w));
        d0 = _mm_srai_epi32(_mm_add_epi32(d0, rnd), kMaddBits - kQ);
        d1 = _mm_srai_epi32(_mm_add_epi32(d1, rnd), kMaddBits - kQ);
        const __m128i d = _mm_min_epi16(_mm_max_epi16(_mm_packs_epi32(d0, d1), lo), hi);
        _mm_store_si128(reinterpret_cast<__m128i*>(q[c] + u), d);
    };
    auto channel = [&](const float* rad, int c, int u, f4 gv0, f4 gv1) __attribute__((always_inline)) {
        finish(gather(level_index(rad + u, gv0)), gather(level_index(rad + u + 4, gv1)), c, u);
    };
    const std::int32_t* const flut = mat_lut_.data();
    // Four pixels off the ball: one 16-byte table row each (R, G, B words), transposed to channels.
    const char* const fbytes = reinterpret_cast<const char*>(flut);
    auto mat4 = [&](i4 idx, __m128i& r, __m128i& g, __m128i& b) __attribute__((always_inline)) {
        // Offsets two at a time out of the register (movq + a shift): a 16-byte store read
        // back as four words stalls on store forwarding.
        __m128i off;
        const i4 o4 = idx << 4;  // byte offsets of the 16-byte rows (non-negative)
        std::memcpy(&off, &o4, sizeof off);
        const std::uint64_t a01 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(off));
        const std::uint64_t a23 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(off, off)));
        const __m128i p0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(fbytes + static_cast<std::uint32_t>(a01)));
        const __m128i p1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(fbytes + (a01 >> 32)));
        const __m128i p2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(fbytes + static_cast<std::uint32_t>(a23)));
        const __m128i p3 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(fbytes + (a23 >> 32)));
        const __m128i a = _mm_unpacklo_epi32(p0, p1), c2 = _mm_unpacklo_epi32(p2, p3);
        r = _mm_unpacklo_epi64(a, c2);
        g = _mm_unpackhi_epi64(a, c2);
        b = _mm_unpacklo_epi64(_mm_unpackhi_epi32(p0, p1), _mm_unpackhi_epi32(p2, p3));
    };
    for (int u = 0; u < GW; u += 8) {
        if ((fr.groups >> (u / 8)) & 1) {
            __m128i r0, g0, b0, r1, g1, b1;
            mat4(mat_index(fr.e + u, fr.m + u, x.mat_gain * vec::load(vig + u)), r0, g0, b0);
            mat4(mat_index(fr.e + u + 4, fr.m + u + 4, x.mat_gain * vec::load(vig + u + 4)), r1, g1, b1);
            finish(r0, r1, 0, u);
            finish(g0, g1, 1, u);
            finish(b0, b1, 2, u);
            continue;
        }
        const f4 gv0 = x.gain * vec::load(vig + u), gv1 = x.gain * vec::load(vig + u + 4);
        channel(R, 0, u, gv0, gv1);
        channel(G, 1, u, gv0, gv1);
        channel(B, 2, u, gv0, gv1);
    }
    const __m128i half = _mm_set1_epi16(1 << (kQ - 1));
    auto dn8 = [&](__m128i a, __m128i b) __attribute__((always_inline)) {
        return _mm_packus_epi16(_mm_srai_epi16(_mm_adds_epi16(a, half), kQ),
                                _mm_srai_epi16(_mm_adds_epi16(b, half), kQ));
    };
    auto ld = [](const std::int16_t* p) { return _mm_load_si128(reinterpret_cast<const __m128i*>(p)); };
    alignas(16) std::uint32_t rgb[vision::kCaptureWidth];
    // Full-size rows on an SSSE3 machine: planar bytes, packed by byte shuffles straight into
    // the frame; otherwise 0x00BBGGRR words for write_rgb (and for the doubled pixels).
    const bool planar = S == 1 && !pack_sse2_ && have_ssse3();
    alignas(16) std::uint8_t p8[3][vision::kCaptureWidth];
    // 16 pixels' bytes per channel -> 0x00BBGGRR words.
    auto put16 = [&](int u, __m128i r8, __m128i g8, __m128i b8) __attribute__((always_inline)) {
        if (planar) {
            _mm_store_si128(reinterpret_cast<__m128i*>(p8[0] + u), r8);
            _mm_store_si128(reinterpret_cast<__m128i*>(p8[1] + u), g8);
            _mm_store_si128(reinterpret_cast<__m128i*>(p8[2] + u), b8);
            return;
        }
        const __m128i z = _mm_setzero_si128();
        const __m128i rg0 = _mm_unpacklo_epi8(r8, g8), rg1 = _mm_unpackhi_epi8(r8, g8);
        const __m128i b0 = _mm_unpacklo_epi8(b8, z), b1 = _mm_unpackhi_epi8(b8, z);
        __m128i* d = reinterpret_cast<__m128i*>(rgb + u);
        _mm_store_si128(d, _mm_unpacklo_epi16(rg0, b0));
        _mm_store_si128(d + 1, _mm_unpackhi_epi16(rg0, b0));
        _mm_store_si128(d + 2, _mm_unpacklo_epi16(rg1, b1));
        _mm_store_si128(d + 3, _mm_unpackhi_epi16(rg1, b1));
    };
    if (!yuyv) {
        for (int u = 0; u < GW; u += 16)
            put16(u, dn8(ld(q[0] + u), ld(q[0] + u + 8)), dn8(ld(q[1] + u), ld(q[1] + u + 8)),
                  dn8(ld(q[2] + u), ld(q[2] + u + 8)));
    } else {
        // YUYV 4:2:2: one Cb/Cr per pixel pair; the odd pixel interpolates toward the next
        // pair, as a grabber's upsampling does.
        alignas(16) std::int16_t y[vision::kCaptureWidth];
        alignas(16) std::int16_t cb[vision::kCaptureWidth / 2 + 8], cr[vision::kCaptureWidth / 2 + 8];
        const __m128i bias = _mm_set1_epi16(kYBias), one = _mm_set1_epi16(1);
        const __m128i kyr = _mm_set1_epi16(static_cast<short>(kYr)), kyg = _mm_set1_epi16(static_cast<short>(kYg));
        const __m128i kyb = _mm_set1_epi16(static_cast<short>(kYb));
        const __m128i kcb = _mm_set1_epi16(kCb), kcr = _mm_set1_epi16(kCr);
        const __m128i crnd = _mm_set1_epi32(1 << 14);
        auto luma = [&](__m128i r, __m128i g, __m128i b) __attribute__((always_inline)) {
            const __m128i s = _mm_add_epi16(_mm_add_epi16(_mm_mulhi_epu16(_mm_add_epi16(r, bias), kyr),
                                                          _mm_mulhi_epu16(_mm_add_epi16(g, bias), kyg)),
                                            _mm_mulhi_epu16(_mm_add_epi16(b, bias), kyb));
            return _mm_add_epi16(_mm_sub_epi16(s, bias), one);  // + 1: the three floors
        };
        auto pairs = [&](__m128i d, __m128i k) __attribute__((always_inline)) {
            return _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(d, k), crnd), 15);
        };
        for (int u = 0; u < GW; u += 16) {
            const __m128i r0 = ld(q[0] + u), r1 = ld(q[0] + u + 8);
            const __m128i b0 = ld(q[2] + u), b1 = ld(q[2] + u + 8);
            const __m128i y0 = luma(r0, ld(q[1] + u), b0), y1 = luma(r1, ld(q[1] + u + 8), b1);
            _mm_store_si128(reinterpret_cast<__m128i*>(y + u), y0);
            _mm_store_si128(reinterpret_cast<__m128i*>(y + u + 8), y1);
            _mm_store_si128(reinterpret_cast<__m128i*>(cb + u / 2),
                            _mm_packs_epi32(pairs(_mm_sub_epi16(b0, y0), kcb), pairs(_mm_sub_epi16(b1, y1), kcb)));
            _mm_store_si128(reinterpret_cast<__m128i*>(cr + u / 2),
                            _mm_packs_epi32(pairs(_mm_sub_epi16(r0, y0), kcr), pairs(_mm_sub_epi16(r1, y1), kcr)));
        }
        const int J = GW / 2;
        // The last pair has no successor and keeps its own chroma.
        cb[J] = cb[J - 1];
        cr[J] = cr[J - 1];
        for (int j = J + 1; j < J + 8; ++j) cb[j] = cr[j] = 0;  // read, never used
        const __m128i sign = _mm_set1_epi16(static_cast<short>(0x8000));
        auto avg = [&](__m128i a, __m128i b) __attribute__((always_inline)) {
            return _mm_xor_si128(_mm_avg_epu16(_mm_xor_si128(a, sign), _mm_xor_si128(b, sign)), sign);
        };
        const __m128i krcr = _mm_set1_epi16(kRcr), kgcb = _mm_set1_epi16(kGcb), kgcr = _mm_set1_epi16(kGcr);
        const __m128i kbcb = _mm_set1_epi16(kBcb);
        auto rgb8 = [&](__m128i yy, __m128i b, __m128i r, __m128i& ro, __m128i& go, __m128i& bo) __attribute__((always_inline)) {
            ro = _mm_adds_epi16(yy, _mm_adds_epi16(r, _mm_mulhi_epi16(r, krcr)));
            go = _mm_subs_epi16(_mm_subs_epi16(yy, _mm_mulhi_epi16(b, kgcb)), _mm_sub_epi16(r, _mm_mulhi_epi16(r, kgcr)));
            bo = _mm_adds_epi16(yy, _mm_subs_epi16(_mm_adds_epi16(b, b), _mm_mulhi_epi16(b, kbcb)));
        };
        for (int j = 0; j < J; j += 8) {
            const __m128i b = ld(cb + j), r = ld(cr + j);
            const __m128i bn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cb + j + 1));
            const __m128i rn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cr + j + 1));
            const __m128i bo = avg(b, bn), ro = avg(r, rn);
            __m128i r0, g0, b0, r1, g1, b1;
            rgb8(ld(y + 2 * j), _mm_unpacklo_epi16(b, bo), _mm_unpacklo_epi16(r, ro), r0, g0, b0);
            rgb8(ld(y + 2 * j + 8), _mm_unpackhi_epi16(b, bo), _mm_unpackhi_epi16(r, ro), r1, g1, b1);
            put16(2 * j, dn8(r0, r1), dn8(g0, g1), dn8(b0, b1));
        }
    }
    auto* dst = reinterpret_cast<std::uint8_t*>(out.image.row(S * v));
    static_assert(sizeof(vision::Rgb8) == 3, "packed RGB");
    if (planar) {
        pack_rgb_ssse3(p8[0], p8[1], p8[2], GW, dst);
    } else if (S == 1) {
        write_rgb(rgb, GW, dst);
    } else {
        // Each grid pixel twice, in both rows of its block.
        alignas(16) std::uint32_t twice[vision::kCaptureWidth];
        for (int u = 0; u < GW; u += 4) {
            const i4 qq = reinterpret_cast<const i4&>(rgb[u]);
            vec::store(twice + 2 * u, __builtin_shuffle(qq, i4{0, 0, 1, 1}));
            vec::store(twice + 2 * u + 4, __builtin_shuffle(qq, i4{2, 2, 3, 3}));
        }
        write_rgb(twice, 2 * GW, dst);
        std::memcpy(out.image.row(2 * v + 1), dst, sizeof(vision::Rgb8) * vision::kCaptureWidth);
    }
#endif
}

}  // namespace hal::sim
