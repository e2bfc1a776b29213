// Simulated camera: frame clock and latency over the World's history, then the sensor chain
// (gain, vignetting, gamma, noise, YUYV chroma) on the rendered radiance: SSE2 (SSSE3 packing),
// 16/32-lane AVX-512 chosen at run time, or plain C++ elsewhere, all giving the same bytes.
#include "hal/sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/rng.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <tmmintrin.h>  // pshufb, used only behind a run-time SSSE3 check
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>  // AVX-512 sensor rows, used only behind a run-time check
#endif

namespace hal::sim {
namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
    return q;
}

using vec::f4;
using vec::i4;
static_assert(vision::kCaptureWidth % 16 == 0, "rows run 8 pixels at a time, at scale 1 and 2");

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
    NoiseTables() {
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
};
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

const NoiseTables& noise_tables() {
    static const NoiseTables tables;  // built once (~0.5 MB, ~5 ms), shared by every camera
    return tables;
}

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

// Defined with the AVX-512 sensor rows below (x86-64 only).
void pack_rgb_vbmi(const std::uint8_t* r, const std::uint8_t* g, const std::uint8_t* b, std::uint8_t* dst);

// Checked once: every x86-64 built since ~2006 has SSSE3, but the SSE2 baseline does not promise it.
bool have_ssse3() {
    static const bool yes = __builtin_cpu_supports("ssse3");
    return yes;
}
#endif

}  // namespace

const CameraSimConfig& SimCamera::checked(const World& world, const CameraSimConfig& cfg) {
    SimConfig sc;
    sc.world = world.config();
    sc.camera = cfg;
    char buf[256];
    if (const char* err = check_config(sc, buf, sizeof buf)) throw std::invalid_argument(err);
    return cfg;
}

// The check runs in the first member initialiser, before the renderer sizes anything.
SimCamera::SimCamera(World& world, const CameraSimConfig& cfg)
    : world_(world), cfg_(checked(world, cfg)), renderer_(world.config(), cfg_), vignette_(kCapturePixels) {
    const int W = vision::kCaptureWidth, H = vision::kCaptureHeight, S = renderer_.scale();
    const double rc2 = (W / 2.0) * (W / 2.0) + (H / 2.0) * (H / 2.0);
    for (int v = 0; v < H / S; ++v)
        for (int u = 0; u < W / S; ++u) {
            const double dx = (u + 0.5) * S - W / 2.0, dy = (v + 0.5) * S - H / 2.0;
            vignette_[v * (W / S) + u] = cfg.vignetting
                ? static_cast<float>(1.0 - cfg.vignetting_strength * (dx * dx + dy * dy) / rc2)
                : 1.0f;
        }
    // The noise std follows the DN the table gives (read noise plus shot noise of the signal).
    const double sigma_sum = std::sqrt(noise_tables().var_sum);
    auto level_word = [&](double c) {  // linear level (clamped to 0..1) -> table word
        c = std::min(1.0, std::max(0.0, c));
        const double srgb = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
        const double dn = 255.0 * srgb;
        const double sd = std::sqrt(cfg.read_noise_dn * cfg.read_noise_dn + cfg.shot_noise_dn * dn);
        const long dnq = std::lround(dn * (1 << kLutDnBits));
        const long sdq = cfg.noise ? std::min(32767L, std::lround(sd * (1 << kMaddBits) / sigma_sum)) : 0;
        return static_cast<std::int32_t>(static_cast<std::uint32_t>(dnq) | (static_cast<std::uint32_t>(sdq) << 16));
    };
    for (int i = 0; i < 4096; ++i) level_lut_[i] = level_word(i / 4095.0);
    // The material tables span light x gain x vignetting up to the most this config gives
    // (drift at its bound: |sum of three sines| <= 3); entry i stands for the middle of its step.
    const double vig_max = std::max(1e-6, static_cast<double>(*std::max_element(vignette_.begin(), vignette_.end())));
    const double gain_max = cfg.gain * (cfg.gain_drift ? 1.0 + std::fabs(cfg.gain_drift_amplitude) * 3 / std::sqrt(1.5) : 1.0);
    mat_step_ = gain_max * vig_max * renderer_.light_max() * 1.0001 / kMatLevels;
    mat_lut_.assign(4 * kMatLevels * Renderer::kMaterials, 0);
    for (int k = 0; k < Renderer::kMaterials; ++k) {
        const float* alb = renderer_.albedo(k);
        for (int i = 0; i < kMatLevels; ++i)
            for (int c = 0; c < 3; ++c)
                mat_lut_[4 * (k * kMatLevels + i) + c] = level_word(alb[c] * (i + 0.5) * mat_step_);
    }
    Rng g(mix_seed(cfg.seed, 0xC0FFEE));
    // The drift draws follow 4096 normals, as when this generator also filled a noise table:
    // a seed keeps the lighting drift it had.
    for (int i = 0; i < 4096; ++i) g.normal();
    for (int j = 0; j < 3; ++j) {
        static constexpr double kBase[3] = {23.0, 61.0, 157.0};  // seconds
        drift_period_s_[j] = kBase[j] * (0.8 + 0.4 * g.uniform());
        drift_phase_[j] = 2 * M_PI * g.uniform();
    }
    labels_.set_size(W, H);
    cached_.image.set_size(W, H);
    avx512_sensor_ = Renderer::cpu_has_avx512();
    vbmi_packing_ = cpu_has_vbmi();
}

