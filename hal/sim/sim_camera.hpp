// Simulated EVI-D30 + NTSC grabber: renders the World as the camera saw it (frame clock,
// latency, exposure) and applies lighting gain and drift, vignetting, noise and 4:2:2 chroma.
#pragma once
#include <cstdint>
#include <vector>

#include "hal/frame_source.hpp"
#include "hal/sim/config.hpp"
#include "hal/sim/render.hpp"
#include "hal/sim/world.hpp"

namespace hal::sim {

class SimCamera final : public FrameSource {
public:
    // Throws std::invalid_argument (init time only) on settings check_config() rejects.
    SimCamera(World& world, const CameraSimConfig& cfg);

    // Advances the world to now_us, then delivers the newest frame whose mid-exposure time plus
    // latency is <= now_us (the same frame again, same sequence, when no newer one exists yet).
    CaptureStatus capture(CameraFrame& out, Micros now_us) override;

    // Ground truth of the last frame delivered: one label per capture pixel (all 0 while
    // labels are off).
    const LabelImage& labels() const { return labels_; }
    // Whether capture() also makes the label image (default on, for tools and tests). The
    // firmware never reads it, so it turns it off; the frames are the same either way.
    void set_labels(bool on);
    bool labels_on() const { return labels_on_; }
    std::uint32_t frames_rendered() const { return frames_rendered_; }

    // Renders one instant with the effects of frame number frame_index at time t_us (no blur);
    // for tools and tests that pose the scene themselves.
    void render_scene(const SceneState& s, std::int64_t frame_index, Micros t_us,
                      CameraFrame& out, LabelImage* labels);
    // Lighting gain in effect at t_us (gain times drift).
    double gain_at(Micros t_us) const;
    const Renderer& renderer() const { return renderer_; }
    // Tests: run the portable (plain C++) sensor chain instead of the SSE2 one; both compute
    // the same integers, so the frames must be identical.
    void use_portable_sensor_chain(bool on) { portable_ = on; }
    // Tests: pack the bytes the SSE2 way even where SSSE3 byte shuffles exist (same bytes).
    void use_sse2_packing(bool on) { pack_sse2_ = on; }
    // Tests: the 16-lane AVX-512 renderer rows and sensor rows where the CPU has AVX-512
    // (default) or the SSE2/SSSE3 ones; the AVX-512 sensor rows pack bytes with VBMI byte
    // permutes where the CPU has them (default) or with SSSE3 shuffles. Asking for what the
    // CPU lacks is a no-op. Every combination gives the same bytes.
    void use_avx512(bool render, bool sensor, bool vbmi = true);
    static bool cpu_has_avx512() { return Renderer::cpu_has_avx512(); }
    static bool cpu_has_vbmi();

private:
    static const CameraSimConfig& checked(const World& world, const CameraSimConfig& cfg);
    // Per-frame constants of the sensor chain.
    struct Exposure {
        float gain;                // gain x drift x 4095 (linear level -> table index)
        float mat_gain;          // gain x drift / material table step (light -> index)
        std::uint32_t noise_at[2]; // where this frame's window starts in each noise table
    };
    Exposure exposure(std::int64_t frame_index, Micros t_us);
    // Sensor chain of grid row v (grid_width() values per channel) into the frame.
    // Material groups of a row: for each group of 8 grid pixels whose bit is set, light e and
    // material m stand for r, g, b, through the material table.
    struct MaterialRow {
        const float* e = nullptr;
        const std::int32_t* m = nullptr;
        std::uint32_t groups = 0;
    };
    void sensor_row(const float* r, const float* g, const float* b, int v, const Exposure& x,
                    CameraFrame& out, MaterialRow fr) const;
    void sensor_row_avx512(const float* r, const float* g, const float* b, int v, const Exposure& x,
                           CameraFrame& out, MaterialRow fr) const;
    void sensor_row_portable(const float* r, const float* g, const float* b, int v,
                             const Exposure& x, CameraFrame& out, MaterialRow fr) const;
    void stamp(std::int64_t frame_index, Micros t_us, CameraFrame& out);
    // Renders the instant s and runs the sensor chain row by row (the row stays in cache).
    void render_fused(const SceneState& s, std::int64_t frame_index, Micros t_us, CameraFrame& out,
                      LabelImage* labels);
    void finish(const Radiance& rad, std::int64_t frame_index, Micros t_us, CameraFrame& out);

    World& world_;
    CameraSimConfig cfg_;
    Renderer renderer_;
    Radiance rad_, acc_;
    std::vector<float> vignette_;
    // Linear level 0..4095 -> sRGB DN x 128 (low 16 bits) and the noise std at that DN
    // (high 16 bits, in units that make std x noise-table sum come out in DN x 2^20).
    std::int32_t level_lut_[4096];
    // Per material (Renderer::kMat*): light x gain x vignetting (kMatLevels steps up to the
    // largest the config can give) -> the level table's words for R, G, B (and a pad word): one
    // 16-byte load per pixel instead of three look-ups.
    std::vector<std::int32_t> mat_lut_;
    double mat_step_ = 1;  // light x gain x vignetting per table entry
    bool portable_ = false;
    bool pack_sse2_ = false;
    bool avx512_sensor_ = false;
    bool vbmi_packing_ = false;
    bool labels_on_ = true;
    double drift_period_s_[3], drift_phase_[3];
    CameraFrame cached_;
    LabelImage labels_;
    std::int64_t cached_index_ = INT64_MIN;
    std::int64_t counter_ = 0;
    std::uint32_t frames_rendered_ = 0;
};

// Majority (>= 2 of 4) of each label bit over 2 x 2 blocks: ground truth at the 80 x 60 work size.
using WorkLabelImage = vision::Image<std::uint8_t, vision::kWorkWidth, vision::kWorkHeight>;
void downsample_labels(const LabelImage& in, WorkLabelImage& out);

}  // namespace hal::sim
