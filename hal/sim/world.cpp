// The simulated field's state and clock: construction (the invariants of the config), reset
// and placement, the command queue, fixed steps and the history ring the camera and the base
// read. The step's parts: world_robot.cpp (robot), world_ball.cpp (ball). See docs/sim.md.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"

namespace hal::sim {
using namespace world_geometry;

World::World(const WorldConfig& cfg) : cfg_(cfg) {
    SimConfig sc;
    sc.world = cfg;
    char buf[256];
    if (const char* err = check_config(sc, buf, sizeof buf)) throw std::invalid_argument(err);
    // The invariants, by the same expressions robot_fits / ball_robot / robot_step evaluated per
    // call (so the same bits).
    shape_ = robot_shape(cfg_);
    wall_segments(cfg_.field, walls_);
    for (int k = 0; k < kWalls; ++k) {
        wall_along_x_[k] = walls_[k].y0 == walls_[k].y1;
        wall_along_y_[k] = walls_[k].x0 == walls_[k].x1;
    }
    {
        const Rect& b = shape_.rects[0];
        const double pts[6][2] = {{b.x0, b.y0}, {b.x0, b.y1}, {b.x1, b.y0},
                                  {b.x1, b.y1}, {shape_.tip_x, shape_.tip_y}, {shape_.tip_x, -shape_.tip_y}};
        double reach2 = 0;
        for (const auto& q : pts) reach2 = std::max(reach2, q[0] * q[0] + q[1] * q[1]);
        const double G = cfg_.field.goal_width_cm / 2;
        fit_post_clear2_ = reach2 + 2 * std::sqrt(reach2) * G + G * G;
        // A corner is at most sqrt(reach2) from the centre (|c|, |s| <= 1 and c^2 + s^2 = 1 up
        // to rounding): with the centre this far inside, all six are inside the field.
        const double reach = std::sqrt(reach2) + kBoundMargin_cm;
        fit_inner_x_ = cfg_.field.length_cm / 2 - reach;
        fit_inner_y_ = cfg_.field.width_cm / 2 - reach;
    }
    ball_reach_ = std::hypot(shape_.tip_x, shape_.tip_y) + cfg_.ball.radius_cm;
    {
        // In the pocket needs |rx - pocket| <= 1 and |ry| <= half play + 0.5 (robot frame), so a
        // centre distance between these (with the margin for the rotation's rounding).
        const double half_play = cfg_.robot.fork_slot_cm / 2 - cfg_.ball.radius_cm;
        const double near = std::max(0.0, shape_.pocket_x - 1.0 - kBoundMargin_cm);
        const double far = std::hypot(std::fabs(shape_.pocket_x) + 1.0, std::fabs(half_play) + 0.5) +
                           kBoundMargin_cm;
        pocket_near2_ = near * near;
        pocket_far2_ = far * far;
    }
    {
        const double dt = static_cast<double>(cfg_.step_us) * 1e-6;
        const RobotConfig& r = cfg_.robot;
        slip_phi_ = std::exp(-kSlipEvery * dt * 1e6 / static_cast<double>(r.slip_tau_us));
        slip_k_ = r.slip_sigma * std::sqrt(1 - slip_phi_ * slip_phi_);
    }
    for (int i = 0; i < kTrigMemo; ++i) {
        const double a = 0.0;
        std::memcpy(&trig_key_[i], &a, sizeof a);
        trig_c_[i] = std::cos(a);
        trig_s_[i] = std::sin(a);
    }
    reset(cfg.seed, 0);
}

void World::cos_sin(double a, double& c, double& s) const {
    std::uint64_t key;
    std::memcpy(&key, &a, sizeof a);
    for (int i = 0; i < kTrigMemo; ++i)
        if (trig_key_[i] == key) {
            c = trig_c_[i];
            s = trig_s_[i];
            return;
        }
    c = std::cos(a);
    s = std::sin(a);
    trig_key_[trig_next_] = key;
    trig_c_[trig_next_] = c;
    trig_s_[trig_next_] = s;
    trig_next_ = (trig_next_ + 1) % kTrigMemo;
}

double World::pocket_x_cm(const WorldConfig& c) { return robot_shape(c).pocket_x; }

void World::reset(std::uint64_t seed, Micros t0) {
    rng_.reseed(seed);
    now_ = t0;
    step_index_ = 0;
    oldest_step_ = 0;
    pose_ = Pose2{0, 0, 0};
    v_ = w_ = v_target_ = w_target_ = 0;
    slip_l_ = slip_r_ = 0;
    odom_bias_s_ = cfg_.robot.odom_error * rng_.normal();
    odom_bias_th_ = cfg_.robot.odom_error * rng_.normal();
    odom_ = Pose2{};
    enc_l_cm_s_ = enc_r_cm_s_ = 0;
    stall_l_ = stall_r_ = false;
    last_command_us_ = t0;
    pending_n_ = 0;
    bx_ = 60;
    by_ = 0;
    bvx_ = bvy_ = 0;
    held_ = false;
    held_y_ = 0;
    capture_armed_ = true;
    was_in_goal_ = false;
    truth_ = TrueState{};
    last_blocked_us_ = blocked_since_us_ = t0 - 1'000'000;
    update_goal();
    record();
}

bool World::place_robot(const Pose2& p) {
    if (!robot_fits(cfg_, p)) return false;
    pose_ = p;
    pose_.theta_rad = wrap_angle(p.theta_rad);
    v_ = w_ = v_target_ = w_target_ = 0;
    pending_n_ = 0;
    odom_ = Pose2{};
    enc_l_cm_s_ = enc_r_cm_s_ = 0;
    stall_l_ = stall_r_ = false;
    last_command_us_ = now_;
    held_ = false;
    truth_.blocked = false;
    truth_.blocked_for_us = 0;
    last_blocked_us_ = blocked_since_us_ = now_ - 1'000'000;
    truth_.stuck = false;
    oldest_step_ = step_index_;
    update_goal();
    record();
    return true;
}

bool World::place_ball(double x, double y, double vx, double vy) {
    if (!ball_fits(cfg_, x, y)) return false;
    bx_ = x;
    by_ = y;
    bvx_ = vx;
    bvy_ = vy;
    held_ = false;
    capture_armed_ = true;
    truth_.goals = 0;
    truth_.first_goal_us = -1;
    const double X = cfg_.field.length_cm / 2;
    was_in_goal_ = x - cfg_.ball.radius_cm > X;
    oldest_step_ = step_index_;
    update_goal();
    record();
    return true;
}

void World::command(double trans_cm_s, double rot_rad_s, Micros effective_us) {
    effective_us = std::max(effective_us, now_);
    if (pending_n_ == kPendingCommands) {
        // The newest setpoint matters most: the oldest one is lost, and counted.
        std::copy(pending_ + 1, pending_ + kPendingCommands, pending_);
        --pending_n_;
        ++truth_.command_overflows;
    }
    int i = pending_n_;
    while (i > 0 && pending_[i - 1].t_us > effective_us) {
        pending_[i] = pending_[i - 1];
        --i;
    }
    pending_[i] = Pending{effective_us, trans_cm_s, rot_rad_s};
    ++pending_n_;
}

void World::advance_to(Micros t) {
    while (now_ + cfg_.step_us <= t) step();
}

const WorldSample& World::sample_at(Micros t) const {
    const Micros t0 = now_ - static_cast<Micros>(step_index_) * cfg_.step_us;
    std::int64_t k = t >= t0 ? (t - t0) / cfg_.step_us : -1;
    const std::int64_t newest = static_cast<std::int64_t>(step_index_);
    std::int64_t oldest = std::max<std::int64_t>(static_cast<std::int64_t>(oldest_step_),
                                                 newest - kHistory + 1);
    k = std::clamp(k, oldest, newest);
    return history_[static_cast<std::size_t>(k % kHistory)];
}

void World::record() {
    WorldSample& s = history_[step_index_ % kHistory];
    s.t_us = now_;
    s.scene.robot = pose_;
    s.scene.ball_x_cm = bx_;
    s.scene.ball_y_cm = by_;
    s.odom = odom_;
    s.left_cm_s = enc_l_cm_s_;
    s.right_cm_s = enc_r_cm_s_;
    s.left_stall = stall_l_;
    s.right_stall = stall_r_;
    truth_.t_us = now_;
    truth_.robot = pose_;
    truth_.ball_x_cm = bx_;
    truth_.ball_y_cm = by_;
    truth_.ball_vx_cm_s = bvx_;
    truth_.ball_vy_cm_s = bvy_;
    truth_.ball_held = held_;
    truth_.ball_in_play = inside_region(cfg_.field, bx_, by_);
    truth_.steps = step_index_;
}

void World::update_goal() {
    const double X = cfg_.field.length_cm / 2, G = cfg_.field.goal_width_cm / 2;
    const bool in = bx_ - cfg_.ball.radius_cm > X && std::fabs(by_) < G;
    if (in && !was_in_goal_) {
        ++truth_.goals;
        if (truth_.first_goal_us < 0) truth_.first_goal_us = now_;
    }
    was_in_goal_ = in;
    truth_.ball_in_goal = in;
}

void World::step() {
    const double dt = static_cast<double>(cfg_.step_us) * 1e-6;
    while (pending_n_ > 0 && pending_[0].t_us <= now_) {
        v_target_ = std::clamp(pending_[0].v, -cfg_.robot.max_trans_cm_s, cfg_.robot.max_trans_cm_s);
        w_target_ = std::clamp(pending_[0].w, -cfg_.robot.max_rot_rad_s, cfg_.robot.max_rot_rad_s);
        last_command_us_ = pending_[0].t_us;
        std::copy(pending_ + 1, pending_ + pending_n_, pending_);
        --pending_n_;
    }
    if (now_ - last_command_us_ > cfg_.robot.watchdog_us) v_target_ = w_target_ = 0;

    const Pose2 old_pose = pose_;
    Pose2 next;
    bool blocked = false;
    robot_step(dt, next, blocked);
    pose_ = next;
    ball_step(dt, old_pose, pose_, blocked);

    // Odometry from the encoders: a per-run scale error plus a random walk.
    const double b = cfg_.robot.track_cm;
    const double ds_e = 0.5 * (enc_l_cm_s_ + enc_r_cm_s_) * dt;
    const double dth_e = (enc_r_cm_s_ - enc_l_cm_s_) / b * dt;
    if (ds_e != 0 || dth_e != 0) {
        const double e = cfg_.robot.odom_error;
        const double ds = ds_e * (1 + odom_bias_s_) + e * 10.0 * std::sqrt(std::fabs(ds_e)) * rng_.normal();
        const double dth = dth_e * (1 + odom_bias_th_) + e * std::sqrt(std::fabs(dth_e)) * rng_.normal();
        const double mid = odom_.theta_rad + dth / 2;
        odom_.x_cm += ds * std::cos(mid);
        odom_.y_cm += ds * std::sin(mid);
        odom_.theta_rad = wrap_angle(odom_.theta_rad + dth);
    }

    // Pressing on a wall alternates between blocked steps and tiny moves into the last step's
    // slack, so a blocked episode only ends after 100 ms without a block.
    truth_.blocked = blocked;
    if (blocked) {
        if (now_ - last_blocked_us_ > 100000) blocked_since_us_ = now_;
        last_blocked_us_ = now_;
    }
    truth_.blocked_for_us = now_ - last_blocked_us_ <= 100000 ? last_blocked_us_ + cfg_.step_us - blocked_since_us_ : 0;
    truth_.stuck = truth_.blocked_for_us >= cfg_.robot.stuck_after_us;
    truth_.trans_cm_s = v_;
    truth_.rot_rad_s = w_;

    now_ += cfg_.step_us;
    ++step_index_;
    update_goal();
    record();
}

}  // namespace hal::sim
