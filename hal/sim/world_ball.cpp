// The simulated ball: where it fits, walls and robot contact (the fork, the pocket), rolling with
// friction, and one step of it, held or free. See docs/sim.md.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"

namespace hal::sim {
using namespace world_geometry;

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

void World::pocket_velocity(const Pose2& p, double& vx, double& vy) const {
    double px, py, c, s;
    cos_sin(p.theta_rad, c, s);
    to_world(p, c, s, shape_.pocket_x, held_y_, px, py);
    vx = v_ * c - w_ * (py - p.y_cm);
    vy = v_ * s + w_ * (px - p.x_cm);
}

void World::pocket_at(const Pose2& p, double y, double& px, double& py) const {
    double c, s;
    cos_sin(p.theta_rad, c, s);
    to_world(p, c, s, shape_.pocket_x, y, px, py);
}

void World::pin_robot(const Pose2& old_pose, Pose2& pose, bool& blocked) {
    pose = old_pose;
    v_ = w_ = 0;
    enc_l_cm_s_ = enc_r_cm_s_ = 0;
    stall_l_ = stall_r_ = true;
    blocked = true;
}

void World::held_ball_step(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked) {
    const RobotConfig& rc = cfg_.robot;
    const double pocket = shape_.pocket_x;
    // The pocket lip holds the ball until the pull-out (centripetal need of the turn plus
    // braking) exceeds what it can give while the ball is fast enough to roll over the lip:
    // a shot is a hard stop after a fast run; a gentle stop or turn keeps the ball.
    const double a_fwd = (v_ - truth_.trans_cm_s) / dt;
    const double pull = w_ * w_ * pocket + std::max(0.0, -a_fwd);
    double px, py;
    pocket_at(pose, held_y_, px, py);
    if (ball_hits_wall(px, py, 0.05)) {
        // The ball is pinned between fork and wall: the robot cannot move that way.
        pin_robot(old_pose, pose, blocked);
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
}

void World::roll_ball(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked) {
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
        pin_robot(old_pose, pose, blocked);
        ball_walls(bx_, by_, bvx_, bvy_, cfg_.ball.wall_restitution);
        ball_robot(pose, 0, 0, bx_, by_, bvx_, bvy_);
    }
}

void World::try_capture(const Pose2& pose) {
    const double pocket = shape_.pocket_x;
    const double half_play = cfg_.robot.fork_slot_cm / 2 - cfg_.ball.radius_cm;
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
        if (std::hypot(bvx_ - pvx, bvy_ - pvy) < cfg_.robot.capture_speed_cm_s) {
            held_ = true;
            to_world(pose, pc, ps, pocket, held_y_, bx_, by_);
            bvx_ = pvx;
            bvy_ = pvy;
        }
    }
}

void World::ball_step(double dt, const Pose2& old_pose, Pose2& pose, bool& blocked) {
    if (held_) {
        held_ball_step(dt, old_pose, pose, blocked);
        return;
    }
    roll_ball(dt, old_pose, pose, blocked);
    try_capture(pose);
}

}  // namespace hal::sim