void SimCamera::use_avx512(bool render, bool sensor, bool vbmi) {
    renderer_.use_avx512(render);
    avx512_sensor_ = sensor && Renderer::cpu_has_avx512();
    vbmi_packing_ = avx512_sensor_ && vbmi && cpu_has_vbmi();
}

bool SimCamera::cpu_has_vbmi() {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool yes = Renderer::cpu_has_avx512() && __builtin_cpu_supports("avx512vbmi");
    return yes;
#else
    return false;
#endif
}

void SimCamera::set_labels(bool on) {
    labels_on_ = on;
    // Off: no stale ground truth of an older frame is left to be read as this one's.
    if (!on) std::memset(labels_.px, 0, sizeof labels_.px);
}

double SimCamera::gain_at(Micros t_us) const {
    if (!cfg_.gain_drift) return cfg_.gain;
    const double t = static_cast<double>(t_us) * 1e-6;
    double s = 0;
    for (int j = 0; j < 3; ++j) s += std::sin(2 * M_PI * t / drift_period_s_[j] + drift_phase_[j]);
    return cfg_.gain * (1.0 + cfg_.gain_drift_amplitude * s / std::sqrt(1.5));
}

CaptureStatus SimCamera::capture(CameraFrame& out, Micros now_us) {
    world_.advance_to(now_us);
    std::int64_t k;
    Micros t_mid;
    if (cfg_.frame_period_us > 0) {
        // Before the first frame could have arrived (now < latency) frame 0 stands in.
        k = std::max<std::int64_t>(0, floor_div(now_us - cfg_.latency_us, cfg_.frame_period_us));
        t_mid = k * cfg_.frame_period_us;
        if (k == cached_index_) {
            out = cached_;
            return CaptureStatus::ok;
        }
    } else {
        k = counter_++;
        t_mid = now_us - cfg_.latency_us;
    }

    const int n = cfg_.motion_blur ? cfg_.blur_samples : 1;
    if (n == 1) {
        render_fused(world_.sample_at(t_mid).scene, k, t_mid, cached_, labels_on_ ? &labels_ : nullptr);
    } else {
        // Average sub-frames across the exposure; labels are those of the middle instant.
        const int grid = renderer_.grid_width() * renderer_.grid_height();
        std::fill(acc_.r.begin(), acc_.r.end(), 0.0f);
        std::fill(acc_.g.begin(), acc_.g.end(), 0.0f);
        std::fill(acc_.b.begin(), acc_.b.end(), 0.0f);
        for (int j = 0; j < n; ++j) {
            const Micros t = t_mid + (cfg_.exposure_us * (2 * j - (n - 1))) / (2 * (n - 1));
            renderer_.render(world_.sample_at(t).scene, rad_, labels_on_ && j == n / 2 ? &labels_ : nullptr);
            for (int i = 0; i < grid; ++i) {
                acc_.r[i] += rad_.r[i];
                acc_.g[i] += rad_.g[i];
                acc_.b[i] += rad_.b[i];
            }
        }
        const float inv = 1.0f / static_cast<float>(n);
        for (int i = 0; i < grid; ++i) {
            acc_.r[i] *= inv;
            acc_.g[i] *= inv;
            acc_.b[i] *= inv;
        }
        finish(acc_, k, t_mid, cached_);
    }
    cached_index_ = k;
    out = cached_;
    return CaptureStatus::ok;
}

void SimCamera::render_scene(const SceneState& s, std::int64_t frame_index, Micros t_us,
                             CameraFrame& out, LabelImage* labels) {
    render_fused(s, frame_index, t_us, out, labels);
}

void SimCamera::stamp(std::int64_t frame_index, Micros t_us, CameraFrame& out) {
    ++frames_rendered_;
    out.image.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    out.t_capture_us = t_us;
    out.sequence = static_cast<std::uint32_t>(frame_index);
}

