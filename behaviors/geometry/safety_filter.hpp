// The safety filter, the last word: the nearest command that can still stop short of the known
// walls (SafetyConfig in geometry/config.hpp).
#pragma once
#include <cstdint>

#include "behaviors/geometry/playback.hpp"
#include "behaviors/motion.hpp"

namespace behaviors {

struct SafetyStats {
    std::uint64_t changes = 0;  // cycles the filter changed the command
    std::uint64_t no_safe = 0;  // ...of them with no candidate keeping clear (the clearest went out)
};

// Changes out when braked to a stop it would not keep clear; returns whether it did. mask: the
// footprint points that count (kAllPoints, or kNoTips near a ball about to be taken).
bool safety_filter(const Playback& pb, const SafetyConfig& cfg, unsigned mask, std::int64_t now_us,
                   MotionCommand& out, SafetyStats& stats);

}  // namespace behaviors
