// AVX2 and AVX-512 resize and HUV, AVX-512 VBMI Bruce lookup: RGB is de-interleaved with byte
// shuffles (AVX2) or permutes (AVX-512), worked on as planes, and interleaved again. Hue uses
// float division, which is exact here (see docs/vision.md, "RGB -> HUV").
#include "vision/simd_x86.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 intrinsic headers pass _mm512_undefined_*() values as merge sources, which
// -Wmaybe-uninitialized reports inside the headers once inlined; the values are never used.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#define VISION_AVX2 __attribute__((target("avx2")))

namespace vision {
namespace simd {

bool have_avx2() {
    static const bool ok = __builtin_cpu_supports("avx2");
    return ok;
}

namespace {

// Shuffle masks: de-interleave 48 bytes (16 RGB pixels) into 16 R, 16 G, 16 B.
VISION_AVX2 inline void deinterleave(const void* p, __m128i& r, __m128i& g, __m128i& b) {
    const __m128i a = _mm_loadu_si128(static_cast<const __m128i*>(p));
    const __m128i m = _mm_loadu_si128(static_cast<const __m128i*>(p) + 1);
    const __m128i c = _mm_loadu_si128(static_cast<const __m128i*>(p) + 2);
    const char z = -1;
    r = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(a, _mm_setr_epi8(0, 3, 6, 9, 12, 15, z, z, z, z, z, z, z, z, z, z)),
            _mm_shuffle_epi8(m, _mm_setr_epi8(z, z, z, z, z, z, 2, 5, 8, 11, 14, z, z, z, z, z))),
            _mm_shuffle_epi8(c, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, z, 1, 4, 7, 10, 13)));
    g = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(a, _mm_setr_epi8(1, 4, 7, 10, 13, z, z, z, z, z, z, z, z, z, z, z)),
            _mm_shuffle_epi8(m, _mm_setr_epi8(z, z, z, z, z, 0, 3, 6, 9, 12, 15, z, z, z, z, z))),
            _mm_shuffle_epi8(c, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, z, 2, 5, 8, 11, 14)));
    b = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(a, _mm_setr_epi8(2, 5, 8, 11, 14, z, z, z, z, z, z, z, z, z, z, z)),
            _mm_shuffle_epi8(m, _mm_setr_epi8(z, z, z, z, z, 1, 4, 7, 10, 13, z, z, z, z, z, z))),
            _mm_shuffle_epi8(c, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, 0, 3, 6, 9, 12, 15)));
}

// The inverse: three planes of 16 into 48 interleaved bytes.
VISION_AVX2 inline void interleave(__m128i r, __m128i g, __m128i b, void* p) {
    const char z = -1;
    const __m128i o0 = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(r, _mm_setr_epi8(0, z, z, 1, z, z, 2, z, z, 3, z, z, 4, z, z, 5)),
            _mm_shuffle_epi8(g, _mm_setr_epi8(z, 0, z, z, 1, z, z, 2, z, z, 3, z, z, 4, z, z))),
            _mm_shuffle_epi8(b, _mm_setr_epi8(z, z, 0, z, z, 1, z, z, 2, z, z, 3, z, z, 4, z)));
    const __m128i o1 = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(r, _mm_setr_epi8(z, z, 6, z, z, 7, z, z, 8, z, z, 9, z, z, 10, z)),
            _mm_shuffle_epi8(g, _mm_setr_epi8(5, z, z, 6, z, z, 7, z, z, 8, z, z, 9, z, z, 10))),
            _mm_shuffle_epi8(b, _mm_setr_epi8(z, 5, z, z, 6, z, z, 7, z, z, 8, z, z, 9, z, z)));
    const __m128i o2 = _mm_or_si128(_mm_or_si128(
            _mm_shuffle_epi8(r, _mm_setr_epi8(z, 11, z, z, 12, z, z, 13, z, z, 14, z, z, 15, z, z)),
            _mm_shuffle_epi8(g, _mm_setr_epi8(z, z, 11, z, z, 12, z, z, 13, z, z, 14, z, z, 15, z))),
            _mm_shuffle_epi8(b, _mm_setr_epi8(10, z, z, 11, z, z, 12, z, z, 13, z, z, 14, z, z, 15)));
    _mm_storeu_si128(static_cast<__m128i*>(p), o0);
    _mm_storeu_si128(static_cast<__m128i*>(p) + 1, o1);
    _mm_storeu_si128(static_cast<__m128i*>(p) + 2, o2);
}

