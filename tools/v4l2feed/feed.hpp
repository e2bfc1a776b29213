// The frame feed between a simulator and the LD_PRELOAD fake V4L2 device (tests/v4l2/shim): one
// shared-memory file holding the newest rendered frame, as a simulator feeding a loopback video
// device would. The writer bumps `sequence` after the pixels; the fake device captures a frame
// each time it sees a new sequence, stamped `age_us` before the moment it captures, so the
// grabber's timestamps say when the frame was exposed. Single-threaded use (writer and device in
// one process, as the shim is); no locking beyond that order.
#pragma once
#include <cstdint>

namespace v4l2feed {

inline constexpr char kMagic[8] = {'S', 'I', 'M', 'F', 'E', 'E', 'D', '1'};

struct Frame {
    char magic[8];
    std::uint32_t sequence;      // 0: nothing written yet
    std::uint16_t width, height; // 160 x 120
    std::int64_t age_us;         // how long before "now" the frame was exposed
    std::uint8_t rgb[160 * 120 * 3];
};

}  // namespace v4l2feed
