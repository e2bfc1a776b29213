// Physics of the simulated field: robot kinematics under P2OS limits, slip, odometry noise,
// wall contact, the fork, the rolling ball and the goal. See docs/sim.md for the model.
#include "hal/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hal::sim {
namespace {

using world_geometry::Capsule;
using world_geometry::Rect;
using world_geometry::RobotShape;
using world_geometry::Seg;
constexpr int kWalls = World::kWalls;
constexpr int kSlipEvery = 10;  // physics steps per slip update
// Margin of the bounding tests that skip an exact distance test: far above the rounding of the
// few operations between the bound and the exact figure, far below anything physical.
constexpr double kBoundMargin_cm = 1e-6;

// The enclosure as segments: side walls, back wall, the end wall either side of the mouth and
// the goal box (two sides and the back).
void wall_segments(const FieldConfig& f, Seg out[kWalls]) {
    const double X = f.length_cm / 2, Y = f.width_cm / 2, G = f.goal_width_cm / 2;
    const double B = X + f.goal_depth_cm;
    out[0] = {-X, -Y, X, -Y};
    out[1] = {-X, Y, X, Y};
    out[2] = {-X, -Y, -X, Y};
    out[3] = {X, G, X, Y};
    out[4] = {X, -Y, X, -G};
    out[5] = {X, G, B, G};
    out[6] = {X, -G, B, -G};
    out[7] = {B, -G, B, G};
}

void closest_on_segment(const Seg& s, double px, double py, double& qx, double& qy) {
    const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((px - s.x0) * dx + (py - s.y0) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    qx = s.x0 + t * dx;
    qy = s.y0 + t * dy;
}

bool inside_region(const FieldConfig& f, double x, double y) {
    const double X = f.length_cm / 2, Y = f.width_cm / 2, G = f.goal_width_cm / 2;
    if (std::fabs(x) <= X && std::fabs(y) <= Y) return true;
    return x >= X && x <= X + f.goal_depth_cm && std::fabs(y) <= G;
}

RobotShape robot_shape(const WorldConfig& c) {
    const RobotConfig& r = c.robot;
    RobotShape s{};
    const double front = r.body_offset_cm + r.body_length_cm / 2;
    const double back = r.body_offset_cm - r.body_length_cm / 2;
    const double half_w = r.body_width_cm / 2;
    const double face = front + r.fork_pad_cm;
    const double slot = r.fork_slot_cm / 2, th = r.fork_thickness_cm;
    s.rects[0] = {back, -half_w, front, half_w};
    s.rects[1] = {front, -(slot + th), face, slot + th};
    s.pocket_x = face + c.ball.radius_cm;
    const double tip = face + r.fork_length_cm;
    const double bend = std::min(s.pocket_x, tip);
    const double ya = slot + th / 2;
    s.caps[0] = {front, ya, bend, ya, th / 2};
    s.caps[1] = {bend, ya, tip, ya + r.fork_flare_cm, th / 2};
    s.caps[2] = {front, -ya, bend, -ya, th / 2};
    s.caps[3] = {bend, -ya, tip, -(ya + r.fork_flare_cm), th / 2};
    s.tip_x = tip + th / 2;
    s.tip_y = ya + r.fork_flare_cm + th / 2;
    return s;
}

// Signed distance from point p to a rect (negative inside) with the outward normal.
double rect_distance(const Rect& r, double px, double py, double& nx, double& ny, double& qx,
                     double& qy) {
    qx = std::clamp(px, r.x0, r.x1);
    qy = std::clamp(py, r.y0, r.y1);
    const double dx = px - qx, dy = py - qy;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d > 1e-9) {
        nx = dx / d;
        ny = dy / d;
        return d;
    }
    // Inside: leave through the nearest face.
    const double faces[4] = {px - r.x0, r.x1 - px, py - r.y0, r.y1 - py};
    int best = 0;
    for (int i = 1; i < 4; ++i)
        if (faces[i] < faces[best]) best = i;
    static constexpr double kN[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    nx = kN[best][0];
    ny = kN[best][1];
    qx = best == 0 ? r.x0 : best == 1 ? r.x1 : px;
    qy = best == 2 ? r.y0 : best == 3 ? r.y1 : py;
    return -faces[best];
}

double capsule_distance(const Capsule& c, double px, double py, double& nx, double& ny,
                        double& qx, double& qy) {
    Seg s{c.x0, c.y0, c.x1, c.y1};
    double sx, sy;
    closest_on_segment(s, px, py, sx, sy);
    const double dx = px - sx, dy = py - sy;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d > 1e-9) {
        nx = dx / d;
        ny = dy / d;
    } else {
        nx = 1;
        ny = 0;
    }
    qx = sx + nx * c.radius;
    qy = sy + ny * c.radius;
    return d - c.radius;
}

// c, s: cos and sin of p.theta_rad.
void to_robot(const Pose2& p, double c, double s, double x, double y, double& rx, double& ry) {
    const double dx = x - p.x_cm, dy = y - p.y_cm;
    rx = c * dx + s * dy;
    ry = -s * dx + c * dy;
}

void to_world(const Pose2& p, double c, double s, double rx, double ry, double& x, double& y) {
    x = p.x_cm + c * rx - s * ry;
    y = p.y_cm + s * rx + c * ry;
}

void to_robot(const Pose2& p, double x, double y, double& rx, double& ry) {
    to_robot(p, std::cos(p.theta_rad), std::sin(p.theta_rad), x, y, rx, ry);
}

double wrap_angle(double a) {
    while (a > M_PI) a -= 2 * M_PI;
    while (a <= -M_PI) a += 2 * M_PI;
    return a;
}

}  // namespace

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