// 16 source pixels of two rows -> 8 box sums (u16) per channel.
VISION_AVX2 inline void pair_sums(const Rgb8* a, const Rgb8* b, __m128i& sr, __m128i& sg, __m128i& sb) {
    __m128i ra, ga, ba, rb, gb, bb;
    deinterleave(a, ra, ga, ba);
    deinterleave(b, rb, gb, bb);
    const __m128i one = _mm_set1_epi8(1);
    sr = _mm_add_epi16(_mm_maddubs_epi16(ra, one), _mm_maddubs_epi16(rb, one));
    sg = _mm_add_epi16(_mm_maddubs_epi16(ga, one), _mm_maddubs_epi16(gb, one));
    sb = _mm_add_epi16(_mm_maddubs_epi16(ba, one), _mm_maddubs_epi16(bb, one));
}

VISION_AVX2 inline __m128i mean4(__m128i lo, __m128i hi) {
    const __m128i two = _mm_set1_epi16(2);
    return _mm_packus_epi16(_mm_srli_epi16(_mm_add_epi16(lo, two), 2),
                            _mm_srli_epi16(_mm_add_epi16(hi, two), 2));
}

// Two u8 halves of a 16 x i16 vector, saturated, in order.
VISION_AVX2 inline __m128i pack16(__m256i v) {
    return _mm_packus_epi16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
}

// floor((x + 128) / 256) for x in i16 range without overflow: floor((floor(x / 2) + 64) / 128).
VISION_AVX2 inline __m256i round_shift8(__m256i x) {
    return _mm256_srai_epi16(_mm256_add_epi16(_mm256_srai_epi16(x, 1), _mm256_set1_epi16(64)), 7);
}

VISION_AVX2 inline __m256 hue_quot(__m256i num32, __m256i d32) {
    const __m256 a = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_slli_epi32(num32, 8),
                                                         _mm256_mullo_epi32(d32, _mm256_set1_epi32(3))));
    const __m256 den = _mm256_cvtepi32_ps(_mm256_mullo_epi32(d32, _mm256_set1_epi32(6)));
    return _mm256_div_ps(a, den);
}

}  // namespace

VISION_AVX2 int resize2_avx2(View<const Rgb8> src, View<Rgb8> dst) {
    if (!have_avx2()) return 0;
    const int blocks = dst.width / 16;
    for (int y = 0; y < dst.height; ++y) {
        const Rgb8* a = src.row(2 * y);
        const Rgb8* b = src.row(2 * y + 1);
        Rgb8* o = dst.row(y);
        for (int k = 0; k < blocks; ++k) {
            __m128i r0, g0, b0, r1, g1, b1;
            pair_sums(a + 32 * k, b + 32 * k, r0, g0, b0);
            pair_sums(a + 32 * k + 16, b + 32 * k + 16, r1, g1, b1);
            interleave(mean4(r0, r1), mean4(g0, g1), mean4(b0, b1), o + 16 * k);
        }
    }
    return blocks * 16;
}

