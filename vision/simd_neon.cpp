// NEON resize, HUV and Bruce lookup. vld3 / vst3 de-interleave and interleave RGB for free.
// The hue divides with a reciprocal estimate and then corrects the quotient in integers, so it
// is exact without a vector divide (armv7 has none): q = trunc(a * 1/den), then q -= 1 while
// q * den > a and q += 1 while a - q * den >= den; the estimate is within one of the quotient.
#include "vision/simd_neon.hpp"

#if defined(__ARM_NEON) || defined(__ARM_NEON__)
#include <arm_neon.h>

namespace vision {
namespace simd {

bool have_neon() { return true; }

int resize2_neon(View<const Rgb8> src, View<Rgb8> dst) {
    const int blocks = dst.width / 16;
    for (int y = 0; y < dst.height; ++y) {
        const std::uint8_t* a = reinterpret_cast<const std::uint8_t*>(src.row(2 * y));
        const std::uint8_t* b = reinterpret_cast<const std::uint8_t*>(src.row(2 * y + 1));
        std::uint8_t* o = reinterpret_cast<std::uint8_t*>(dst.row(y));
        for (int k = 0; k < blocks; ++k) {
            // 32 source pixels of each row -> 16 output pixels.
            const uint8x16x3_t a0 = vld3q_u8(a + 96 * k), a1 = vld3q_u8(a + 96 * k + 48);
            const uint8x16x3_t b0 = vld3q_u8(b + 96 * k), b1 = vld3q_u8(b + 96 * k + 48);
            uint8x16x3_t r;
            for (int c = 0; c < 3; ++c) {
                const uint16x8_t s0 = vpadalq_u8(vpaddlq_u8(a0.val[c]), b0.val[c]);
                const uint16x8_t s1 = vpadalq_u8(vpaddlq_u8(a1.val[c]), b1.val[c]);
                r.val[c] = vcombine_u8(vrshrn_n_u16(s0, 2), vrshrn_n_u16(s1, 2));  // (s + 2) >> 2
            }
            vst3q_u8(o + 48 * k, r);
        }
    }
    return blocks * 16;
}

namespace {

// floor(a / den) for a < 2^19, 1 <= den <= 1530 (4 lanes); den = 0 lanes give garbage (masked).
inline uint32x4_t div_exact(uint32x4_t a, uint32x4_t den) {
    const float32x4_t fd = vcvtq_f32_u32(den);
    float32x4_t rcp = vrecpeq_f32(fd);
    rcp = vmulq_f32(rcp, vrecpsq_f32(fd, rcp));  // two Newton steps: ~2^-22 relative
    rcp = vmulq_f32(rcp, vrecpsq_f32(fd, rcp));
    uint32x4_t q = vcvtq_u32_f32(vmulq_f32(vcvtq_f32_u32(a), rcp));
    // q * den > a: one too many; a - q * den >= den: one too few.
    const uint32x4_t over = vcgtq_u32(vmulq_u32(q, den), a);
    q = vaddq_u32(q, vreinterpretq_u32_s32(vreinterpretq_s32_u32(over)));  // over = all ones = -1
    const uint32x4_t under = vcgeq_u32(vsubq_u32(a, vmulq_u32(q, den)), den);
    return vsubq_u32(q, under);
}

// Hue of 8 pixels (u16 lanes): floor((256 n + 3d) / 6d) & 255, 0 where d = 0.
inline uint16x8_t hue8(int16x8_t num, uint16x8_t d) {
    const uint16x8_t zero = vdupq_n_u16(0);
    uint32x4_t h[2];
    for (int half = 0; half < 2; ++half) {
        const int16x4_t n4 = half ? vget_high_s16(num) : vget_low_s16(num);
        const uint16x4_t d4 = half ? vget_high_u16(d) : vget_low_u16(d);
        const uint32x4_t d32 = vmovl_u16(d4);
        // num >= 0 always (each sector's offset is at least -d plus its start), so u32 is safe.
        const uint32x4_t a = vmlaq_n_u32(vshlq_n_u32(vreinterpretq_u32_s32(vmovl_s16(n4)), 8), d32, 3);
        h[half] = div_exact(a, vmulq_n_u32(d32, 6));
    }
    const uint16x8_t q = vcombine_u16(vmovn_u32(h[0]), vmovn_u32(h[1]));
    return vbicq_u16(q, vceqq_u16(d, zero));  // grey: 0
}

// U or V of 8 pixels: 128 + round(x / 256), x = c_r r + c_g g + c_b b in [-32640, 32640].
inline int16x8_t chroma8(int16x8_t r, int16x8_t g, int16x8_t b, int16_t cr, int16_t cg, int16_t cb) {
    const int16x8_t x = vmlaq_n_s16(vmlaq_n_s16(vmulq_n_s16(r, cr), g, cg), b, cb);
    return vaddq_s16(vrshrq_n_s16(x, 8), vdupq_n_s16(128));  // rounding shift: exact, no overflow
}

}  // namespace

int huv_neon(View<const Rgb8> src, View<Huv8> dst) {
    const int blocks = src.width / 16;
    for (int y = 0; y < src.height; ++y) {
        const std::uint8_t* s = reinterpret_cast<const std::uint8_t*>(src.row(y));
        std::uint8_t* o = reinterpret_cast<std::uint8_t*>(dst.row(y));
        for (int k = 0; k < blocks; ++k) {
            const uint8x16x3_t p = vld3q_u8(s + 48 * k);
            const uint8x16_t r8 = p.val[0], g8 = p.val[1], b8 = p.val[2];
            const uint8x16_t mx = vmaxq_u8(r8, vmaxq_u8(g8, b8));
            const uint8x16_t mn = vminq_u8(r8, vminq_u8(g8, b8));
            const uint8x16_t is_r8 = vceqq_u8(mx, r8), is_g8 = vceqq_u8(mx, g8);
            uint8x16x3_t out;
            uint16x8_t hh[2];
            int16x8_t uu[2], vv[2];
            for (int half = 0; half < 2; ++half) {
                auto lo_hi = [half](uint8x16_t v) { return vmovl_u8(half ? vget_high_u8(v) : vget_low_u8(v)); };
                const int16x8_t r = vreinterpretq_s16_u16(lo_hi(r8));
                const int16x8_t g = vreinterpretq_s16_u16(lo_hi(g8));
                const int16x8_t b = vreinterpretq_s16_u16(lo_hi(b8));
                const uint16x8_t d = vsubq_u16(lo_hi(mx), lo_hi(mn));
                const int16x8_t ds = vreinterpretq_s16_u16(d);
                const uint16x8_t is_r = vreinterpretq_u16_s16(vmovl_s8(vreinterpret_s8_u8(half ? vget_high_u8(is_r8) : vget_low_u8(is_r8))));
                const uint16x8_t is_g = vreinterpretq_u16_s16(vmovl_s8(vreinterpret_s8_u8(half ? vget_high_u8(is_g8) : vget_low_u8(is_g8))));
                const int16x8_t gb = vsubq_s16(g, b);
                const int16x8_t neg = vreinterpretq_s16_u16(vcltq_s16(gb, vdupq_n_s16(0)));
                const int16x8_t num_r = vaddq_s16(gb, vandq_s16(neg, vmulq_n_s16(ds, 6)));
                const int16x8_t num_g = vaddq_s16(vshlq_n_s16(ds, 1), vsubq_s16(b, r));
                const int16x8_t num_b = vaddq_s16(vshlq_n_s16(ds, 2), vsubq_s16(r, g));
                const int16x8_t num = vbslq_s16(is_r, num_r, vbslq_s16(is_g, num_g, num_b));
                hh[half] = hue8(num, d);
                uu[half] = chroma8(r, g, b, -43, -85, 128);
                vv[half] = chroma8(r, g, b, 128, -107, -21);
            }
            out.val[0] = vcombine_u8(vmovn_u16(hh[0]), vmovn_u16(hh[1]));  // low byte: 256 wraps to 0
            out.val[1] = vcombine_u8(vqmovun_s16(uu[0]), vqmovun_s16(uu[1]));  // 256 saturates to 255
            out.val[2] = vcombine_u8(vqmovun_s16(vv[0]), vqmovun_s16(vv[1]));
            vst3q_u8(o + 48 * k, out);
        }
    }
    return blocks * 16;
}

#if defined(__aarch64__)
bool have_neon_tbl() { return true; }

namespace {

// T[idx] for 16 indices from a 256-entry table: four TBL lookups over its 64-byte quarters
// (an index outside a quarter's 0..63 after the offset gives 0), ORed.
inline uint8x16_t lookup256(const std::uint8_t* t, uint8x16_t idx) {
    const uint8x16_t q64 = vdupq_n_u8(64);
    uint8x16_t r = vqtbl4q_u8(vld1q_u8_x4(t), idx);
    idx = vsubq_u8(idx, q64);
    r = vorrq_u8(r, vqtbl4q_u8(vld1q_u8_x4(t + 64), idx));
    idx = vsubq_u8(idx, q64);
    r = vorrq_u8(r, vqtbl4q_u8(vld1q_u8_x4(t + 128), idx));
    idx = vsubq_u8(idx, q64);
    return vorrq_u8(r, vqtbl4q_u8(vld1q_u8_x4(t + 192), idx));
}

}  // namespace

int bruce_neon(const std::uint8_t (*lut)[256], View<const Rgb8> rgb, View<const Huv8> huv,
               View<std::uint8_t> out) {
    const int blocks = out.width / 16;
    for (int y = 0; y < out.height; ++y) {
        const std::uint8_t* p = reinterpret_cast<const std::uint8_t*>(rgb.row(y));
        const std::uint8_t* q = reinterpret_cast<const std::uint8_t*>(huv.row(y));
        std::uint8_t* o = out.row(y);
        for (int k = 0; k < blocks; ++k) {
            const uint8x16x3_t c = vld3q_u8(p + 48 * k);
            const uint8x16x3_t h = vld3q_u8(q + 48 * k);
            const uint8x16_t m1 = vandq_u8(vandq_u8(lookup256(lut[0], c.val[0]), lookup256(lut[1], c.val[1])),
                                           lookup256(lut[2], c.val[2]));
            const uint8x16_t m2 = vandq_u8(vandq_u8(lookup256(lut[3], h.val[0]), lookup256(lut[4], h.val[1])),
                                           lookup256(lut[5], h.val[2]));
            vst1q_u8(o + 16 * k, vandq_u8(m1, m2));
        }
    }
    return blocks * 16;
}
#else
bool have_neon_tbl() { return false; }
int bruce_neon(const std::uint8_t (*)[256], View<const Rgb8>, View<const Huv8>, View<std::uint8_t>) { return 0; }
#endif

}  // namespace simd
}  // namespace vision

#else

namespace vision {
namespace simd {
bool have_neon() { return false; }
bool have_neon_tbl() { return false; }
int resize2_neon(View<const Rgb8>, View<Rgb8>) { return 0; }
int huv_neon(View<const Rgb8>, View<Huv8>) { return 0; }
int bruce_neon(const std::uint8_t (*)[256], View<const Rgb8>, View<const Huv8>, View<std::uint8_t>) { return 0; }
}  // namespace simd
}  // namespace vision

#endif