bool World::fits(const Pose2& p) const {
    const FieldConfig& f = cfg_.field;
    double cs = 0, sn = 0;
    bool have_trig = false;
    if (!(std::fabs(p.x_cm) <= fit_inner_x_ && std::fabs(p.y_cm) <= fit_inner_y_)) {
        const Rect& b = shape_.rects[0];
        const double pts[6][2] = {{b.x0, b.y0}, {b.x0, b.y1}, {b.x1, b.y0},
                                  {b.x1, b.y1}, {shape_.tip_x, shape_.tip_y}, {shape_.tip_x, -shape_.tip_y}};
        cos_sin(p.theta_rad, cs, sn);
        have_trig = true;
        for (const auto& q : pts) {
            const double x = p.x_cm + cs * q[0] - sn * q[1], y = p.y_cm + sn * q[0] + cs * q[1];
            if (!inside_region(f, x, y)) return false;
        }
    }
    const double X = f.length_cm / 2, G = f.goal_width_cm / 2;
    if ((p.x_cm - X) * (p.x_cm - X) > fit_post_clear2_) return true;
    if (!have_trig) cos_sin(p.theta_rad, cs, sn);
    for (double py : {G, -G}) {
        double rx, ry, nx, ny, qx, qy;
        to_robot(p, cs, sn, X, py, rx, ry);
        // rect_distance is negative only strictly inside the rect, capsule_distance only within
        // the radius of the segment, so nothing outside their boxes (grown by the radius).
        for (const Rect& r : shape_.rects) {
            if (!(rx > r.x0 && rx < r.x1 && ry > r.y0 && ry < r.y1)) continue;
            if (rect_distance(r, rx, ry, nx, ny, qx, qy) < 0) return false;
        }
        for (const Capsule& cp : shape_.caps) {
            const double g = cp.radius + kBoundMargin_cm;
            if (rx < std::min(cp.x0, cp.x1) - g || rx > std::max(cp.x0, cp.x1) + g ||
                ry < std::min(cp.y0, cp.y1) - g || ry > std::max(cp.y0, cp.y1) + g)
                continue;
            if (capsule_distance(cp, rx, ry, nx, ny, qx, qy) < 0) return false;
        }
    }
    return true;
}

double World::pocket_x_cm(const WorldConfig& c) { return robot_shape(c).pocket_x; }

