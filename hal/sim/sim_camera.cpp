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

// Clamp in float (branch-free min/max), then round half up: no libm call, no branches.
std::uint8_t to_u8(float v) {
    v = std::min(std::max(v, 0.0f), 255.0f);
    return static_cast<std::uint8_t>(static_cast<int>(v + 0.5f));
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
    float dn[3][vision::kCaptureWidth];
    auto index = [](float x) {
        const int i = static_cast<int>(x + 0.5f);
        return i > 4095 ? 4095 : i;
    };
    for (int v = 0; v < GH; ++v) {
        vision::Rgb8* row = grid_row;  // local: byte stores to the frame would alias everything
        const int base = v * GW;
        if (!noise && !yuyv) {
            for (int u = 0; u < GW; ++u) {
                const float g = gain * vig[base + u];
                row[u] = vision::Rgb8{gu8[index(R[base + u] * g)], gu8[index(G[base + u] * g)],
                                      gu8[index(B[base + u] * g)]};
            }
        } else {
            for (int u = 0; u < GW; ++u) {
                const float g = gain * vig[base + u];
                const int ir = index(R[base + u] * g), ig = index(G[base + u] * g), ib = index(B[base + u] * g);
                dn[0][u] = gdn[ir];
                dn[1][u] = gdn[ig];
                dn[2][u] = gdn[ib];
                if (noise) {
                    st ^= st << 13;
                    st ^= st >> 7;
                    st ^= st << 17;
                    dn[0][u] += sig[ir] * gss[(st >> 4) & 4095];
                    dn[1][u] += sig[ig] * gss[(st >> 16) & 4095];
                    dn[2][u] += sig[ib] * gss[(st >> 28) & 4095];
                }
            }
            if (!yuyv) {
                for (int u = 0; u < GW; ++u) row[u] = vision::Rgb8{to_u8(dn[0][u]), to_u8(dn[1][u]), to_u8(dn[2][u])};
            } else {
                // YUYV 4:2:2: one Cb/Cr per pixel pair; the odd pixel interpolates toward the
                // next pair, as a grabber's upsampling does.
                float y[vision::kCaptureWidth], cb[vision::kCaptureWidth / 2], cr[vision::kCaptureWidth / 2];
                for (int u = 0; u < GW; ++u) y[u] = 0.299f * dn[0][u] + 0.587f * dn[1][u] + 0.114f * dn[2][u];
                for (int j = 0; j < GW / 2; ++j) {
                    cb[j] = 0.282f * ((dn[2][2 * j] - y[2 * j]) + (dn[2][2 * j + 1] - y[2 * j + 1]));
                    cr[j] = 0.3565f * ((dn[0][2 * j] - y[2 * j]) + (dn[0][2 * j + 1] - y[2 * j + 1]));
                }
                for (int u = 0; u < GW; ++u) {
                    const int j = u / 2;
                    float b = cb[j], r = cr[j];
                    if ((u & 1) && j + 1 < GW / 2) {
                        b = 0.5f * (cb[j] + cb[j + 1]);
                        r = 0.5f * (cr[j] + cr[j + 1]);
                    }
                    row[u] = vision::Rgb8{to_u8(y[u] + 1.403f * r), to_u8(y[u] - 0.344f * b - 0.714f * r),
                                          to_u8(y[u] + 1.773f * b)};
                }
            }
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
