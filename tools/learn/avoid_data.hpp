// The avoid behaviour's training data (thesis 4.2): one instance per frame with a wall line, the
// line region's features under the thesis's attribute names, and the class `collision` (1: the
// robot would touch a wall within the collision distance driving straight on, 0: it would not).
// Three ways in, one dataset out: the simulated field, a directory of labelled frames from the
// robot's camera, or (later) the firmware's recorder log through the same FrameSource interface.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "tools/learn/dataset.hpp"
#include "vision/image.hpp"
#include "vision/percept.hpp"
#include "vision/vision_config.hpp"

namespace fw {
struct Config;
}

namespace learn {

// An empty dataset: relation `name`, dRoundness ... dicRadius (numeric), collision {0,1}.
Dataset avoid_dataset(const std::string& name);
// Appends one instance; values kept as the shortest decimal of the float the vision gives, so
// the ARFF text is short and reads back to exactly the values trained on.
void add_avoid_instance(Dataset& d, const vision::LineFeatures& f, int collision);

struct AvoidCounts {
    long frames = 0, no_line = 0, no_line_collision = 0, collisions = 0;
};

// Counts one measured frame and, when it shows a wall line, adds it as an instance: the one
// step every source (simulator, frames directory, recorder log) shares.
void add_avoid_frame(Dataset& d, AvoidCounts& n, const vision::Percept& p, int collision);

// ---- the simulated field ----
struct AvoidSimOptions {
    int paths = 600;           // straight drives from random poses
    std::int64_t seed = 1;     // java.util.Random seed of poses and camera noise
    double collide_cm = 22;    // collision: less than this much straight travel left
    double step_cm = 2.4;      // one frame every step (40 cm/s at 17 Hz)
    bool progress = false;
};
bool collect_avoid_sim(const fw::Config& cfg, const AvoidSimOptions& o, Dataset& out, AvoidCounts& counts,
                       std::string& error);

// ---- recorded frames ----
// A source of labelled 160x120 RGB frames; next() returns false at the end or on an error
// (error non-empty, "FILE:LINE: message").
class FrameSource {
public:
    virtual ~FrameSource() = default;
    virtual bool next(vision::CaptureImage& frame, int& collision, std::string& error) = 0;
};

// DIR/labels.csv: a header line `frame,collision`, then one line per frame: an image file name
// relative to DIR (PNG, PPM, ... 160x120) and 0 or 1.
std::unique_ptr<FrameSource> open_frames_directory(const std::string& dir, std::string& error);

// Runs the firmware's vision on every frame of src and adds the frames that show a wall line.
bool collect_avoid_frames(FrameSource& src, const vision::VisionConfig& vc, Dataset& out, AvoidCounts& counts,
                          std::string& error);

}  // namespace learn