bool World::robot_fits(const WorldConfig& c, const Pose2& p) {
    const RobotShape s = robot_shape(c);
    const Rect& b = s.rects[0];
    const double pts[6][2] = {{b.x0, b.y0}, {b.x0, b.y1}, {b.x1, b.y0},
                              {b.x1, b.y1}, {s.tip_x, s.tip_y}, {s.tip_x, -s.tip_y}};
    const double cs = std::cos(p.theta_rad), sn = std::sin(p.theta_rad);
    double reach2 = 0;
    for (const auto& q : pts) {
        const double x = p.x_cm + cs * q[0] - sn * q[1], y = p.y_cm + sn * q[0] + cs * q[1];
        if (!inside_region(c.field, x, y)) return false;
        reach2 = std::max(reach2, q[0] * q[0] + q[1] * q[1]);
    }
    // The goal posts are the only wall corners that can poke into the robot.
    const double X = c.field.length_cm / 2, G = c.field.goal_width_cm / 2;
    if ((p.x_cm - X) * (p.x_cm - X) > reach2 + 2 * std::sqrt(reach2) * G + G * G) return true;
    for (double py : {G, -G}) {
        double rx, ry, nx, ny, qx, qy;
        to_robot(p, X, py, rx, ry);
        for (const Rect& r : s.rects)
            if (rect_distance(r, rx, ry, nx, ny, qx, qy) < 0) return false;
        for (const Capsule& cp : s.caps)
            if (capsule_distance(cp, rx, ry, nx, ny, qx, qy) < 0) return false;
    }
    return true;
}

bool World::ball_fits(const WorldConfig& c, double x, double y) {
    if (!inside_region(c.field, x, y)) return false;
    Seg segs[kWalls];
    wall_segments(c.field, segs);
    for (const Seg& s : segs) {
        double qx, qy;
        closest_on_segment(s, x, y, qx, qy);
        if (std::hypot(x - qx, y - qy) < c.ball.radius_cm) return false;
    }
    return true;
}

double World::ball_clearance(const WorldConfig& c, const Pose2& robot, double x, double y) {
    const RobotShape s = robot_shape(c);
    double rx, ry;
    to_robot(robot, x, y, rx, ry);
    double best = 1e30, nx, ny, qx, qy;
    for (const Rect& r : s.rects) best = std::min(best, rect_distance(r, rx, ry, nx, ny, qx, qy));
    for (const Capsule& cp : s.caps)
        best = std::min(best, capsule_distance(cp, rx, ry, nx, ny, qx, qy));
    return best - c.ball.radius_cm;
}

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

void World::robot_step(double dt, Pose2& next, bool& blocked) {
    const RobotConfig& r = cfg_.robot;
    // P2OS-style limits: "accel" while speeding up in the current direction, "decel" otherwise.
    const double dv = v_target_ - v_;
    const bool speeding_up = v_ == 0 || (v_ > 0 && dv > 0) || (v_ < 0 && dv < 0);
    const double dv_max = (speeding_up ? r.trans_accel_cm_s2 : r.trans_decel_cm_s2) * dt;
    v_ += std::clamp(dv, -dv_max, dv_max);
    const double dw_max = r.rot_accel_rad_s2 * dt;
    w_ += std::clamp(w_target_ - w_, -dw_max, dw_max);

    const double b = r.track_cm;
    const double vl = v_ - w_ * b / 2, vr = v_ + w_ * b / 2;
    if (r.slip_sigma > 0 && step_index_ % kSlipEvery == 0) {
        // Slip wanders slowly (tau ~ 0.5 s): drawing it every few steps is enough.
        slip_l_ = slip_l_ * slip_phi_ + slip_k_ * rng_.normal();
        slip_r_ = slip_r_ * slip_phi_ + slip_k_ * rng_.normal();
    }
    const double gl = vl * (1 - slip_l_), gr = vr * (1 - slip_r_);
    const double ds = 0.5 * (gl + gr) * dt, dth = (gr - gl) / b * dt;

    auto moved = [&](double d, double a) {
        Pose2 p = pose_;
        const double mid = p.theta_rad + a / 2;
        double c, s;
        cos_sin(mid, c, s);
        p.x_cm += d * c;
        p.y_cm += d * s;
        p.theta_rad = wrap_angle(p.theta_rad + a);
        return p;
    };
    enc_l_cm_s_ = vl;
    enc_r_cm_s_ = vr;
    stall_l_ = stall_r_ = false;
    next = moved(ds, dth);
    if (ds == 0 && dth == 0) return;
    if (fits(next)) return;

    // Against a wall: keep what part of the motion still fits; the wheels that cannot turn stall.
    blocked = true;
    const Pose2 rot_only = moved(0, dth), trans_only = moved(ds, 0);
    if (dth != 0 && fits(rot_only)) {
        next = rot_only;
        v_ = 0;
        enc_l_cm_s_ = -w_ * b / 2;
        enc_r_cm_s_ = w_ * b / 2;
    } else if (ds != 0 && fits(trans_only)) {
        next = trans_only;
        w_ = 0;
        enc_l_cm_s_ = enc_r_cm_s_ = v_;
    } else {
        next = pose_;
        v_ = w_ = 0;
        enc_l_cm_s_ = enc_r_cm_s_ = 0;
    }
    // A wheel stalls when it is driven (by the setpoint) but cannot turn as asked.
    const double tl = v_target_ - w_target_ * b / 2, tr = v_target_ + w_target_ * b / 2;
    stall_l_ = std::fabs(tl) > 0.5 && std::fabs(enc_l_cm_s_ - tl) > 0.5 * std::fabs(tl);
    stall_r_ = std::fabs(tr) > 0.5 && std::fabs(enc_r_cm_s_ - tr) > 0.5 * std::fabs(tr);
}

