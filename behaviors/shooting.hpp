// Shooting (thesis 3.3.1, item 6): an abrupt increase of speed to shoot the ball at the goal, a
// short shot when the goal is at most 65 cm away, a long one beyond; then a stop. It starts when
// the ball is held and the goal centred, and runs its set time. INI section [behaviors.shooting].
#pragma once
#include <cstdint>

#include "behaviors/motion.hpp"

namespace behaviors {

struct ShootingConfig {
    // The base ramps up at ~300 mm/s^2 and brakes at ~600 mm/s^2, more than a fixed fork holds,
    // so the stop can release the ball at the robot's speed. shot_release_fraction > 0 ends the
    // kick early, once the goal looks that fraction of its starting distance away (0.6: ball in
    // for goals >= ~45 cm with the robot short of the wall, by kinematics); 0 kicks for the whole
    // time, pushing the ball in. In today's hal/sim a braking release is recaptured at once, so
    // 0 scores more there (docs/behaviors.md, "In the simulator").
    float short_shot_max_goal_cm = 65.0f;  // goal at most this far: short shot (thesis 3.3.1)
    float short_shot_mm_s = 600.0f;
    std::int64_t short_shot_us = 1400000;  // longest kick
    float long_shot_mm_s = 750.0f;
    std::int64_t long_shot_us = 2400000;
    float shot_release_fraction = 0.0f;    // 0: always kick for the whole kick time (see docs)
    std::int64_t shot_brake_us = 800000;   // stop phase after the kick, still "shooting"
    float shot_brake_mm_s = -150.0f;       // commanded in the stop phase: back away from the ball
};

class Shooting {
public:
    void reset();
    // Perceptual condition: a shot under way (kick, then brake).
    bool running(std::int64_t now_us) const { return start_us_ >= 0 && now_us < end_us_; }
    // Starts a shot from the goal's distance (its length and speed fixed for the whole shot).
    void start(std::int64_t now_us, float goal_cm, const ShootingConfig& cfg);
    // The kick ends once the goal looks shot_release_fraction of its starting distance away.
    void update(std::int64_t now_us, bool goal_seen, float goal_cm, const ShootingConfig& cfg);
    // An avoid manoeuvre ends a running shot for good: resumed 1.6 s later, from wherever the
    // robot then points, it would not be a shot at the goal.
    void interrupt(std::int64_t now_us);
    // Output: the kick straight ahead, then the brake.
    MotionCommand command(std::int64_t now_us, const ShootingConfig& cfg) const;
    bool last_long() const { return long_; }  // the running (or last) shot is a long one
    std::uint64_t short_shots() const { return short_shots_; }
    std::uint64_t long_shots() const { return long_shots_; }

private:
    // kick until kick_end_us_, then brake until end_us_
    std::int64_t start_us_ = -1, kick_end_us_ = -1, end_us_ = -1;
    float mm_s_ = 0;
    float goal_cm_ = 0;  // goal distance when the shot started
    bool long_ = false;
    std::uint64_t short_shots_ = 0, long_shots_ = 0;
};

}  // namespace behaviors
