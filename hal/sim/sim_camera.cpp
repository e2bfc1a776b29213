// Simulated camera: frame clock and latency over the World's history, then the sensor chain
// (gain, vignetting, gamma, noise, YUYV chroma) on the rendered radiance.
#include "hal/sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/rng.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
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
typedef std::int16_t s8 __attribute__((vector_size(16)));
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
const NoiseTables& noise_tables() {
    static const NoiseTables tables;  // built once (~0.5 MB, ~5 ms), shared by every camera
    return tables;
}

// Clamp to 0..255 in float, then round half up (as an int 0..255).
i4 to_u8x4(f4 x) {
    x = vec::vmin(vec::vmax(x, f4{} + 0.0f), f4{} + 255.0f);
    return __builtin_convertvector(x + 0.5f, i4);
}

// Pixels 0x00BBGGRR (n a multiple of 4) -> n packed 3-byte pixels at dst.
void write_rgb(const std::uint32_t* px, int n, std::uint8_t* dst) {
#if defined(__SSE2__)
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
#else
    for (int u = 0; u < n; ++u) {
        dst[3 * u] = static_cast<std::uint8_t>(px[u]);
        dst[3 * u + 1] = static_cast<std::uint8_t>(px[u] >> 8);
        dst[3 * u + 2] = static_cast<std::uint8_t>(px[u] >> 16);
    }
#endif
}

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
    for (int i = 0; i < 4096; ++i) {
        const double c = i / 4095.0;
        const double srgb = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
        gamma_dn_[i] = static_cast<float>(255.0 * srgb);
    }
    const double var_sum = noise_tables().var_sum;
    noise_var_a_ = static_cast<float>(cfg.read_noise_dn * cfg.read_noise_dn / var_sum);
    noise_var_b_ = static_cast<float>(cfg.shot_noise_dn / var_sum);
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
        render_fused(world_.sample_at(t_mid).scene, k, t_mid, cached_, &labels_);
    } else {
        // Average sub-frames across the exposure; labels are those of the middle instant.
        const int grid = renderer_.grid_width() * renderer_.grid_height();
        std::fill(acc_.r.begin(), acc_.r.end(), 0.0f);
        std::fill(acc_.g.begin(), acc_.g.end(), 0.0f);
        std::fill(acc_.b.begin(), acc_.b.end(), 0.0f);
        for (int j = 0; j < n; ++j) {
            const Micros t = t_mid + (cfg_.exposure_us * (2 * j - (n - 1))) / (2 * (n - 1));
            renderer_.render(world_.sample_at(t).scene, rad_, j == n / 2 ? &labels_ : nullptr);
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
    std::uint8_t lab[vision::kCaptureWidth];
    for (int v = 0; v < GH; ++v) {
        renderer_.render_row(p, v, r, g, b, lab);
        sensor_row(r, g, b, v, x, out);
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
        sensor_row(rad.r.data() + v * GW, rad.g.data() + v * GW, rad.b.data() + v * GW, v, x, out);
}

void SimCamera::sensor_row(const float* R, const float* G, const float* B, int v, const Exposure& x,
                           CameraFrame& out) const {
    const int GW = renderer_.grid_width(), S = renderer_.scale();
    const int base = v * GW, P = GW * renderer_.grid_height();
    const bool noise = cfg_.noise, yuyv = cfg_.yuyv_chroma;
    const float* const vig = vignette_.data();
    const float* const gdn = gamma_dn_;
    const float va = noise_var_a_, vb = noise_var_b_;
    // DN per channel: gain x vignetting, the gamma table, then noise of the DN's std.
    alignas(16) float dn[3][vision::kCaptureWidth];
    const NoiseTables& nt = noise_tables();
    const std::int16_t* const n1 = nt.t[0] + x.noise_at[0] + base;
    const std::int16_t* const n2 = nt.t[1] + x.noise_at[1] + base;
    auto level = [&](const float* rad, int u, f4 gv) __attribute__((always_inline)) {
        // Clamped both ways: a lens posed outside the field sees nonsense, never out of the table.
        const f4 lin = vec::vmin(vec::vmax(vec::load(rad + u) * gv, f4{} + 0.0f), f4{} + 4095.0f);
        return vec::gather(gdn, __builtin_convertvector(lin + 0.5f, i4));
    };
    auto add_noise = [&](float* d, int at, int u) __attribute__((always_inline)) {
        s8 a, b;
        std::memcpy(&a, n1 + at + u, sizeof a);
        std::memcpy(&b, n2 + at + u, sizeof b);
        // Eight 16-bit sums; the even ones go to pixels u..u+3, the odd ones to u+4..u+7.
        const i4 w = reinterpret_cast<i4>(a + b);
        const f4 d0 = vec::load(d + u), d1 = vec::load(d + u + 4);
        vec::store(d + u, d0 + vec::vsqrt(va + vb * d0) * __builtin_convertvector((w << 16) >> 16, f4));
        vec::store(d + u + 4, d1 + vec::vsqrt(va + vb * d1) * __builtin_convertvector(w >> 16, f4));
    };
    for (int u = 0; u < GW; u += 4) {
        const f4 gv = x.gain * vec::load(vig + base + u);
        vec::store(dn[0] + u, level(R, u, gv));
        vec::store(dn[1] + u, level(G, u, gv));
        vec::store(dn[2] + u, level(B, u, gv));
    }
    if (noise) {
        for (int u = 0; u < GW; u += 8) {
            add_noise(dn[0], 0, u);
            add_noise(dn[1], P, u);
            add_noise(dn[2], 2 * P, u);
        }
    }
    alignas(16) std::uint32_t rgb[vision::kCaptureWidth];
    auto pack = [&](int u, f4 r, f4 g, f4 b) {
        vec::store(rgb + u, to_u8x4(r) | (to_u8x4(g) << 8) | (to_u8x4(b) << 16));
    };
    if (!yuyv) {
        for (int u = 0; u < GW; u += 4) pack(u, vec::load(dn[0] + u), vec::load(dn[1] + u), vec::load(dn[2] + u));
    } else {
        // YUYV 4:2:2: one Cb/Cr per pixel pair; the odd pixel interpolates toward the next
        // pair, as a grabber's upsampling does.
        alignas(16) float y[vision::kCaptureWidth];
        alignas(16) float cb[vision::kCaptureWidth / 2 + 4], cr[vision::kCaptureWidth / 2 + 4];
        for (int u = 0; u < GW; u += 8) {
            const f4 r0 = vec::load(dn[0] + u), r1 = vec::load(dn[0] + u + 4);
            const f4 g0 = vec::load(dn[1] + u), g1 = vec::load(dn[1] + u + 4);
            const f4 b0 = vec::load(dn[2] + u), b1 = vec::load(dn[2] + u + 4);
            const f4 y0 = 0.299f * r0 + 0.587f * g0 + 0.114f * b0;
            const f4 y1 = 0.299f * r1 + 0.587f * g1 + 0.114f * b1;
            vec::store(y + u, y0);
            vec::store(y + u + 4, y1);
            const i4 ev = {0, 2, 4, 6}, od = {1, 3, 5, 7};
            const f4 db0 = b0 - y0, db1 = b1 - y1, dr0 = r0 - y0, dr1 = r1 - y1;
            vec::store(cb + u / 2, 0.282f * (__builtin_shuffle(db0, db1, ev) + __builtin_shuffle(db0, db1, od)));
            vec::store(cr + u / 2, 0.3565f * (__builtin_shuffle(dr0, dr1, ev) + __builtin_shuffle(dr0, dr1, od)));
        }
        const int J = GW / 2;
        // The last pair has no successor and keeps its own chroma.
        cb[J] = cb[J - 1];
        cr[J] = cr[J - 1];
        for (int j = J + 1; j < J + 4; ++j) cb[j] = cr[j] = 0.0f;  // read, never used
        const i4 first = {0, 4, 1, 5}, second = {2, 6, 3, 7};
        for (int j = 0; j < J; j += 4) {
            const f4 b = vec::load(cb + j), r = vec::load(cr + j);
            const f4 bo = 0.5f * (b + vec::load(cb + j + 1)), ro = 0.5f * (r + vec::load(cr + j + 1));
            auto out4 = [&](int u, f4 bb, f4 rr) {
                const f4 yy = vec::load(y + u);
                pack(u, yy + 1.403f * rr, yy - 0.344f * bb - 0.714f * rr, yy + 1.773f * bb);
            };
            out4(2 * j, __builtin_shuffle(b, bo, first), __builtin_shuffle(r, ro, first));
            out4(2 * j + 4, __builtin_shuffle(b, bo, second), __builtin_shuffle(r, ro, second));
        }
    }
    auto* dst = reinterpret_cast<std::uint8_t*>(out.image.row(S * v));
    static_assert(sizeof(vision::Rgb8) == 3, "packed RGB");
    if (S == 1) {
        write_rgb(rgb, GW, dst);
    } else {
        // Each grid pixel twice, in both rows of its block.
        alignas(16) std::uint32_t twice[vision::kCaptureWidth];
        for (int u = 0; u < GW; u += 4) {
            const i4 q = reinterpret_cast<const i4&>(rgb[u]);
            vec::store(twice + 2 * u, __builtin_shuffle(q, i4{0, 0, 1, 1}));
            vec::store(twice + 2 * u + 4, __builtin_shuffle(q, i4{2, 2, 3, 3}));
        }
        write_rgb(twice, 2 * GW, dst);
        std::memcpy(out.image.row(2 * v + 1), dst, sizeof(vision::Rgb8) * vision::kCaptureWidth);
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
