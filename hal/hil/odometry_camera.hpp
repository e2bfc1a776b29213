// Hardware in the loop on a bare floor: a frame source that renders the simulated field (walls,
// line, goal, and a virtual ball) from the pose the REAL base's odometry reports, placed at a
// configured start pose in the field. The behaviours then drive the real Pioneer toward a
// virtual ball and goal through the real serial driver.
#pragma once
#include <cstdint>

#include "hal/frame_source.hpp"
#include "hal/hil/virtual_ball.hpp"
#include "hal/robot_base.hpp"
#include "hal/sim/config.hpp"
#include "hal/sim/render.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"

namespace hal::hil {

struct OdometryCameraConfig {
    // Where odometry (0, 0, 0) is in the field: the robot's pose when the driver reset its
    // odometry (SETO at connect). Default: the field centre, facing the goal.
    double start_x_cm = 0, start_y_cm = 0, start_theta_deg = 0;
    // The virtual ball's rest position in the field at start (default: 60 cm ahead, as the
    // simulator's reset places it).
    double ball_x_cm = 60, ball_y_cm = 0;
    // The newest odometry report is moved forward to the frame's instant with the reported wheel
    // speeds, but never by more than this (a stale report after a link loss stays put).
    Micros max_extrapolation_us = 200'000;
    // The virtual walls do not stop a real robot, so the field (grown by this margin on every
    // side) is the area it may use: with any part of it farther out, capture() fails and the
    // firmware's safe state holds the motors at zero until it is carried back or restarted.
    double leave_margin_cm = 10;
};

// nullptr when usable; else a message naming the bad field, written into buf.
const char* check_config(const OdometryCameraConfig& c, const hal::sim::WorldConfig& w, char* buf,
                         std::size_t n);

// Odometry (mm, rad) composed onto the start pose: the robot's pose in the field (cm, rad).
hal::sim::Pose2 field_pose(const OdometryCameraConfig& c, double odom_x_mm, double odom_y_mm,
                           double odom_theta_rad);

class OdometryCamera final : public FrameSource {
public:
    // base is polled by capture() itself (the freshest odometry; the same object the firmware
    // commands, so polling it twice a cycle is what its driver expects). Throws
    // std::invalid_argument (init time only) on a bad config.
    OdometryCamera(RobotBase& base, const hal::sim::WorldConfig& world,
                   const hal::sim::CameraSimConfig& camera, const OdometryCameraConfig& cfg);

    // Polls the base, moves the virtual ball to the frame instant (now - camera latency) and
    // renders the field from the odometry pose. The base's link being down is not a camera
    // fault: the frame shows the last known pose (the actuate stage handles the link). A pose
    // outside the field plus leave_margin_cm gives CaptureStatus::dropped (no frame).
    CaptureStatus capture(CameraFrame& out, Micros now_us) override;
    std::uint64_t outside_frames() const { return outside_frames_; }

    // Puts the virtual ball back at rest (field frame) and the pose history at t_us.
    void place_ball(double x_cm, double y_cm, Micros t_us);

    const VirtualBallState& ball() const { return ball_.state(); }
    const hal::sim::Pose2& pose() const { return pose_; }  // of the last frame
    const BaseState& base_state() const { return st_; }
    const hal::sim::LabelImage& labels() const { return labels_; }
    std::uint64_t frames() const { return frames_; }

private:
    static const OdometryCameraConfig& checked(const OdometryCameraConfig& c,
                                               const hal::sim::WorldConfig& w);

    RobotBase& base_;
    OdometryCameraConfig cfg_;
    hal::sim::CameraSimConfig cam_cfg_;
    hal::sim::World geometry_;  // never stepped: the field the renderer and the camera use
    hal::sim::WorldConfig allowed_;  // the field grown by leave_margin_cm
    hal::sim::SimCamera render_;
    VirtualBall ball_;
    BaseState st_;
    hal::sim::Pose2 pose_;
    Micros last_sip_us_ = -1;
    double last_trans_cm_s_ = 0;
    double fwd_accel_cm_s2_ = 0;
    bool started_ = false;
    hal::sim::LabelImage labels_;
    std::uint64_t frames_ = 0;
    std::uint64_t outside_frames_ = 0;
};

}  // namespace hal::hil
