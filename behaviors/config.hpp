// Every speed, threshold and duration the behaviours use, with documented defaults (Pioneer 2-DX
// limits: 750 mm/s, about 100 deg/s), one struct per module that reads it; firmware/config.cpp
// maps the INI sections [behaviors] and [behaviors.<module>] onto them (docs/behaviors.md).
#pragma once
#include <cstdint>

#include "behaviors/approaching_ball.hpp"
#include "behaviors/approaching_goal.hpp"
#include "behaviors/avoiding.hpp"
#include "behaviors/finding_ball.hpp"
#include "behaviors/finding_goal.hpp"
#include "behaviors/geometry/config.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/prediction.hpp"
#include "behaviors/shooting.hpp"
#include "behaviors/stall.hpp"

namespace behaviors {

struct BehaviorConfig {
    // ---- [behaviors]: the controller's output stage (every command is clamped to these) ----
    float max_trans_mm_s = 750.0f;     // Pioneer 2-DX top speed (MobileSim: 0.75 m/s)
    float max_rot_deg_s = 100.0f;      // about 1.74 rad/s, the base's limit
    std::int64_t seed = 1;             // random turn side when no side was ever seen
    // Carrying the ball: a fixed gripper loses it when the robot brakes hard. With the ball
    // held, commanded speed falls no faster than this (shooting and avoiding aside)...
    float hold_decel_mm_s2 = 300.0f;
    // ...and no behaviour (the avoid manoeuvre included) turns faster than this: the base stops
    // a turn at ~1.74 rad/s^2, which at the pocket (36.5 cm out) is more than the fork's lip
    // holds once the pocket moves faster than ~25 cm/s (~39 deg/s).
    float hold_max_rot_deg_s = 35.0f;

    PredictionConfig prediction;             // [behaviors.prediction]
    MemoryConfig memory;                     // [behaviors.memory]
    FindingBallConfig finding_ball;          // [behaviors.finding_ball] (and the search module)
    ApproachingBallConfig approaching_ball;  // [behaviors.approaching_ball] (and the servo)
    FindingGoalConfig finding_goal;          // [behaviors.finding_goal]
    ApproachingGoalConfig approaching_goal;  // [behaviors.approaching_goal]
    ShootingConfig shooting;                 // [behaviors.shooting]
    AvoidingConfig avoiding;                 // [behaviors.avoiding]
    StallConfig stall;                       // [behaviors.stall]
    GeometryConfig geometry;                 // [behaviors.geometry] and its sub-sections
};

}  // namespace behaviors