VISION_AVX2 int huv_avx2(View<const Rgb8> src, View<Huv8> dst) {
    if (!have_avx2()) return 0;
    const int blocks = src.width / 16;
    const __m256i c128 = _mm256_set1_epi16(128);
    for (int y = 0; y < src.height; ++y) {
        const Rgb8* s = src.row(y);
        Huv8* o = dst.row(y);
        for (int k = 0; k < blocks; ++k) {
            __m128i r8, g8, b8;
            deinterleave(s + 16 * k, r8, g8, b8);
            const __m256i r = _mm256_cvtepu8_epi16(r8), g = _mm256_cvtepu8_epi16(g8), b = _mm256_cvtepu8_epi16(b8);
            // U, V (the sums lie in [-32640, 32640]: no i16 overflow before the shift).
            const __m256i ux = _mm256_add_epi16(_mm256_add_epi16(_mm256_mullo_epi16(r, _mm256_set1_epi16(-43)),
                                                                 _mm256_mullo_epi16(g, _mm256_set1_epi16(-85))),
                                                _mm256_slli_epi16(b, 7));
            const __m256i vx = _mm256_add_epi16(_mm256_add_epi16(_mm256_slli_epi16(r, 7),
                                                                 _mm256_mullo_epi16(g, _mm256_set1_epi16(-107))),
                                                _mm256_mullo_epi16(b, _mm256_set1_epi16(-21)));
            const __m128i u8 = pack16(_mm256_add_epi16(round_shift8(ux), c128));  // saturates 256 -> 255
            const __m128i v8 = pack16(_mm256_add_epi16(round_shift8(vx), c128));
            // Hue: sector by the maximum (red first, then green), offset in units of d.
            const __m128i mx8 = _mm_max_epu8(r8, _mm_max_epu8(g8, b8));
            const __m128i mn8 = _mm_min_epu8(r8, _mm_min_epu8(g8, b8));
            const __m256i d = _mm256_cvtepu8_epi16(_mm_sub_epi8(mx8, mn8));
            const __m256i is_r = _mm256_cvtepi8_epi16(_mm_cmpeq_epi8(mx8, r8));
            const __m256i is_g = _mm256_cvtepi8_epi16(_mm_cmpeq_epi8(mx8, g8));
            const __m256i gb = _mm256_sub_epi16(g, b);
            const __m256i d6 = _mm256_mullo_epi16(d, _mm256_set1_epi16(6));
            const __m256i num_r = _mm256_add_epi16(gb, _mm256_and_si256(_mm256_cmpgt_epi16(_mm256_setzero_si256(), gb), d6));
            const __m256i num_g = _mm256_add_epi16(_mm256_slli_epi16(d, 1), _mm256_sub_epi16(b, r));
            const __m256i num_b = _mm256_add_epi16(_mm256_slli_epi16(d, 2), _mm256_sub_epi16(r, g));
            const __m256i num = _mm256_blendv_epi8(_mm256_blendv_epi8(num_b, num_g, is_g), num_r, is_r);
            const __m256i num_lo = _mm256_cvtepi16_epi32(_mm256_castsi256_si128(num));
            const __m256i num_hi = _mm256_cvtepi16_epi32(_mm256_extracti128_si256(num, 1));
            const __m256i d_lo = _mm256_cvtepi16_epi32(_mm256_castsi256_si128(d));
            const __m256i d_hi = _mm256_cvtepi16_epi32(_mm256_extracti128_si256(d, 1));
            // Grey (d = 0) divides 0 by 0; the mask sets those lanes to 0.
            const __m256i h_lo = _mm256_andnot_si256(_mm256_cmpeq_epi32(d_lo, _mm256_setzero_si256()),
                                                     _mm256_cvttps_epi32(hue_quot(num_lo, d_lo)));
            const __m256i h_hi = _mm256_andnot_si256(_mm256_cmpeq_epi32(d_hi, _mm256_setzero_si256()),
                                                     _mm256_cvttps_epi32(hue_quot(num_hi, d_hi)));
            const __m256i h16 = _mm256_and_si256(_mm256_permute4x64_epi64(_mm256_packus_epi32(h_lo, h_hi), 0xD8),
                                                 _mm256_set1_epi16(255));  // 256 wraps to 0
            interleave(pack16(h16), u8, v8, o + 16 * k);
        }
    }
    return blocks * 16;
}

#define VISION_VBMI __attribute__((target("avx2,avx512f,avx512bw,avx512vl,avx512vbmi")))

bool have_avx512vbmi() {
    static const bool ok = __builtin_cpu_supports("avx512vbmi") && __builtin_cpu_supports("avx512bw") &&
                           __builtin_cpu_supports("avx512vl");
    return ok;
}

namespace {

// One 256-entry table as four 64-byte registers; lookup = two 128-entry permutes, bit 7 picks.
struct Lut512 {
    __m512i q0, q1, q2, q3;
};

VISION_VBMI inline Lut512 load_lut(const std::uint8_t* t) {
    return Lut512{_mm512_loadu_si512(t), _mm512_loadu_si512(t + 64), _mm512_loadu_si512(t + 128),
                  _mm512_loadu_si512(t + 192)};
}

VISION_VBMI inline __m512i lookup(const Lut512& t, __m512i idx) {
    const __m512i lo = _mm512_permutex2var_epi8(t.q0, idx, t.q1);
    const __m512i hi = _mm512_permutex2var_epi8(t.q2, idx, t.q3);
    return _mm512_mask_blend_epi8(_mm512_movepi8_mask(idx), lo, hi);
}

VISION_VBMI inline __m512i join4(const __m128i* v) {
    __m512i r = _mm512_zextsi128_si512(v[0]);
    r = _mm512_inserti32x4(r, v[1], 1);
    r = _mm512_inserti32x4(r, v[2], 2);
    return _mm512_inserti32x4(r, v[3], 3);
}

VISION_VBMI inline __m512i widen(__m128i a) { return _mm512_zextsi128_si512(a); }

// 64 pixels of an AoS row as three 64-byte planes.
VISION_VBMI inline void planes64(const void* p, __m512i& a, __m512i& b, __m512i& c) {
    __m128i x[4], y[4], z[4];
    for (int k = 0; k < 4; ++k) deinterleave(static_cast<const std::uint8_t*>(p) + 48 * k, x[k], y[k], z[k]);
    a = join4(x);
    b = join4(y);
    c = join4(z);
}

}  // namespace

