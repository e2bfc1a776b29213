// The simulated robot: where it fits (walls, goal posts, ball clearance) and one step of its
// motion under P2OS limits, with slip, odometry noise and wall contact. See docs/sim.md.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"

namespace hal::sim {
using namespace world_geometry;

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

}  // namespace hal::sim
