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
    // While the safety filter holds approaching goal's turn (a robot holding the ball alongside
    // a side wall cannot turn the last degrees to the goal's centre: the rear corner would swing
    // into the wall), the goal also counts centred when the heading passes within this many cm
    // of the goal's centre at the goal's distance (|distance * sin(bearing)|; vision's distance
    // reaches into the goal box, so at the mouth the line passes nearer still). The mouth is
    // 60 cm: 15 leaves the ball's radius and a margin. 0 = the bearing alone (docs/experiments.md).
    float goal_aim_half_cm = 15.0f;
};

// The goal in view and centred (what ends this level and starts a shot).
inline bool goal_centred(const Memory& m, const ApproachingGoalConfig& cfg) {
    return m.goal.seen_now && std::fabs(m.goal.bearing_deg) <= cfg.goal_centred_deg;
}
// The heading passes within goal_aim_half_cm of the goal's centre (the goal in view; 0 = never).
inline bool goal_in_line(const Memory& m, const ApproachingGoalConfig& cfg) {
    return cfg.goal_aim_half_cm > 0 && m.goal.seen_now && std::fabs(m.goal.bearing_deg) < 90.0f &&
           m.goal.distance_cm * std::fabs(std::sin(m.goal.bearing_deg * 0.017453293f)) <= cfg.goal_aim_half_cm;
}
// Perceptual condition: the ball held, the goal in view and not centred.
inline bool approaching_goal_active(const Memory& m, const ApproachingGoalConfig& cfg) {
    return m.ball_held && m.goal.seen_now && !goal_centred(m, cfg);
}
// Output: the servo's input, the goal's bearing.
ServoInput approaching_goal_input(const Memory& m, const ApproachingGoalConfig& cfg);

}  // namespace behaviors
