// What the live viewer shows of one cycle, whatever it came from (the firmware run in-process on
// the simulated field or a replay, or a running firmware's live socket), and the one picture it
// is drawn into: the camera frame, the perception image (thesis Figure 3.3: ball red, goal blue,
// line yellow, black background; boxes of the objects found), and a text panel with the objects'
// bearings and distances, the active behaviour and the command, and each stage's time.
#pragma once
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "behaviors/motion.hpp"
#include "vision/image.hpp"
#include "vision/percept.hpp"

namespace tools {

struct ViewState {
    static constexpr int kMaxStages = 8;
    std::uint64_t cycle = 0;
    std::int64_t t_us = 0;
    bool have_frame = false;
    vision::CaptureImage frame;
    bool have_map = false;
    vision::Image<std::uint8_t, 160, 120> class_map;  // vision's class bits, work size
    vision::Percept percept;
    behaviors::Behaviour active = behaviors::Behaviour::none;
    int trans_mm_s = 0, rot_deg_s = 0;
    int stages = 0;
    char stage_name[kMaxStages][12] = {};
    std::uint32_t stage_us[kMaxStages] = {};   // this cycle; UINT32_MAX: did not run
    std::uint32_t budget_us[kMaxStages] = {};
    std::string source;   // "simulated field", "replay DIR", "live /run/soccer.sock" ...
    std::string status;   // "paused", "end of recording" ...
};

// Layout of the picture (pixels): the frame at kScale x, the perception image beside it at the
// same size, the text panel below.
inline constexpr int kFrameScale = 3;
inline constexpr int kPanelW = 160 * kFrameScale, kPanelH = 120 * kFrameScale;
inline constexpr int kTextH = 230;
inline constexpr int kCanvasW = 2 * kPanelW + 10, kCanvasH = kPanelH + kTextH;

// Draws s into canvas (BGR, kCanvasW x kCanvasH, allocated on first use).
void draw_view(const ViewState& s, cv::Mat& canvas);

// Where an object's box centre lands in the canvas's perception panel (for tests and overlays).
cv::Point perception_point(float work_x, float work_y, int work_w);

}  // namespace tools
