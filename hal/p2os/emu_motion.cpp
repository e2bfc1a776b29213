// The emulator's motion: velocity and position modes (MOVE, HEAD / DHEAD / DCHEAD) under the
// speed and acceleration limits as set, the built-in kinematic model or the simulated field,
// wheel encoders, the sonar schedule and the SIP (see emulator.hpp and docs/p2os.md).
#include <cmath>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/sim/world.hpp"

namespace hal::p2os {

namespace {
constexpr double kHalfTrackMm = 1.0 / 0.0056;  // effective track 357 mm (DiffConvFactor)
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kMoveDoneMm = 1.0;      // MOVE: within this of the goal, the axis holds
constexpr double kHeadDoneDeg = 0.3;     // HEAD: within this of the goal, the axis holds

double approach(double v, double target, double up, double down, double dt) {
    // Speeding up (same sign, larger magnitude) uses accel, everything else decel.
    const bool speeding_up = (target >= 0 && v >= 0 && target > v) || (target <= 0 && v <= 0 && target < v);
    const double step = (speeding_up ? up : down) * dt;
    if (target > v) return v + step < target ? v + step : target;
    return v - step > target ? v - step : target;
}

double clampv(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

// The fastest speed from which the decel limit still stops within the remaining distance.
double to_goal(double remaining, double vmax, double decel, double done) {
    if (std::fabs(remaining) < done) return 0;
    return std::copysign(std::fmin(vmax, std::sqrt(2 * decel * std::fabs(remaining))), remaining);
}
}  // namespace

void PioneerEmulator::profile(double dt, double& vt, double& wt) const {
    (void)dt;
    vt = trans_pos_mode_ ? to_goal(move_goal_mm_ - path_mm_, max_trans_, decel_, kMoveDoneMm)
                         : clampv(set_trans_, max_trans_);
    const double err_deg = std::remainder(head_goal_ - pose_.theta_rad, 2 * M_PI) / kDegToRad;
    wt = rot_pos_mode_ ? to_goal(err_deg, max_rot_, rot_decel_, kHeadDoneDeg) : clampv(set_rot_, max_rot_);
}

void PioneerEmulator::move(Micros now_us) {
    if (last_step_us_ < 0) last_step_us_ = now_us;
    const double dt = (now_us - last_step_us_) * 1e-6;
    last_step_us_ = now_us;
    if (dt <= 0) return;
    const bool drive = link_ == EmuLink::connected && motors_enabled_ && !watchdog_tripped_;
    double vt = 0, wt = 0;
    if (drive) profile(dt, vt, wt);
    cmd_v_ = approach(cmd_v_, vt, accel_, decel_, dt);
    cmd_w_ = approach(cmd_w_, wt, rot_accel_, rot_decel_, dt);
    if (world_) {
        // Re-command at least every 100 ms so the world's own watchdog never decides.
        if (cmd_v_ != world_v_ || cmd_w_ != world_w_ || now_us - world_cmd_us_ >= 100'000) {
            world_->command(cmd_v_ / 10.0, cmd_w_ * kDegToRad, now_us);
            world_v_ = cmd_v_;
            world_w_ = cmd_w_;
            world_cmd_us_ = now_us;
        }
        world_->advance_to(now_us);
        const hal::sim::WorldSample& s = world_->sample_at(now_us);
        const double dx = s.odom.x_cm - origin_x_cm_, dy = s.odom.y_cm - origin_y_cm_;
        const double c = std::cos(origin_th_), sn = std::sin(origin_th_);
        pose_.x_mm = 10.0 * (c * dx + sn * dy);
        pose_.y_mm = 10.0 * (-sn * dx + c * dy);
        pose_.theta_rad = std::remainder(s.odom.theta_rad - origin_th_, 2 * M_PI);
        wheel_l_mm_s_ = 10.0 * s.left_cm_s;
        wheel_r_mm_s_ = 10.0 * s.right_cm_s;
        pose_.trans_mm_s = (wheel_l_mm_s_ + wheel_r_mm_s_) / 2;
        pose_.rot_deg_s = (wheel_r_mm_s_ - wheel_l_mm_s_) / (10.0 * world_->config().robot.track_cm) / kDegToRad;
        stall_l_ = s.left_stall;
        stall_r_ = s.right_stall;
    } else {
        pose_.trans_mm_s = cmd_v_;
        pose_.rot_deg_s = cmd_w_;
        const double w = pose_.rot_deg_s * kDegToRad;
        const double mid = pose_.theta_rad + 0.5 * w * dt;  // midpoint heading for the arc
        pose_.x_mm += pose_.trans_mm_s * std::cos(mid) * dt;
        pose_.y_mm += pose_.trans_mm_s * std::sin(mid) * dt;
        pose_.theta_rad = std::remainder(pose_.theta_rad + w * dt, 2 * M_PI);
        wheel_l_mm_s_ = pose_.trans_mm_s - w * kHalfTrackMm;
        wheel_r_mm_s_ = pose_.trans_mm_s + w * kHalfTrackMm;
    }
    path_mm_ += pose_.trans_mm_s * dt;
    enc_l_ += wheel_l_mm_s_ * dt;
    enc_r_ += wheel_r_mm_s_ * dt;
}

void PioneerEmulator::fire_sonar(Micros now_us) {
    if (sonar_.enabled() == 0) {
        sonar_.advance(now_us, [](int) { return kSonarMaxRangeMm; });
        return;
    }
    // The true pose in the field (the sound sees the world, not the odometry), in mm.
    SonarScene scene;
    double rx = 0, ry = 0, rth = pose_.theta_rad;
    if (world_) {
        const hal::sim::TrueState& t = world_->truth();
        const hal::sim::world_geometry::Seg* w = world_->walls();
        for (int k = 0; k < hal::sim::World::kWalls && k < SonarScene::kMaxSegs; ++k)
            scene.segs[scene.n_segs++] = {10 * w[k].x0, 10 * w[k].y0, 10 * w[k].x1, 10 * w[k].y1};
        scene.circle_x = 10 * t.ball_x_cm;
        scene.circle_y = 10 * t.ball_y_cm;
        scene.circle_r = t.ball_held ? 0 : 10 * world_->config().ball.radius_cm;
        rx = 10 * t.robot.x_cm;
        ry = 10 * t.robot.y_cm;
        rth = t.robot.theta_rad;
    }
    const std::uint64_t before = sonar_.fired();
    sonar_.advance(now_us, [&](int i) { return sonar_range_mm(scene, rx, ry, rth, i); });
    counters_.sonar_readings += sonar_.fired() - before;
}

void PioneerEmulator::send_sip(Micros now_us) {
    (void)now_us;
    Sip s;
    const bool moving = std::fabs(pose_.trans_mm_s) > 0 || std::fabs(pose_.rot_deg_s) > 0;
    s.type = moving ? kSipMoving : kSipStopped;
    const double dc = cfg_.params.dist_conv, ac = cfg_.params.angle_conv;
    s.xpos = static_cast<std::uint16_t>(std::lround(pose_.x_mm / dc) & 0x7FFF);
    s.ypos = static_cast<std::uint16_t>(std::lround(pose_.y_mm / dc) & 0x7FFF);
    s.theta = static_cast<std::int16_t>(std::lround(pose_.theta_rad / ac));
    s.left_vel = static_cast<std::int16_t>(std::lround(wheel_l_mm_s_ / cfg_.params.vel_conv));
    s.right_vel = static_cast<std::int16_t>(std::lround(wheel_r_mm_s_ / cfg_.params.vel_conv));
    s.stall_bumpers = static_cast<std::uint16_t>((stall_l_ ? 0x0001 : 0) | (stall_r_ ? 0x0100 : 0));
    s.battery_dv = cfg_.battery_dv;
    // Control: the heading servo's setpoint (angle units, as theta); the heading itself while
    // the rotation runs in velocity mode.
    s.control = static_cast<std::int16_t>(std::lround((rot_pos_mode_ ? head_goal_ : pose_.theta_rad) / ac));
    s.flags = static_cast<std::uint16_t>((motors_enabled_ ? 1 : 0) | (sonar_.enabled() << 1));
    s.digout = digout_;
    std::uint16_t mm[kMaxSonars];
    s.sonar_count = static_cast<std::uint8_t>(sonar_.take(s.sonar_number, mm, kMaxSonars));
    for (int i = 0; i < s.sonar_count; ++i)
        s.sonar_range[i] = static_cast<std::uint16_t>(std::lround(mm[i] / cfg_.params.range_conv));
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_sip_body(s, body, sizeof body);
    if (n && !faults_.mute) {
        if (send_packet(body, n)) ++counters_.sips_intact;
        ++counters_.sips_sent;
    }
}

}  // namespace hal::p2os
