// The simulated camera's AVX-512 sensor rows (chosen at run time): the same integers as
// sim_sensor.cpp's SSE2 rows.
#include "hal/sim/sensor_chain.hpp"
#include "hal/sim/sim_camera.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>  // AVX-512 sensor rows, used only behind a run-time check
#endif

// The sensor chain of a full-size row, 16 pixels (table words, noise) and 32 pixels (4:2:2,
// bytes) at a time with AVX-512: the same integers as sensor_row's SSE2 code (hardware gathers
// for the table look-ups, the 4:2:2 pairs and bytes in 512-bit 16-bit lanes). Compiled for
// AVX-512 in this region only, called only when Renderer::cpu_has_avx512(); no library template
// is instantiated in here.
#if defined(__x86_64__) && defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl")
#pragma GCC optimize("fp-contract=off")
// GCC 12's own intrinsics pass _mm512_undefined_*() through and then warn about it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace hal::sim {
using namespace sensor;
namespace {

// Planar channel bytes of a full-size row -> packed 3-byte pixels, 32 pixels (96 bytes) per
// two byte permutes across two registers (AVX-512 VBMI), against 18 SSSE3 shuffles and ORs.
__attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi"))) void pack_rgb_vbmi(
    const std::uint8_t* r, const std::uint8_t* g, const std::uint8_t* b, std::uint8_t* dst) {
    // Output byte j of a 96-byte block is channel j % 3 of pixel j / 3: byte j / 3 of R (0..31),
    // of G (32..63, the upper half of the first register) or of B (64..95, the second).
    alignas(64) static const auto idx = [] {
        struct I { std::uint8_t i[2][64]; } t{};
        for (int j = 0; j < 96; ++j) t.i[j / 64][j % 64] = static_cast<std::uint8_t>(32 * (j % 3) + j / 3);
        return t;
    }();
    const __m512i i0 = _mm512_load_si512(idx.i[0]), i1 = _mm512_load_si512(idx.i[1]);
    for (int u = 0; u < vision::kCaptureWidth; u += 32) {
        auto ld = [&](const std::uint8_t* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p + u)); };
        const __m512i rg = _mm512_inserti64x4(_mm512_castsi256_si512(ld(r)), ld(g), 1);
        const __m512i bb = _mm512_castsi256_si512(ld(b));
        _mm512_storeu_si512(dst + 3 * u, _mm512_permutex2var_epi8(rg, i0, bb));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 3 * u + 64),
                            _mm512_castsi512_si256(_mm512_permutex2var_epi8(rg, i1, bb)));
    }
}

}  // namespace

