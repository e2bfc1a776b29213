// Simulated camera: frame clock and latency over the World's history, motion blur, lighting
// gain and drift, vignetting and the sensor's tables (built once); the sensor chain itself (gain,
// vignetting, gamma, noise, YUYV chroma) runs row by row in sim_sensor.cpp and
// sim_sensor_avx512.cpp.
#include "hal/sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/rng.hpp"
#include "hal/sim/sensor_chain.hpp"

namespace hal::sim {
using namespace sensor;
namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
    return q;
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
