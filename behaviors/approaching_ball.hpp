// Approaching ball (thesis 3.3.1, item 3): centre the ball and drive onto it until it is in the
// gripper. Its module, the servo, also serves approaching goal, whose output suppresses this
// level's input (approaching_goal.hpp). A ball at a wall is approached square to the wall: aimed
// off (the wall-square aim) or, with the geometric layer, by the way round (a waypoint).
// INI section [behaviors.approaching_ball].
#pragma once

#include "behaviors/memory.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

struct Waypoint;

struct ApproachingBallConfig {
    float approach_max_mm_s = 400.0f;      // far from the ball
    float approach_min_mm_s = 100.0f;      // at the ball (keeps pushing it into the gripper)
    float approach_slow_cm = 80.0f;        // below this distance the speed ramps down to min
    float approach_gain_deg_s_per_deg = 2.0f;  // turn rate per degree of bearing
    float approach_max_rot_deg_s = 60.0f;
    float approach_turn_only_deg = 20.0f;  // |bearing| beyond this: turn on the spot first

    // A ball at a wall can only be caught with the robot nearly square to that wall: the fork's
    // flared tips reach 4.5 cm beyond the ball's centre and 16.5 cm to the side, so coming in
    // more than ~18 deg off the wall's normal a tip meets the wall first. When the wall line's
    // lowest row is within wall_ball_rows of the ball's top row (the ball is at that wall) and the
    // ball is wall_square_min_cm..wall_square_max_cm away, the approach aims off the ball toward
    // the wall's normal through it (a pursuit of a point in front of the ball): the robot's angle
    // to the normal is read from the line's tilt, about tilt * (distance + 10 cm) / 11 cm for the
    // default camera (a band 10 cm below the lens; measured in the simulator), and the aim is
    // wall_square_gain times that, at most wall_square_max_deg (the ball stays in view;
    // larger aims lost more balls than they caught).
    // 0 = aim at the ball (the thesis).
    // Measured (--random 300, seeds 7 / 11 / 3, thesis): gain 1, at most 12 deg, from 45 cm out.
    float wall_square_gain = 1.0f;
    float wall_square_max_deg = 12.0f;
    float wall_square_min_cm = 45.0f;
    float wall_square_max_cm = 100.0f;
    float wall_ball_rows = 4.0f;
    float wall_tilt_scale_cm = 11.0f;
};

// The servo module's input: a bearing to steer to, a distance, and the gains.
struct ServoInput {
    float aim_deg = 0;       // bearing to steer to (+ = left)
    float distance_cm = 0;   // to the target
    float gain = 0, max_rot = 0, min_rot = 0, deadband = 0;
    float max_mm_s = 0, min_mm_s = 0, slow_cm = 0, turn_only = 0;
};

// The servo: turn toward the aim in proportion to it and drive forward with a speed that ramps
// down near the target; on the spot beyond turn_only degrees.
MotionCommand servo(const ServoInput& in);

// Perceptual condition: the ball in view (or a way round under way), not held.
inline bool approaching_ball_active(const Memory& m, bool way_round) {
    return (m.ball.seen_now || way_round) && !m.ball_held;
}

class ApproachingBall {
public:
    void reset() { aim_off_deg_ = 0; }
    // This cycle's aim off the ball (deg, + = left of it) for a ball at a wall; 0 otherwise.
    void update(const vision::Percept& p, const Memory& m, const ApproachingBallConfig& cfg);
    float aim_off_deg() const { return aim_off_deg_; }
    // Its own input to the servo: the ball, aimed off at a wall.
    ServoInput input(const Memory& m, const ApproachingBallConfig& cfg) const;
    // Its output on a way round: toward the waypoint with its own gains.
    static MotionCommand toward(const Waypoint& w, const ApproachingBallConfig& cfg);

private:
    float aim_off_deg_ = 0;
};

}  // namespace behaviors