void SimCamera::sensor_row_avx512(const float* R, const float* G, const float* B, int v,
                                  const Exposure& x, CameraFrame& out, MaterialRow fr) const {
    constexpr int GW = vision::kCaptureWidth;  // full-size rows only
    static_assert(GW % 32 == 0, "rows run 16 and 32 pixels at a time");
    static_assert(kMatLevels == 1 << 12, "material rows by a shift");
    const int base = v * GW, P = GW * vision::kCaptureHeight;
    const float* const vig = vignette_.data() + base;
    const NoiseTables& nt = noise_tables();
    const std::int16_t* const n1 = nt.t[0] + x.noise_at[0] + base;
    const std::int16_t* const n2 = nt.t[1] + x.noise_at[1] + base;
    const float* const rad[3] = {R, G, B};
    const std::int32_t* const flut = mat_lut_.data();
    alignas(64) std::int16_t q[3][GW];
    const __m512i A = _mm512_set1_epi32(1 << (kMaddBits - kLutDnBits));
    const __m512i rnd = _mm512_set1_epi32(1 << (kMaddBits - kQ - 1));
    const __m512i lo = _mm512_set1_epi32(kQLo), hi = _mm512_set1_epi32(kQHi);
    const __m512 zero = _mm512_setzero_ps(), top_level = _mm512_set1_ps(4095.0f);
    const __m512 top_mat = _mm512_set1_ps(static_cast<float>(kMatLevels - 1)), half = _mm512_set1_ps(0.5f);
    const __m512 vgain = _mm512_set1_ps(x.gain), vmat = _mm512_set1_ps(x.mat_gain);
    for (int u = 0; u < GW; u += 16) {
        // Groups of 8 without a ball pixel take the material tables, the others the level
        // table per channel, as in sensor_row.
        const unsigned g2 = (fr.groups >> (u / 8)) & 3u;
        const __mmask16 km = static_cast<__mmask16>((g2 & 1u ? 0x00FFu : 0u) | (g2 & 2u ? 0xFF00u : 0u));
        const __mmask16 kl = static_cast<__mmask16>(~km);
        const __m512 vg = _mm512_loadu_ps(vig + u);
        __m512i tr = _mm512_setzero_si512(), tg = tr, tb = tr;
        if (km) {
            // Light x gain x vignetting -> material table row (every lane has a light and a
            // material, so every row read is inside the table); then one 16-byte row per
            // pixel (R, G, B, pad words), transposed to channels: cheaper here than three
            // 16-lane hardware gathers.
            const __m512 xm = _mm512_min_ps(_mm512_max_ps(_mm512_mul_ps(_mm512_loadu_ps(fr.e + u), _mm512_mul_ps(vmat, vg)), zero), top_mat);
            const __m512i k = _mm512_slli_epi32(_mm512_loadu_si512(fr.m + u), 12);
            const __m512i off = _mm512_slli_epi32(_mm512_add_epi32(_mm512_cvttps_epi32(xm), k), 4);
            const char* const rows = reinterpret_cast<const char*>(flut);
            // Byte offsets two at a time out of the register (64-bit lane moves, a shift each):
            // through memory they would add 16 loads to the 16 row loads.
            auto four = [&](__m128i o4) __attribute__((always_inline)) {  // four pixels, one row each
                const std::uint64_t a = static_cast<std::uint64_t>(_mm_cvtsi128_si64(o4));
                const std::uint64_t b = static_cast<std::uint64_t>(_mm_extract_epi64(o4, 1));
                auto row = [&](std::uint64_t o) { return reinterpret_cast<const __m128i*>(rows + o); };
                return _mm512_inserti64x4(
                    _mm512_castsi256_si512(_mm256_loadu2_m128i(row(a >> 32), row(static_cast<std::uint32_t>(a)))),
                    _mm256_loadu2_m128i(row(b >> 32), row(static_cast<std::uint32_t>(b))), 1);
            };
            const __m512i p0 = four(_mm512_castsi512_si128(off)), p1 = four(_mm512_extracti32x4_epi32(off, 1));
            const __m512i p2 = four(_mm512_extracti32x4_epi32(off, 2)), p3 = four(_mm512_extracti32x4_epi32(off, 3));
            const __m512i pick_rg = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
            const __m512i pick_b = _mm512_setr_epi32(2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
            const __m512i rg01 = _mm512_permutex2var_epi32(p0, pick_rg, p1);
            const __m512i rg23 = _mm512_permutex2var_epi32(p2, pick_rg, p3);
            const __m512i b01 = _mm512_permutex2var_epi32(p0, pick_b, p1);
            const __m512i b23 = _mm512_permutex2var_epi32(p2, pick_b, p3);
            tr = _mm512_shuffle_i64x2(rg01, rg23, 0x44);
            tg = _mm512_shuffle_i64x2(rg01, rg23, 0xEE);
            tb = _mm512_shuffle_i64x2(b01, b23, 0x44);
        }
        const __m512 gv = _mm512_mul_ps(vgain, vg);
        auto channel = [&](int c, __m512i t) {
            if (kl) {
                const __m512 lin = _mm512_min_ps(_mm512_max_ps(_mm512_mul_ps(_mm512_loadu_ps(rad[c] + u), gv), zero), top_level);
                t = _mm512_mask_i32gather_epi32(t, kl, _mm512_cvttps_epi32(_mm512_add_ps(lin, half)), level_lut_, 4);
            }
            // DN x 2^20 + std x noise (one 16-bit multiply-add), to DN x 2^kQ, clamped.
            const __m256i w = _mm256_add_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(n1 + c * P + u)),
                                               _mm256_loadu_si256(reinterpret_cast<const __m256i*>(n2 + c * P + u)));
            const __m512i pair = _mm512_or_si512(_mm512_slli_epi32(_mm512_cvtepi16_epi32(w), 16), A);
            __m512i d = _mm512_srai_epi32(_mm512_add_epi32(_mm512_madd_epi16(t, pair), rnd), kMaddBits - kQ);
            d = _mm512_min_epi32(_mm512_max_epi32(d, lo), hi);
            _mm256_store_si256(reinterpret_cast<__m256i*>(q[c] + u), _mm512_cvtepi32_epi16(d));
        };
        channel(0, tr);
        channel(1, tg);
        channel(2, tb);
    }
    const __m512i half16 = _mm512_set1_epi16(1 << (kQ - 1)), zero16 = _mm512_setzero_si512();
    const __m512i top8 = _mm512_set1_epi16(255);
    auto dn8 = [&](__m512i a) {  // packus((a + 2^(kQ-1)) >> kQ), 32 lanes in order
        const __m512i s = _mm512_srai_epi16(_mm512_adds_epi16(a, half16), kQ);
        return _mm512_cvtepi16_epi8(_mm512_min_epi16(_mm512_max_epi16(s, zero16), top8));
    };
    auto ld = [](const std::int16_t* p) { return _mm512_load_si512(p); };
    alignas(64) std::uint8_t p8[3][GW];
    auto st8 = [](std::uint8_t* p, __m256i b) { _mm256_store_si256(reinterpret_cast<__m256i*>(p), b); };
    if (!cfg_.yuyv_chroma) {
        for (int u = 0; u < GW; u += 32)
            for (int c = 0; c < 3; ++c) st8(p8[c] + u, dn8(ld(q[c] + u)));
    } else {
        alignas(64) std::int16_t y[GW];
        alignas(64) std::int16_t cb[GW / 2 + 16], cr[GW / 2 + 16];
        const __m512i bias = _mm512_set1_epi16(kYBias), one = _mm512_set1_epi16(1);
        const __m512i kyr = _mm512_set1_epi16(static_cast<short>(kYr)), kyg = _mm512_set1_epi16(static_cast<short>(kYg));
        const __m512i kyb = _mm512_set1_epi16(static_cast<short>(kYb));
        const __m512i kcb = _mm512_set1_epi16(kCb), kcr = _mm512_set1_epi16(kCr);
        const __m512i crnd = _mm512_set1_epi32(1 << 14);
        auto pairs = [&](__m512i d, __m512i k) {  // 32 lanes -> 16 pair sums, saturated to int16
            return _mm512_cvtsepi32_epi16(_mm512_srai_epi32(_mm512_add_epi32(_mm512_madd_epi16(d, k), crnd), 15));
        };
        for (int u = 0; u < GW; u += 32) {
            const __m512i r = ld(q[0] + u), g = ld(q[1] + u), b = ld(q[2] + u);
            const __m512i s = _mm512_add_epi16(_mm512_add_epi16(_mm512_mulhi_epu16(_mm512_add_epi16(r, bias), kyr),
                                                                _mm512_mulhi_epu16(_mm512_add_epi16(g, bias), kyg)),
                                               _mm512_mulhi_epu16(_mm512_add_epi16(b, bias), kyb));
            const __m512i yy = _mm512_add_epi16(_mm512_sub_epi16(s, bias), one);  // + 1: the three floors
            _mm512_store_si512(y + u, yy);
            _mm256_store_si256(reinterpret_cast<__m256i*>(cb + u / 2), pairs(_mm512_sub_epi16(b, yy), kcb));
            _mm256_store_si256(reinterpret_cast<__m256i*>(cr + u / 2), pairs(_mm512_sub_epi16(r, yy), kcr));
        }
        constexpr int J = GW / 2;
        // The last pair has no successor and keeps its own chroma.
        cb[J] = cb[J - 1];
        cr[J] = cr[J - 1];
        for (int j = J + 1; j < J + 16; ++j) cb[j] = cr[j] = 0;  // read, never used
        const __m256i sign = _mm256_set1_epi16(static_cast<short>(0x8000));
        auto avg = [&](__m256i a, __m256i b) {
            return _mm256_xor_si256(_mm256_avg_epu16(_mm256_xor_si256(a, sign), _mm256_xor_si256(b, sign)), sign);
        };
        // Lane i of 32: pair i / 2's own chroma (even i) or the interpolated one (odd i).
        const __m512i zip = _mm512_set_epi16(47, 15, 46, 14, 45, 13, 44, 12, 43, 11, 42, 10, 41, 9, 40, 8,
                                             39, 7, 38, 6, 37, 5, 36, 4, 35, 3, 34, 2, 33, 1, 32, 0);
        auto up = [&](const std::int16_t* c, int j) {
            const __m256i a = _mm256_load_si256(reinterpret_cast<const __m256i*>(c + j));
            const __m256i n = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + j + 1));
            return _mm512_permutex2var_epi16(_mm512_castsi256_si512(a), zip, _mm512_castsi256_si512(avg(a, n)));
        };
        const __m512i krcr = _mm512_set1_epi16(kRcr), kgcb = _mm512_set1_epi16(kGcb), kgcr = _mm512_set1_epi16(kGcr);
        const __m512i kbcb = _mm512_set1_epi16(kBcb);
        for (int j = 0; j < J; j += 16) {
            const __m512i b = up(cb, j), r = up(cr, j), yy = ld(y + 2 * j);
            const __m512i ro = _mm512_adds_epi16(yy, _mm512_adds_epi16(r, _mm512_mulhi_epi16(r, krcr)));
            const __m512i go = _mm512_subs_epi16(_mm512_subs_epi16(yy, _mm512_mulhi_epi16(b, kgcb)),
                                                 _mm512_sub_epi16(r, _mm512_mulhi_epi16(r, kgcr)));
            const __m512i bo = _mm512_adds_epi16(yy, _mm512_subs_epi16(_mm512_adds_epi16(b, b), _mm512_mulhi_epi16(b, kbcb)));
            st8(p8[0] + 2 * j, dn8(ro));
            st8(p8[1] + 2 * j, dn8(go));
            st8(p8[2] + 2 * j, dn8(bo));
        }
    }
    if (vbmi_packing_)
        pack_rgb_vbmi(p8[0], p8[1], p8[2], reinterpret_cast<std::uint8_t*>(out.image.row(v)));
    else
        pack_rgb_ssse3(p8[0], p8[1], p8[2], GW, reinterpret_cast<std::uint8_t*>(out.image.row(v)));
}

}  // namespace hal::sim
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
