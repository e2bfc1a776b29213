// Simulated camera: frame clock and latency over the World's history, then the sensor chain
// (gain, vignetting, gamma, noise, YUYV chroma) on the rendered radiance.
#include "hal/sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/rng.hpp"

namespace hal::sim {
namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
    return q;
}

// GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, plain code elsewhere.
typedef float v4f __attribute__((vector_size(16)));
typedef int v4i __attribute__((vector_size(16)));
static_assert(vision::kCaptureWidth % 16 == 0, "rows run 8 pixels at a time, at scale 1 and 2");

v4f load4(const float* p) {
    v4f x;
    std::memcpy(&x, p, sizeof x);
    return x;
}
template <class V, class T> void store4(T* p, V x) { std::memcpy(p, &x, sizeof x); }

// Linear level x 4095 -> table index, rounded half up, clamped at the top.
v4i lut_index(v4f x) {
    const v4i i = __builtin_convertvector(x + 0.5f, v4i);
    return i > 4095 ? 4095 : i;
}

// Clamp to 0..255 in float, then round half up (as an int 0..255).
v4i to_u8x4(v4f x) {
    x = x < 0.0f ? 0.0f : x;
    x = 255.0f < x ? 255.0f : x;
    return __builtin_convertvector(x + 0.5f, v4i);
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
        gamma_u8_[i] = static_cast<std::uint8_t>(std::lround(255.0 * srgb));
        sigma_dn_[i] = static_cast<float>(std::sqrt(cfg.read_noise_dn * cfg.read_noise_dn +
                                                    cfg.shot_noise_dn * 255.0 * srgb));
    }
    Rng g(mix_seed(cfg.seed, 0xC0FFEE));
    for (float& x : gauss_) x = static_cast<float>(g.normal());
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
        renderer_.render(world_.sample_at(t_mid).scene, rad_, &labels_);
        finish(rad_, k, t_mid, cached_);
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
    renderer_.render(s, rad_, labels);
    finish(rad_, frame_index, t_us, out);
}