namespace {

VISION_VBMI inline __m512i round_shift8_512(__m512i x) {
    return _mm512_srai_epi16(_mm512_add_epi16(_mm512_srai_epi16(x, 1), _mm512_set1_epi16(64)), 7);
}

// floor((256 num + 3 d) / 6 d) for 16 lanes of i32; 0 where d = 0.
VISION_VBMI inline __m512i hue16(__m512i num, __m512i d) {
    const __m512 a = _mm512_cvtepi32_ps(_mm512_add_epi32(_mm512_slli_epi32(num, 8), _mm512_mullo_epi32(d, _mm512_set1_epi32(3))));
    const __m512 den = _mm512_cvtepi32_ps(_mm512_mullo_epi32(d, _mm512_set1_epi32(6)));
    const __mmask16 grey = _mm512_cmpeq_epi32_mask(d, _mm512_setzero_si512());
    return _mm512_mask_blend_epi32(grey, _mm512_cvttps_epi32(_mm512_div_ps(a, den)), _mm512_setzero_si512());
}

}  // namespace

VISION_VBMI int huv_avx512(View<const Rgb8> src, View<Huv8> dst) {
    if (!have_avx512vbmi()) return 0;
    alignas(64) std::uint8_t ir[64], ig[64], ib[64], io0[64], io1[64];
    for (int i = 0; i < 64; ++i) {
        const int px = i < 32 ? i : 31;  // upper half unused
        ir[i] = static_cast<std::uint8_t>(3 * px);
        ig[i] = static_cast<std::uint8_t>(3 * px + 1);
        ib[i] = static_cast<std::uint8_t>(3 * px + 2);
        // Interleave from [h0..h31 u0..u31] (0..63) and [v0..v31] (64..95).
        const int j0 = i, j1 = 64 + (i < 32 ? i : 31);
        io0[i] = static_cast<std::uint8_t>((j0 % 3 == 0 ? 0 : j0 % 3 == 1 ? 32 : 64) + j0 / 3);
        io1[i] = static_cast<std::uint8_t>((j1 % 3 == 0 ? 0 : j1 % 3 == 1 ? 32 : 64) + j1 / 3);
    }
    const __m512i pr = _mm512_load_si512(ir), pg = _mm512_load_si512(ig), pb = _mm512_load_si512(ib);
    const __m512i po0 = _mm512_load_si512(io0), po1 = _mm512_load_si512(io1);
    const __m512i c128 = _mm512_set1_epi16(128);
    const __m512i zero = _mm512_setzero_si512();
    const __mmask64 tail32 = (~0ULL) >> 32;
    const int blocks = src.width / 32;
    for (int y = 0; y < src.height; ++y) {
        const std::uint8_t* s = reinterpret_cast<const std::uint8_t*>(src.row(y));
        std::uint8_t* o = reinterpret_cast<std::uint8_t*>(dst.row(y));
        for (int k = 0; k < blocks; ++k) {
            const __m512i lo = _mm512_loadu_si512(s + 96 * k);
            const __m512i hi = _mm512_maskz_loadu_epi8(tail32, s + 96 * k + 64);
            const __m256i r8 = _mm512_castsi512_si256(_mm512_permutex2var_epi8(lo, pr, hi));
            const __m256i g8 = _mm512_castsi512_si256(_mm512_permutex2var_epi8(lo, pg, hi));
            const __m256i b8 = _mm512_castsi512_si256(_mm512_permutex2var_epi8(lo, pb, hi));
            const __m512i r = _mm512_cvtepu8_epi16(r8), g = _mm512_cvtepu8_epi16(g8), b = _mm512_cvtepu8_epi16(b8);
            const __m512i ux = _mm512_add_epi16(_mm512_add_epi16(_mm512_mullo_epi16(r, _mm512_set1_epi16(-43)),
                                                                 _mm512_mullo_epi16(g, _mm512_set1_epi16(-85))),
                                                _mm512_slli_epi16(b, 7));
            const __m512i vx = _mm512_add_epi16(_mm512_add_epi16(_mm512_slli_epi16(r, 7),
                                                                 _mm512_mullo_epi16(g, _mm512_set1_epi16(-107))),
                                                _mm512_mullo_epi16(b, _mm512_set1_epi16(-21)));
            const __m512i u = _mm512_min_epi16(_mm512_add_epi16(round_shift8_512(ux), c128), _mm512_set1_epi16(255));
            const __m512i v = _mm512_min_epi16(_mm512_add_epi16(round_shift8_512(vx), c128), _mm512_set1_epi16(255));
            const __m512i mx = _mm512_max_epi16(r, _mm512_max_epi16(g, b));
            const __m512i mn = _mm512_min_epi16(r, _mm512_min_epi16(g, b));
            const __m512i d = _mm512_sub_epi16(mx, mn);
            const __mmask32 is_r = _mm512_cmpeq_epi16_mask(mx, r);
            const __mmask32 is_g = _mm512_cmpeq_epi16_mask(mx, g);
            const __m512i gb = _mm512_sub_epi16(g, b);
            const __m512i num_r = _mm512_mask_add_epi16(gb, _mm512_cmplt_epi16_mask(gb, zero), gb,
                                                        _mm512_mullo_epi16(d, _mm512_set1_epi16(6)));
            const __m512i num_g = _mm512_add_epi16(_mm512_slli_epi16(d, 1), _mm512_sub_epi16(b, r));
            const __m512i num_b = _mm512_add_epi16(_mm512_slli_epi16(d, 2), _mm512_sub_epi16(r, g));
            const __m512i num = _mm512_mask_blend_epi16(is_r, _mm512_mask_blend_epi16(is_g, num_b, num_g), num_r);
            const __m512i h_lo = hue16(_mm512_cvtepi16_epi32(_mm512_castsi512_si256(num)),
                                       _mm512_cvtepi16_epi32(_mm512_castsi512_si256(d)));
            const __m512i h_hi = hue16(_mm512_cvtepi16_epi32(_mm512_extracti64x4_epi64(num, 1)),
                                       _mm512_cvtepi16_epi32(_mm512_extracti64x4_epi64(d, 1)));
            // 256 (just below 360 degrees) wraps to 0: keep the low byte.
            const __m128i h8a = _mm512_mask_cvtepi32_epi8(_mm_setzero_si128(), 0xFFFF, h_lo);
            const __m128i h8b = _mm512_mask_cvtepi32_epi8(_mm_setzero_si128(), 0xFFFF, h_hi);
            const __m256i u8 = _mm512_mask_cvtepi16_epi8(_mm256_setzero_si256(), ~0U, u);
            const __m256i v8 = _mm512_mask_cvtepi16_epi8(_mm256_setzero_si256(), ~0U, v);
            const __m256i h8 = _mm256_inserti128_si256(_mm256_castsi128_si256(h8a), h8b, 1);
            const __m512i hu = _mm512_inserti64x4(_mm512_zextsi256_si512(h8), u8, 1);
            const __m512i vv = _mm512_zextsi256_si512(v8);
            _mm512_storeu_si512(o + 96 * k, _mm512_permutex2var_epi8(hu, po0, vv));
            _mm512_mask_storeu_epi8(o + 96 * k + 64, tail32, _mm512_permutex2var_epi8(hu, po1, vv));
        }
    }
    return blocks * 32;
}