SimCamera::Exposure SimCamera::exposure(std::int64_t frame_index, Micros t_us) {
    Exposure x;
    x.gain = static_cast<float>(gain_at(t_us)) * 4095.0f;
    x.mat_gain = static_cast<float>(gain_at(t_us) / mat_step_);
    // The same seed and frame number give the same windows, hence the same pixels.
    const std::uint64_t h = mix_seed(cfg_.seed, static_cast<std::uint64_t>(frame_index));
    x.noise_at[0] = static_cast<std::uint32_t>(h & (kNoiseOffsets - 1));
    x.noise_at[1] = static_cast<std::uint32_t>((h >> 32) & (kNoiseOffsets - 1));
    return x;
}

void SimCamera::render_fused(const SceneState& s, std::int64_t frame_index, Micros t_us,
                             CameraFrame& out, LabelImage* labels) {
    stamp(frame_index, t_us, out);
    const Exposure x = exposure(frame_index, t_us);
    const Renderer::Plan p = renderer_.plan(s);
    const int GW = renderer_.grid_width(), GH = renderer_.grid_height();
    if (labels) labels->set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    alignas(16) float r[vision::kCaptureWidth], g[vision::kCaptureWidth], b[vision::kCaptureWidth];
    alignas(16) float e[vision::kCaptureWidth];
    alignas(16) std::int32_t m[vision::kCaptureWidth];
    std::uint8_t lab[vision::kCaptureWidth];
    for (int v = 0; v < GH; ++v) {
        MaterialRow fr;
        fr.e = e;
        fr.m = m;
        fr.groups = renderer_.render_row(p, v, r, g, b, labels ? lab : nullptr, e, m);
        sensor_row(r, g, b, v, x, out, fr);
        if (!labels) continue;
        if (renderer_.scale() == 1) {
            std::memcpy(labels->row(v), lab, static_cast<std::size_t>(GW));
        } else {
            double_labels(lab, GW, labels->row(2 * v));
            std::memcpy(labels->row(2 * v + 1), labels->row(2 * v), static_cast<std::size_t>(2 * GW));
        }
    }
}

void SimCamera::finish(const Radiance& rad, std::int64_t frame_index, Micros t_us,
                       CameraFrame& out) {
    stamp(frame_index, t_us, out);
    const Exposure x = exposure(frame_index, t_us);
    const int GW = renderer_.grid_width(), GH = renderer_.grid_height();
    for (int v = 0; v < GH; ++v)
        sensor_row(rad.r.data() + v * GW, rad.g.data() + v * GW, rad.b.data() + v * GW, v, x, out, MaterialRow());
}