bool World::ball_hits_wall(double x, double y, double tol) const {
    const double r = cfg_.ball.radius_cm;
    if (std::fabs(x) < cfg_.field.length_cm / 2 - r && std::fabs(y) < cfg_.field.width_cm / 2 - r) return false;
    const double lim = cfg_.ball.radius_cm - tol;
    for (int k = 0; k < kWalls; ++k) {
        const Seg& s = walls_[k];
        // The distance to an axis-parallel segment is at least the offset across it.
        if (wall_along_x_[k] && std::fabs(y - s.y0) > lim + kBoundMargin_cm) continue;
        if (wall_along_y_[k] && std::fabs(x - s.x0) > lim + kBoundMargin_cm) continue;
        double qx, qy;
        closest_on_segment(s, x, y, qx, qy);
        if (std::hypot(x - qx, y - qy) < lim) return true;
    }
    return false;
}

void World::ball_walls(double& x, double& y, double& vx, double& vy, double e_wall) const {
    const double r = cfg_.ball.radius_cm;
    if (std::fabs(x) < cfg_.field.length_cm / 2 - r && std::fabs(y) < cfg_.field.width_cm / 2 - r) return;
    std::uint64_t key[5];
    const double in[5] = {x, y, vx, vy, e_wall};
    std::memcpy(key, in, sizeof key);
    for (const WallMemo& m : wall_memo_)
        if (m.valid && std::memcmp(m.in, key, sizeof key) == 0) {
            x = m.out[0], y = m.out[1], vx = m.out[2], vy = m.out[3];
            return;
        }
    for (int k = 0; k < kWalls; ++k) {
        const Seg& s = walls_[k];
        // The distance to an axis-parallel segment is at least the offset across it.
        if (wall_along_x_[k] && std::fabs(y - s.y0) > r + kBoundMargin_cm) continue;
        if (wall_along_y_[k] && std::fabs(x - s.x0) > r + kBoundMargin_cm) continue;
        const double e = k >= 5 ? cfg_.field.goal_restitution : e_wall;
        double qx, qy;
        closest_on_segment(s, x, y, qx, qy);
        const double dx = x - qx, dy = y - qy;
        const double d = std::sqrt(dx * dx + dy * dy);
        if (d >= r || d < 1e-9) continue;
        const double nx = dx / d, ny = dy / d;
        x = qx + nx * r;
        y = qy + ny * r;
        const double vn = vx * nx + vy * ny;
        if (vn < 0) {
            vx -= (1 + e) * vn * nx;
            vy -= (1 + e) * vn * ny;
        }
    }
    WallMemo& m = wall_memo_[wall_memo_next_];
    wall_memo_next_ ^= 1;
    std::memcpy(m.in, key, sizeof key);
    m.out[0] = x, m.out[1] = y, m.out[2] = vx, m.out[3] = vy;
    m.valid = true;
}