void SimCamera::finish(const Radiance& rad, std::int64_t frame_index, Micros t_us,
                       CameraFrame& out) {
    ++frames_rendered_;
    const int GW = renderer_.grid_width(), GH = renderer_.grid_height(), S = renderer_.scale();
    out.image.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    out.t_capture_us = t_us;
    out.sequence = static_cast<std::uint32_t>(frame_index);
    const float gain = static_cast<float>(gain_at(t_us)) * 4095.0f;
    // Per-frame noise stream: the same seed and frame number give the same pixels.
    std::uint64_t st = mix_seed(cfg_.seed, static_cast<std::uint64_t>(frame_index)) | 1u;
    const bool noise = cfg_.noise, yuyv = cfg_.yuyv_chroma;
    const float* R = rad.r.data();
    const float* G = rad.g.data();
    const float* B = rad.b.data();
    vision::Rgb8 grid_row[vision::kCaptureWidth];
    const float* const vig = vignette_.data();
    const float* const gdn = gamma_dn_;
    const std::uint8_t* const gu8 = gamma_u8_;
    const float* const sig = sigma_dn_;
    const float* const gss = gauss_;
    // Row buffers: the arithmetic runs four pixels at a time in vector registers, only the
    // table look-ups and the noise generator (a serial chain) stay scalar. Every float
    // operation is the one the scalar chain did, in the same order, so the bits are the same.
    alignas(16) float dn[3][vision::kCaptureWidth];
    alignas(16) int idx[3][vision::kCaptureWidth];
    alignas(16) int q[3][vision::kCaptureWidth];
    for (int v = 0; v < GH; ++v) {
        vision::Rgb8* row = grid_row;  // local: byte stores to the frame would alias everything
        const int base = v * GW;
        for (int u = 0; u < GW; u += 4) {
            const v4f g = gain * load4(vig + base + u);
            store4(idx[0] + u, lut_index(load4(R + base + u) * g));
            store4(idx[1] + u, lut_index(load4(G + base + u) * g));
            store4(idx[2] + u, lut_index(load4(B + base + u) * g));
        }
        if (!noise && !yuyv) {
            for (int u = 0; u < GW; ++u) row[u] = vision::Rgb8{gu8[idx[0][u]], gu8[idx[1][u]], gu8[idx[2][u]]};
        } else {
            if (noise) {
                for (int u = 0; u < GW; ++u) {
                    st ^= st << 13;
                    st ^= st >> 7;
                    st ^= st << 17;
                    const int ir = idx[0][u], ig = idx[1][u], ib = idx[2][u];
                    dn[0][u] = gdn[ir] + sig[ir] * gss[(st >> 4) & 4095];
                    dn[1][u] = gdn[ig] + sig[ig] * gss[(st >> 16) & 4095];
                    dn[2][u] = gdn[ib] + sig[ib] * gss[(st >> 28) & 4095];
                }
            } else {
                for (int u = 0; u < GW; ++u) {
                    dn[0][u] = gdn[idx[0][u]];
                    dn[1][u] = gdn[idx[1][u]];
                    dn[2][u] = gdn[idx[2][u]];
                }
            }
            if (!yuyv) {
                for (int u = 0; u < GW; u += 4)
                    for (int c = 0; c < 3; ++c) store4(q[c] + u, to_u8x4(load4(dn[c] + u)));
            } else {
                // YUYV 4:2:2: one Cb/Cr per pixel pair; the odd pixel interpolates toward the
                // next pair, as a grabber's upsampling does.
                alignas(16) float y[vision::kCaptureWidth];
                alignas(16) float cb[vision::kCaptureWidth / 2 + 4], cr[vision::kCaptureWidth / 2 + 4];
                alignas(16) float bf[vision::kCaptureWidth], rf[vision::kCaptureWidth];
                for (int u = 0; u < GW; u += 8) {
                    const v4f r0 = load4(dn[0] + u), r1 = load4(dn[0] + u + 4);
                    const v4f g0 = load4(dn[1] + u), g1 = load4(dn[1] + u + 4);
                    const v4f b0 = load4(dn[2] + u), b1 = load4(dn[2] + u + 4);
                    const v4f y0 = 0.299f * r0 + 0.587f * g0 + 0.114f * b0;
                    const v4f y1 = 0.299f * r1 + 0.587f * g1 + 0.114f * b1;
                    store4(y + u, y0);
                    store4(y + u + 4, y1);
                    const v4i ev = {0, 2, 4, 6}, od = {1, 3, 5, 7};
                    const v4f db0 = b0 - y0, db1 = b1 - y1, dr0 = r0 - y0, dr1 = r1 - y1;
                    store4(cb + u / 2, 0.282f * (__builtin_shuffle(db0, db1, ev) + __builtin_shuffle(db0, db1, od)));
                    store4(cr + u / 2, 0.3565f * (__builtin_shuffle(dr0, dr1, ev) + __builtin_shuffle(dr0, dr1, od)));
                }
                const int J = GW / 2;
                for (int j = J; j < J + 4; ++j) cb[j] = cr[j] = 0.0f;  // read, never used
                const v4i first = {0, 4, 1, 5}, second = {2, 6, 3, 7};
                for (int j = 0; j < J; j += 4) {
                    const v4f b = load4(cb + j), r = load4(cr + j);
                    const v4f bo = 0.5f * (b + load4(cb + j + 1)), ro = 0.5f * (r + load4(cr + j + 1));
                    store4(bf + 2 * j, __builtin_shuffle(b, bo, first));
                    store4(bf + 2 * j + 4, __builtin_shuffle(b, bo, second));
                    store4(rf + 2 * j, __builtin_shuffle(r, ro, first));
                    store4(rf + 2 * j + 4, __builtin_shuffle(r, ro, second));
                }
                // The last pair has no successor and keeps its own chroma.
                bf[GW - 1] = cb[J - 1];
                rf[GW - 1] = cr[J - 1];
                for (int u = 0; u < GW; u += 4) {
                    const v4f yy = load4(y + u), b = load4(bf + u), r = load4(rf + u);
                    store4(q[0] + u, to_u8x4(yy + 1.403f * r));
                    store4(q[1] + u, to_u8x4(yy - 0.344f * b - 0.714f * r));
                    store4(q[2] + u, to_u8x4(yy + 1.773f * b));
                }
            }
            for (int u = 0; u < GW; ++u)
                row[u] = vision::Rgb8{static_cast<std::uint8_t>(q[0][u]), static_cast<std::uint8_t>(q[1][u]),
                                      static_cast<std::uint8_t>(q[2][u])};
        }
        if (S == 1) {
            std::memcpy(out.image.row(v), grid_row, sizeof(vision::Rgb8) * vision::kCaptureWidth);
        } else {
            vision::Rgb8* a = out.image.row(2 * v);
            vision::Rgb8* b = out.image.row(2 * v + 1);
            for (int u = 0; u < GW; ++u) a[2 * u] = a[2 * u + 1] = row[u];
            std::memcpy(b, a, sizeof(vision::Rgb8) * vision::kCaptureWidth);
        }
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
