// The vision layer's one entry point: capture in, Percept out, every cycle, nothing allocated
// after init. The stages are callable one by one so the executive can time them.
#pragma once
#include <cstdint>

#include "vision/alife.hpp"
#include "vision/classifiers.hpp"
#include "vision/features.hpp"
#include "vision/geometry.hpp"
#include "vision/image.hpp"
#include "vision/percept.hpp"
#include "vision/regions.hpp"
#include "vision/vision_config.hpp"
#include "vision/wall_profile.hpp"

namespace vision {

class Pipeline {
public:
    // The work image may be up to 160x120 (e.g. resize_factor 1 at capture size).
    static constexpr int kMaxWorkW = 160;
    static constexpr int kMaxWorkH = 120;
    static constexpr int kMaxRuns = 4800;     // every pixel of 80x60 its own run; W*H/4 at 160x120
    static constexpr int kMaxRegions = 512;

    Pipeline() = default;
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    // false with a message (static string) when the configuration cannot work.
    bool init(const VisionConfig& cfg, const char** error = nullptr);

    // classify + segment.
    void process(View<const Rgb8> capture, std::int64_t t_us, Percept& out) {
        classify(capture);
        segment(t_us, out);
    }

    // Stage 1: resize, RGB -> HUV, pixel classification -> class_map(). A capture whose size
    // does not divide into the work capacity gives an empty map and counts in bad_frames().
    bool classify(View<const Rgb8> capture);
    // Stage 2: regions of the class map, object filtering, line features, geometry.
    void segment(std::int64_t t_us, Percept& out);

    // Finer stages (classify() = resize + convert + classify_pixels).
    bool resize(View<const Rgb8> capture);
    void convert();
    void classify_pixels();

    View<const Rgb8> work_rgb() const { return view(work_rgb_); }
    View<const Huv8> work_huv() const { return view(work_huv_); }
    View<const std::uint8_t> class_map() const { return view(map_); }
    const RegionFinder& regions() const { return regions_; }
    const VisionConfig& config() const { return cfg_; }
    PixelClassifier& classifier() { return *active_; }
    std::uint32_t bad_frames() const { return bad_frames_; }
    // The vector path this pipeline runs (chosen at init) and what the last frame's stages ran.
    Isa isa() const { return isa_; }
    IsaUsed isa_used() const { return used_; }

private:
    VisionConfig cfg_{};
    CameraRays rays_{};          // cfg_.camera's constants for locate()
    WallProfiler wall_{};
    LinearClassifier linear_;
    BruceClassifier bruce_;
    AlifeClassifier alife_;
    PixelClassifier* active_ = &bruce_;
    Image<Rgb8, kMaxWorkW, kMaxWorkH> work_rgb_{};
    Image<Huv8, kMaxWorkW, kMaxWorkH> work_huv_{};
    Image<std::uint8_t, kMaxWorkW, kMaxWorkH> map_{};
    StaticRegionFinder<kMaxRuns, kMaxRegions, kMaxWorkH> regions_;
    StaticFeatureScratch<kMaxWorkW, kMaxWorkH> scratch_{};
    std::uint32_t bad_frames_ = 0;
    bool frame_ok_ = false;
    Isa isa_ = Isa::portable;
    IsaUsed used_{};
};

}  // namespace vision