bool World::ball_robot(const Pose2& p, double v, double w, double& x, double& y, double& vx,
                       double& vy) const {
    const RobotShape& s = shape_;
    const double r = cfg_.ball.radius_cm, e = cfg_.robot.restitution;
    // Nothing to do beyond the robot's reach (fork tips are its farthest points).
    const double reach = ball_reach_;
    if ((x - p.x_cm) * (x - p.x_cm) + (y - p.y_cm) * (y - p.y_cm) > reach * reach) return false;
    double c, sn;
    cos_sin(p.theta_rad, c, sn);
    bool contact = false;
    // The ball in the robot frame; a pure function of x, y, so redone only after a contact
    // moved the ball.
    double rx, ry;
    to_robot(p, c, sn, x, y, rx, ry);
    auto resolve = [&](double dist, double nx, double ny, double qx, double qy) {
        if (dist >= r) return;
        contact = true;
        const double nwx = c * nx - sn * ny, nwy = sn * nx + c * ny;
        x += nwx * (r - dist);
        y += nwy * (r - dist);
        double qwx, qwy;
        to_world(p, c, sn, qx, qy, qwx, qwy);
        const double svx = v * c - w * (qwy - p.y_cm), svy = v * sn + w * (qwx - p.x_cm);
        const double vn = (vx - svx) * nwx + (vy - svy) * nwy;
        if (vn < 0) {
            vx -= (1 + e) * vn * nwx;
            vy -= (1 + e) * vn * nwy;
        }
        to_robot(p, c, sn, x, y, rx, ry);
    };
    // A shape whose box, grown by the ball radius, does not hold the ball's centre cannot touch
    // it: the exact distance is at least the offset outside the box, so resolve() would do nothing.
    const double grow = r + kBoundMargin_cm;
    for (const Rect& rc : s.rects) {
        double nx, ny, qx, qy;
        if (rx < rc.x0 - grow || rx > rc.x1 + grow || ry < rc.y0 - grow || ry > rc.y1 + grow) continue;
        const double d = rect_distance(rc, rx, ry, nx, ny, qx, qy);
        resolve(d, nx, ny, qx, qy);
    }
    for (const Capsule& cp : s.caps) {
        double nx, ny, qx, qy;
        const double g = grow + cp.radius;
        if (rx < std::min(cp.x0, cp.x1) - g || rx > std::max(cp.x0, cp.x1) + g ||
            ry < std::min(cp.y0, cp.y1) - g || ry > std::max(cp.y0, cp.y1) + g)
            continue;
        const double d = capsule_distance(cp, rx, ry, nx, ny, qx, qy);
        resolve(d, nx, ny, qx, qy);
    }
    return contact;
}

