// OdometryCamera: odometry -> field pose -> virtual ball -> the simulated camera's renderer.
#include "hal/hil/odometry_camera.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hal::hil {

using hal::sim::Pose2;

const char* check_config(const OdometryCameraConfig& c, const hal::sim::WorldConfig& w, char* buf,
                         std::size_t n) {
    Pose2 start{c.start_x_cm, c.start_y_cm, c.start_theta_deg * M_PI / 180.0};
    if (!std::isfinite(c.start_x_cm) || !std::isfinite(c.start_y_cm) || !std::isfinite(c.start_theta_deg) ||
        !hal::sim::World::robot_fits(w, start)) {
        std::snprintf(buf, n,
                      "start pose x=%g cm y=%g cm theta=%g deg: the robot does not fit the %g x %g cm field there",
                      c.start_x_cm, c.start_y_cm, c.start_theta_deg, w.field.length_cm, w.field.width_cm);
        return buf;
    }
    if (!std::isfinite(c.ball_x_cm) || !std::isfinite(c.ball_y_cm) ||
        !hal::sim::World::ball_fits(w, c.ball_x_cm, c.ball_y_cm)) {
        std::snprintf(buf, n, "ball x=%g cm y=%g cm: the ball does not fit the field there", c.ball_x_cm,
                      c.ball_y_cm);
        return buf;
    }
    if (hal::sim::World::ball_clearance(w, start, c.ball_x_cm, c.ball_y_cm) < 0) {
        std::snprintf(buf, n, "ball x=%g cm y=%g cm overlaps the robot at its start pose", c.ball_x_cm,
                      c.ball_y_cm);
        return buf;
    }
    if (!(c.leave_margin_cm >= 0) || c.leave_margin_cm > 1000) {
        std::snprintf(buf, n, "leave_margin_cm=%g: not in [0, 1000]", c.leave_margin_cm);
        return buf;
    }
    if (c.max_extrapolation_us < 0) {
        std::snprintf(buf, n, "max_extrapolation_us=%lld: negative", static_cast<long long>(c.max_extrapolation_us));
        return buf;
    }
    return nullptr;
}

Pose2 field_pose(const OdometryCameraConfig& c, double odom_x_mm, double odom_y_mm, double odom_theta_rad) {
    const double th0 = c.start_theta_deg * M_PI / 180.0;
    const double cs = std::cos(th0), sn = std::sin(th0);
    const double dx = odom_x_mm * 0.1, dy = odom_y_mm * 0.1;
    Pose2 p;
    p.x_cm = c.start_x_cm + cs * dx - sn * dy;
    p.y_cm = c.start_y_cm + sn * dx + cs * dy;
    p.theta_rad = std::remainder(th0 + odom_theta_rad, 2 * M_PI);
    return p;
}

const OdometryCameraConfig& OdometryCamera::checked(const OdometryCameraConfig& c,
                                                    const hal::sim::WorldConfig& w) {
    char buf[256];
    if (const char* e = check_config(c, w, buf, sizeof buf)) throw std::invalid_argument(e);
    return c;
}

OdometryCamera::OdometryCamera(RobotBase& base, const hal::sim::WorldConfig& world,
                               const hal::sim::CameraSimConfig& camera, const OdometryCameraConfig& cfg)
    : base_(base),
      cfg_(checked(cfg, world)),
      cam_cfg_(camera),
      geometry_(world),
      render_(geometry_, camera),
      ball_(world) {
    allowed_ = world;
    allowed_.field.length_cm += 2 * cfg_.leave_margin_cm;
    allowed_.field.width_cm += 2 * cfg_.leave_margin_cm;
    allowed_.field.goal_width_cm += 2 * cfg_.leave_margin_cm;  // the goal box is in the area too
}

void OdometryCamera::place_ball(double x_cm, double y_cm, Micros t_us) {
    ball_.place(x_cm, y_cm, pose_, t_us);
    started_ = true;
}

CaptureStatus OdometryCamera::capture(CameraFrame& out, Micros now_us) {
    base_.poll(st_, now_us);
    const double track_cm = geometry_.config().robot.track_cm;
    const double v_cm_s = 0.05 * (st_.left_mm_s + st_.right_mm_s);
    const double w_rad_s = 0.1 * (st_.right_mm_s - st_.left_mm_s) / track_cm;
    // Forward acceleration between consecutive reports (what decides a shot's release).
    if (st_.t_us != last_sip_us_) {
        if (last_sip_us_ >= 0 && st_.t_us > last_sip_us_)
            fwd_accel_cm_s2_ = (v_cm_s - last_trans_cm_s_) / (static_cast<double>(st_.t_us - last_sip_us_) * 1e-6);
        last_sip_us_ = st_.t_us;
        last_trans_cm_s_ = v_cm_s;
    }

    const Micros t_frame = now_us - cam_cfg_.latency_us;
    Pose2 p = field_pose(cfg_, st_.x_mm, st_.y_mm, st_.theta_rad);
    if (st_.t_us > 0) {
        Micros dt_us = t_frame - st_.t_us;
        if (dt_us > cfg_.max_extrapolation_us) dt_us = cfg_.max_extrapolation_us;
        if (dt_us < -cfg_.max_extrapolation_us) dt_us = -cfg_.max_extrapolation_us;
        const double dt = static_cast<double>(dt_us) * 1e-6;
        const double mid = p.theta_rad + 0.5 * w_rad_s * dt;
        p.x_cm += v_cm_s * std::cos(mid) * dt;
        p.y_cm += v_cm_s * std::sin(mid) * dt;
        p.theta_rad = std::remainder(p.theta_rad + w_rad_s * dt, 2 * M_PI);
    }
    pose_ = p;
    if (!hal::sim::World::robot_fits(allowed_, pose_)) {
        ++outside_frames_;
        return CaptureStatus::dropped;
    }
    if (!started_) {
        ball_.place(cfg_.ball_x_cm, cfg_.ball_y_cm, pose_, t_frame);
        started_ = true;
    } else {
        ball_.update(pose_, BodySpeed{v_cm_s, w_rad_s}, fwd_accel_cm_s2_, t_frame);
    }

    hal::sim::SceneState s;
    s.robot = pose_;
    s.ball_x_cm = ball_.state().x_cm;
    s.ball_y_cm = ball_.state().y_cm;
    const std::int64_t index = cam_cfg_.frame_period_us > 0 ? t_frame / cam_cfg_.frame_period_us
                                                           : static_cast<std::int64_t>(frames_);
    render_.render_scene(s, index, t_frame, out, &labels_);
    ++frames_;
    return CaptureStatus::ok;
}

}  // namespace hal::hil
