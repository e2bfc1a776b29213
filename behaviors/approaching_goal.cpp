// Approaching goal: the goal's bearing, a creep speed and the goal's gains at the servo's input.
#include "behaviors/approaching_goal.hpp"

namespace behaviors {

ServoInput approaching_goal_input(const Memory& m, const ApproachingGoalConfig& cfg) {
    ServoInput in;
    in.aim_deg = m.goal.bearing_deg;
    in.distance_cm = m.goal.distance_cm;
    in.gain = cfg.goal_gain_deg_s_per_deg;
    in.max_rot = cfg.goal_max_rot_deg_s;
    in.min_rot = cfg.goal_min_rot_deg_s;
    in.deadband = cfg.goal_centred_deg;
    in.max_mm_s = in.min_mm_s = cfg.goal_creep_mm_s;
    in.slow_cm = 1.0f;
    in.turn_only = 180.0f;
    return in;
}

}  // namespace behaviors
