// Approaching goal (thesis 3.3.1, item 5): with the ball held and the goal in view, turn toward
// the goal's centre until it is centred. Its output is the message that suppresses approaching
// ball's input: the servo steers to the goal's bearing with a creep speed and the goal's gains.
// INI section [behaviors.approaching_goal].
#pragma once

#include <cmath>

#include "behaviors/approaching_ball.hpp"
#include "behaviors/memory.hpp"

namespace behaviors {

struct ApproachingGoalConfig {
    float goal_centred_deg = 4.0f;         // |goal bearing| <= this: centred, shoot
    float goal_gain_deg_s_per_deg = 1.5f;
    float goal_max_rot_deg_s = 30.0f;
    float goal_min_rot_deg_s = 8.0f;       // below this the base barely turns (deadband)
    float goal_creep_mm_s = 50.0f;         // forward while turning, keeps the ball in the gripper
};

// The goal in view and centred (what ends this level and starts a shot).
inline bool goal_centred(const Memory& m, const ApproachingGoalConfig& cfg) {
    return m.goal.seen_now && std::fabs(m.goal.bearing_deg) <= cfg.goal_centred_deg;
}
// Perceptual condition: the ball held, the goal in view and not centred.
inline bool approaching_goal_active(const Memory& m, const ApproachingGoalConfig& cfg) {
    return m.ball_held && m.goal.seen_now && !goal_centred(m, cfg);
}
// Output: the servo's input, the goal's bearing.
ServoInput approaching_goal_input(const Memory& m, const ApproachingGoalConfig& cfg);

}  // namespace behaviors