void World::ball_step(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked) {
    const RobotConfig& rc = cfg_.robot;
    const double pocket = shape_.pocket_x;
    const double half_play = rc.fork_slot_cm / 2 - cfg_.ball.radius_cm;
    auto pocket_velocity = [&](const Pose2& p, double& vx, double& vy) {
        double px, py, c, s;
        cos_sin(p.theta_rad, c, s);
        to_world(p, c, s, pocket, held_y_, px, py);
        vx = v_ * c - w_ * (py - p.y_cm);
        vy = v_ * s + w_ * (px - p.x_cm);
    };
    auto pocket_at = [&](const Pose2& p, double y, double& px, double& py) {
        double c, s;
        cos_sin(p.theta_rad, c, s);
        to_world(p, c, s, pocket, y, px, py);
    };

    if (held_) {
        // The pocket lip holds the ball until the pull-out (centripetal need of the turn plus
        // braking) exceeds what it can give while the ball is fast enough to roll over the lip:
        // a shot is a hard stop after a fast run; a gentle stop or turn keeps the ball.
        const double a_fwd = (v_ - truth_.trans_cm_s) / dt;
        const double pull = w_ * w_ * pocket + std::max(0.0, -a_fwd);
        double px, py;
        pocket_at(pose, held_y_, px, py);
        if (ball_hits_wall(px, py, 0.05)) {
            // The ball is pinned between fork and wall: the robot cannot move that way.
            pose = old_pose;
            v_ = w_ = 0;
            enc_l_cm_s_ = enc_r_cm_s_ = 0;
            stall_l_ = stall_r_ = true;
            blocked = true;
            pocket_at(pose, held_y_, px, py);
        }
        const double pocket_speed = std::hypot(truth_.trans_cm_s, truth_.rot_rad_s * pocket);
        if (pull > rc.hold_accel_cm_s2 && pocket_speed >= rc.release_speed_cm_s) {
            held_ = false;
            capture_armed_ = false;  // not again until it has left the pocket
            // Leaves with the pocket's velocity before this step's change of speed.
            const double tv = truth_.trans_cm_s, tw = truth_.rot_rad_s;
            double c, s;
            cos_sin(pose.theta_rad, c, s);
            bvx_ = tv * c - tw * (py - pose.y_cm);
            bvy_ = tv * s + tw * (px - pose.x_cm);
        } else {
            pocket_velocity(pose, bvx_, bvy_);
        }
        bx_ = px;
        by_ = py;
        return;
    }

    const double dec = cfg_.ball.rolling_decel_cm_s2 * dt;
    // A ball at rest: hypot would give 0 <= dec (dec >= 0, check_config) and the branch below
    // the same +0 speeds.
    const double speed = bvx_ == 0 && bvy_ == 0 ? 0.0 : std::hypot(bvx_, bvy_);
    if (speed <= dec) {
        bvx_ = bvy_ = 0;
    } else {
        bvx_ *= (speed - dec) / speed;
        bvy_ *= (speed - dec) / speed;
    }
    bx_ += bvx_ * dt;
    by_ += bvy_ * dt;
    ball_walls(bx_, by_, bvx_, bvy_, cfg_.ball.wall_restitution);
    bool squeezed = false;
    if (ball_robot(pose, v_, w_, bx_, by_, bvx_, bvy_) && ball_hits_wall(bx_, by_, 0.0)) {
        // Between robot and wall: alternate the two contacts so that an oblique push slides the
        // ball along the wall; only when they keep fighting (a squeeze) does the ball stop the
        // robot.
        for (int k = 0; k < 4; ++k) {
            ball_walls(bx_, by_, bvx_, bvy_, cfg_.ball.wall_restitution);
            if (!ball_robot(pose, v_, w_, bx_, by_, bvx_, bvy_)) break;
        }
        squeezed = ball_hits_wall(bx_, by_, 0.3);
    }
    if (squeezed) {
        // Squeezed against a wall: the ball stops the robot.
        pose = old_pose;
        v_ = w_ = 0;
        enc_l_cm_s_ = enc_r_cm_s_ = 0;
        stall_l_ = stall_r_ = true;
        blocked = true;
        ball_walls(bx_, by_, bvx_, bvy_, cfg_.ball.wall_restitution);
        ball_robot(pose, 0, 0, bx_, by_, bvx_, bvy_);
    }

    // Far from (or too near) the centre for the pocket: no rotation needed to say so.
    const double dx = bx_ - pose.x_cm, dy = by_ - pose.y_cm, dist2 = dx * dx + dy * dy;
    if (dist2 > pocket_far2_ || dist2 < pocket_near2_) {
        capture_armed_ = true;
        return;
    }
    double rx, ry, pc, ps;
    cos_sin(pose.theta_rad, pc, ps);
    to_robot(pose, pc, ps, bx_, by_, rx, ry);
    const bool in_pocket = std::fabs(rx - pocket) <= 1.0 && std::fabs(ry) <= half_play + 0.5;
    if (!in_pocket) capture_armed_ = true;
    if (in_pocket && capture_armed_) {
        double pvx, pvy;
        held_y_ = std::clamp(ry, -half_play, half_play);
        pocket_velocity(pose, pvx, pvy);
        if (std::hypot(bvx_ - pvx, bvy_ - pvy) < rc.capture_speed_cm_s) {
            held_ = true;
            to_world(pose, pc, ps, pocket, held_y_, bx_, by_);
            bvx_ = pvx;
            bvy_ = pvy;
        }
    }
}

}  // namespace hal::sim
