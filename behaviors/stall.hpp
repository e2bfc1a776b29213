// The stall rules: a robot commanded to move that cannot is escaped by the avoid manoeuvre.
// Either the base reports its wheels stalled (P2OS stall bits) for stall_escape_after_us, or,
// camera only, every object in view (a held ball aside) stays put in the image for
// visual_stall_us. INI section [behaviors.stall].
#pragma once
#include <cstdint>

#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

struct StallConfig {
    // Wheels stalled this long while commanded to move: the fork or a body corner is against a
    // wall the camera cannot see (e.g. turning on the spot next to it). 0 = ignore stalls (the
    // thesis's camera-only robot).
    std::int64_t stall_escape_after_us = 300000;
    // Camera-only stall sign: commanded to move, yet every object in view (a held ball aside)
    // stays put in the image, frame after frame, for this long. 0 = off.
    std::int64_t visual_stall_us = 1000000;
    float visual_stall_px = 1.0f;          // centroid moves no more than this per frame
    float visual_stall_area_frac = 0.03f;  // area changes no more than this fraction per frame
};

class StallRules {
public:
    void reset();
    // One cycle: true when an escape is due. last: the command that went out last cycle;
    // wanted: the behaviours' last command before the safety filter (a robot the filter holds
    // still while they want to move is stalled as far as these rules go); last_step_us: its time.
    bool update(const vision::Percept& p, bool base_stalled, bool ball_held, const MotionCommand& last,
                const MotionCommand& wanted, std::int64_t last_step_us, std::int64_t now_us, const StallConfig& cfg);
    std::uint64_t visual_stalls() const { return visual_stalls_; }

private:
    // This frame shows the same objects as the comparison frame, none moved, and one at least
    // is in view (a held ball does not count: it moves with the robot).
    bool image_static(const vision::Percept& p, bool ball_held, const StallConfig& cfg) const;

    std::int64_t stalled_since_us_ = -1;  // start of the current run of stall reports
    vision::ObjectObservation prev_ball_, prev_goal_, prev_line_;  // the comparison frame's objects
    bool prev_valid_ = false;
    std::int64_t static_since_us_ = -1;   // start of the current run of unchanged frames
    std::uint64_t visual_stalls_ = 0;     // escapes due to an image that stopped moving
};

}  // namespace behaviors