VISION_VBMI int resize2_avx512(View<const Rgb8> src, View<Rgb8> dst) {
    if (!have_avx512vbmi()) return 0;
    // Output byte j (j = 3 x + c of a 10-pixel step) averages source bytes 6x + c and 6x + 3 + c
    // of two rows: the permute puts each such pair side by side, maddubs adds it.
    alignas(64) std::uint8_t idx[64];
    for (int j = 0; j < 32; ++j) {
        const int jj = j < 30 ? j : 29;
        idx[2 * j] = static_cast<std::uint8_t>(6 * (jj / 3) + jj % 3);
        idx[2 * j + 1] = static_cast<std::uint8_t>(6 * (jj / 3) + jj % 3 + 3);
    }
    const __m512i perm = _mm512_load_si512(idx);
    const __m512i one = _mm512_set1_epi8(1);
    const __m512i two = _mm512_set1_epi16(2);
    const __m512i zero = _mm512_setzero_si512();
    const __mmask64 in60 = (~0ULL) >> 4;   // 20 source pixels = 60 bytes: never read past them
    const __mmask32 out30 = (~0U) >> 2;    // 10 output pixels = 30 bytes
    const int steps = dst.width / 10;
    for (int y = 0; y < dst.height; ++y) {
        const std::uint8_t* a = reinterpret_cast<const std::uint8_t*>(src.row(2 * y));
        const std::uint8_t* b = reinterpret_cast<const std::uint8_t*>(src.row(2 * y + 1));
        std::uint8_t* o = reinterpret_cast<std::uint8_t*>(dst.row(y));
        for (int k = 0; k < steps; ++k) {
            // (The masked forms with an explicit zero source keep GCC 12's headers warning-free.)
            const __m512i ra = _mm512_mask_permutexvar_epi8(zero, ~0ULL, perm, _mm512_maskz_loadu_epi8(in60, a + 60 * k));
            const __m512i rb = _mm512_mask_permutexvar_epi8(zero, ~0ULL, perm, _mm512_maskz_loadu_epi8(in60, b + 60 * k));
            const __m512i sum = _mm512_add_epi16(_mm512_maddubs_epi16(ra, one), _mm512_maddubs_epi16(rb, one));
            const __m256i mean = _mm512_mask_cvtepi16_epi8(_mm256_setzero_si256(), ~0U,
                                                           _mm512_srli_epi16(_mm512_add_epi16(sum, two), 2));
            _mm256_mask_storeu_epi8(o + 30 * k, out30, mean);
        }
    }
    return steps * 10;
}