namespace {

// Scalar models of the 16-bit lane operations, for the portable path.
inline int sat16(int x) { return x < -32768 ? -32768 : x > 32767 ? 32767 : x; }
inline int mulhs(int a, int k) { return (a * k) >> 16; }  // pmulhw (arithmetic shift = floor)
inline int mulhu(int a, int k) {                           // pmulhuw
    return static_cast<int>((static_cast<std::uint32_t>(a & 0xFFFF) * static_cast<std::uint32_t>(k)) >> 16);
}
inline int avg_up(int a, int b) { return (a + b + 1) >> 1; }  // pavgw on offset-binary lanes
inline std::uint8_t to_dn8(int q) {  // packus((q + 2^(kQ-1)) >> kQ)
    const int x = sat16(q + (1 << (kQ - 1))) >> kQ;
    return static_cast<std::uint8_t>(x < 0 ? 0 : x > 255 ? 255 : x);
}

// Linear levels of four grid pixels -> table indices (clamped both ways: a lens posed outside
// the field sees nonsense, never out of the table).
inline i4 level_index(const float* rad, f4 gv) {
    const f4 lin = vec::vmin(vec::vmax(vec::load(rad) * gv, f4{} + 0.0f), f4{} + 4095.0f);
    return __builtin_convertvector(lin + 0.5f, i4);
}

// Light of four grid pixels times gain x vignetting / table step, and their materials ->
// material table rows.
inline i4 mat_index(const float* e, const std::int32_t* m, f4 gf) {
    const f4 x = vec::vmin(vec::vmax(vec::load(e) * gf, f4{} + 0.0f), f4{} + static_cast<float>(kMatLevels - 1));
    i4 k;
    std::memcpy(&k, m, sizeof k);
    return __builtin_convertvector(x, i4) + k * kMatLevels;
}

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

// The same integers as sensor_row(), one lane at a time (targets without SSE2, and the test
// that the two agree).
void SimCamera::sensor_row_portable(const float* R, const float* G, const float* B, int v,
                                    const Exposure& x, CameraFrame& out, MaterialRow fr) const {
    const int GW = renderer_.grid_width(), S = renderer_.scale();
    const int base = v * GW, P = GW * renderer_.grid_height();
    const float* const vig = vignette_.data() + base;
    const NoiseTables& nt = noise_tables();
    const std::int16_t* const n1 = nt.t[0] + x.noise_at[0] + base;
    const std::int16_t* const n2 = nt.t[1] + x.noise_at[1] + base;
    const float* const rad[3] = {R, G, B};
    alignas(16) std::int16_t q[3][vision::kCaptureWidth];
    for (int u = 0; u < GW; u += 4) {
        const f4 gv = x.gain * vec::load(vig + u);
        // Groups of eight without a ball pixel take the material tables, as in the vector path.
        const bool table = (fr.groups >> (u / 8)) & 1;
        const i4 fidx = table ? mat_index(fr.e + u, fr.m + u, x.mat_gain * vec::load(vig + u)) : i4{};
        for (int c = 0; c < 3; ++c) {
            const i4 idx = level_index(rad[c] + u, gv);
            for (int k = 0; k < 4; ++k) {
                const std::int32_t t = table ? mat_lut_[4 * fidx[k] + c] : level_lut_[idx[k]];
                const int w = static_cast<std::int16_t>(n1[c * P + u + k] + n2[c * P + u + k]);
                const int d = (t & 0xFFFF) * (1 << (kMaddBits - kLutDnBits)) + (t >> 16) * w;
                const int qq = sat16((d + (1 << (kMaddBits - kQ - 1))) >> (kMaddBits - kQ));
                q[c][u + k] = static_cast<std::int16_t>(std::min(std::max(qq, kQLo), kQHi));
            }
        }
    }
    std::uint8_t px[3][vision::kCaptureWidth];
    if (!cfg_.yuyv_chroma) {
        for (int c = 0; c < 3; ++c)
            for (int u = 0; u < GW; ++u) px[c][u] = to_dn8(q[c][u]);
    } else {
        std::int16_t y[vision::kCaptureWidth], cb[vision::kCaptureWidth / 2 + 1], cr[vision::kCaptureWidth / 2 + 1];
        for (int u = 0; u < GW; ++u) {
            const int s = static_cast<std::int16_t>(mulhu(q[0][u] + kYBias, kYr) + mulhu(q[1][u] + kYBias, kYg) +
                                                    mulhu(q[2][u] + kYBias, kYb));
            y[u] = static_cast<std::int16_t>(s - kYBias + 1);
        }
        const int J = GW / 2;
        for (int j = 0; j < J; ++j) {
            const int u = 2 * j;
            const int sb = (q[2][u] - y[u]) * kCb + (q[2][u + 1] - y[u + 1]) * kCb;
            const int sr = (q[0][u] - y[u]) * kCr + (q[0][u + 1] - y[u + 1]) * kCr;
            cb[j] = static_cast<std::int16_t>(sat16((sb + (1 << 14)) >> 15));
            cr[j] = static_cast<std::int16_t>(sat16((sr + (1 << 14)) >> 15));
        }
        cb[J] = cb[J - 1];
        cr[J] = cr[J - 1];
        for (int u = 0; u < GW; ++u) {
            const int j = u / 2;
            const int b = u % 2 == 0 ? cb[j] : avg_up(cb[j], cb[j + 1]);
            const int r = u % 2 == 0 ? cr[j] : avg_up(cr[j], cr[j + 1]);
            const int yy = y[u];
            px[0][u] = to_dn8(sat16(yy + sat16(r + mulhs(r, kRcr))));
            px[1][u] = to_dn8(sat16(sat16(yy - mulhs(b, kGcb)) - static_cast<std::int16_t>(r - mulhs(r, kGcr))));
            px[2][u] = to_dn8(sat16(yy + sat16(sat16(b + b) - mulhs(b, kBcb))));
        }
    }
    for (int vv = S * v; vv < S * (v + 1); ++vv) {
        vision::Rgb8* row = out.image.row(vv);
        for (int u = 0; u < GW; ++u)
            for (int k = 0; k < S; ++k) row[S * u + k] = vision::Rgb8{px[0][u], px[1][u], px[2][u]};
    }
}

void downsample_labels(const LabelImage& in, WorkLabelImage& out) {
    out.set_size(in.width / 2, in.height / 2);
    for (int v = 0; v < out.height; ++v)
        for (int u = 0; u < out.width; ++u) {
            const std::uint8_t q[4] = {in.at(2 * u, 2 * v), in.at(2 * u + 1, 2 * v),
                                       in.at(2 * u, 2 * v + 1), in.at(2 * u + 1, 2 * v + 1)};
            std::uint8_t m = 0;
            for (int bit = 0; bit < 8; ++bit) {
                int n = 0;
                for (std::uint8_t x : q) n += (x >> bit) & 1;
                if (n >= 2) m |= static_cast<std::uint8_t>(1u << bit);
            }
            out.at(u, v) = m;
        }
}

}  // namespace hal::sim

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

}  // namespace hal::sim
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
