// The virtual ball of hardware in the loop: a small kinematic model in the simulated field's
// frame, driven by the robot pose the real base's odometry gives. It rolls with friction,
// bounces off the walls and the robot, is held in the fork pocket and leaves it on a shot.
#pragma once
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"

namespace hal::hil {

// The robot's body motion as its wheels report it (cm/s, rad/s CCW).
struct BodySpeed {
    double trans_cm_s = 0, rot_rad_s = 0;
};

struct VirtualBallState {
    double x_cm = 0, y_cm = 0, vx_cm_s = 0, vy_cm_s = 0;
    bool held = false;
    bool in_goal = false;         // whole ball behind the goal line, in the box
    std::uint32_t goals = 0;      // entries into the goal since placement
    std::uint32_t releases = 0;   // times it left the pocket while the robot moved (shots)
    std::uint32_t contacts = 0;   // steps in which the robot pushed it
};

class VirtualBall {
public:
    static constexpr Micros kStepUs = 2000;  // sub-step of the kinematics

    explicit VirtualBall(const hal::sim::WorldConfig& world);

    // At rest at (x, y); the robot pose at t_us is the start of the next update.
    void place(double x_cm, double y_cm, const hal::sim::Pose2& robot, Micros t_us);
    // Moves the ball from the last update to t_us while the robot goes (linearly) from its last
    // pose to robot, at the reported body speed; fwd_accel_cm_s2 is the robot's forward
    // acceleration (negative = braking), which decides a release from the pocket.
    void update(const hal::sim::Pose2& robot, const BodySpeed& speed, double fwd_accel_cm_s2,
                Micros t_us);

    const VirtualBallState& state() const { return s_; }

private:
    void step(double dt, const hal::sim::Pose2& pose, const BodySpeed& speed, double fwd_accel);
    void walls();
    void update_goal();
    bool robot_contact(const hal::sim::Pose2& pose, const BodySpeed& speed);
    void pocket_world(const hal::sim::Pose2& pose, double& x, double& y) const;

    hal::sim::WorldConfig cfg_;
    double pocket_x_cm_;
    VirtualBallState s_;
    hal::sim::Pose2 last_pose_;
    Micros last_t_us_ = 0;
    double held_y_cm_ = 0;
    bool capture_armed_ = true;
    bool was_in_goal_ = false;
};

}  // namespace hal::hil