VISION_VBMI int bruce_avx512(const std::uint8_t (*lut)[256], View<const Rgb8> rgb, View<const Huv8> huv,
                             View<std::uint8_t> out) {
    if (!have_avx512vbmi()) return 0;
    const Lut512 tr = load_lut(lut[0]), tg = load_lut(lut[1]), tb = load_lut(lut[2]);
    const Lut512 th = load_lut(lut[3]), tu = load_lut(lut[4]), tv = load_lut(lut[5]);
    const int w64 = out.width / 64 * 64;
    const int w16 = out.width / 16 * 16;
    for (int y = 0; y < out.height; ++y) {
        const Rgb8* p = rgb.row(y);
        const Huv8* q = huv.row(y);
        std::uint8_t* o = out.row(y);
        for (int x = 0; x < w64; x += 64) {
            __m512i r, g, b, h, u, v;
            planes64(p + x, r, g, b);
            planes64(q + x, h, u, v);
            const __m512i m1 = _mm512_and_si512(_mm512_and_si512(lookup(tr, r), lookup(tg, g)), lookup(tb, b));
            const __m512i m2 = _mm512_and_si512(_mm512_and_si512(lookup(th, h), lookup(tu, u)), lookup(tv, v));
            _mm512_storeu_si512(o + x, _mm512_and_si512(m1, m2));
        }
        for (int x = w64; x < w16; x += 16) {
            __m128i r, g, b, h, u, v;
            deinterleave(p + x, r, g, b);
            deinterleave(q + x, h, u, v);
            const __m512i m1 = _mm512_and_si512(_mm512_and_si512(lookup(tr, widen(r)), lookup(tg, widen(g))), lookup(tb, widen(b)));
            const __m512i m2 = _mm512_and_si512(_mm512_and_si512(lookup(th, widen(h)), lookup(tu, widen(u))), lookup(tv, widen(v)));
            _mm512_mask_storeu_epi8(o + x, 0xFFFF, _mm512_and_si512(m1, m2));  // the low 16 bytes
        }
    }
    return w16;
}

}  // namespace simd
}  // namespace vision

#else

namespace vision {
namespace simd {
bool have_avx2() { return false; }
int resize2_avx2(View<const Rgb8>, View<Rgb8>) { return 0; }
int huv_avx2(View<const Rgb8>, View<Huv8>) { return 0; }
bool have_avx512vbmi() { return false; }
int bruce_avx512(const std::uint8_t (*)[256], View<const Rgb8>, View<const Huv8>, View<std::uint8_t>) { return 0; }
int resize2_avx512(View<const Rgb8>, View<Rgb8>) { return 0; }
int huv_avx512(View<const Rgb8>, View<Huv8>) { return 0; }
}  // namespace simd
}  // namespace vision

#endif
