// Every tunable of the vision layer in one plain struct with documented defaults
// (docs/vision.md "Configuration"); the firmware's INI loader fills it.
#pragma once
#include <cstdint>

#include "vision/camera_model.hpp"
#include "vision/classifier.hpp"
#include "vision/simd.hpp"

namespace vision {

enum class ClassifierKind : std::int32_t { linear = 0, bruce = 1, alife = 2 };

// Class indices (bit k of the class mask = class index k).
constexpr int kBallIndex = 0;
constexpr int kGoalIndex = 1;
constexpr int kLineIndex = 2;

// Starting ranges for the simulator's colours (orange ball, cyan goal, purple line) under
// dim-to-bright light; tools/calibrate derives better ones from labelled images.
Thresholds default_thresholds();

struct VisionConfig {
    Thresholds thresholds = default_thresholds();
    // Regions smaller than this (work-image pixels) are noise, per class index.
    std::int32_t min_area_px[kMaxClasses] = {6, 12, 12, 0, 0, 0, 0, 0};
    ClassifierKind classifier = ClassifierKind::bruce;
    int resize_factor = 2;             // capture -> work image (160x120 -> 80x60)
    CameraModel camera;                // intrinsics refer to the capture size
    float ball_radius_cm = 9.5f;       // ball centre height (a size-3 football, as hal/sim's)
    float line_height_cm = 20.0f;      // height of the purple wall line's centre
    // Vector path of resize, HUV and Bruce's lookup (vision/simd.hpp): the best this CPU has, or
    // the one named (Pipeline::init refuses one this build or CPU lacks). Not an INI key: tests,
    // benchmarks and tools choose it.
    bool simd_auto = true;
    Isa simd = Isa::portable;          // used when !simd_auto
    // Artificial Life classifier
    std::uint64_t alife_seed = 1;
    int alife_agents = 2500;
    int alife_steps_per_frame = 1;     // turns each agent gets per frame
};

}  // namespace vision
