// Kinematics of the virtual ball (see virtual_ball.hpp and docs/hil.md): the same contact, hold
// and release rules as hal::sim::World, but with the robot's pose imposed from odometry instead
// of simulated, so the ball can never stop the robot (there is nothing real to stop it).
#include "hal/hil/virtual_ball.hpp"

#include <algorithm>
#include <cmath>

namespace hal::hil {
namespace {

using hal::sim::Pose2;

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

Pose2 lerp(const Pose2& a, const Pose2& b, double f) {
    Pose2 p;
    p.x_cm = a.x_cm + (b.x_cm - a.x_cm) * f;
    p.y_cm = a.y_cm + (b.y_cm - a.y_cm) * f;
    p.theta_rad = wrap_pi(a.theta_rad + wrap_pi(b.theta_rad - a.theta_rad) * f);
    return p;
}

}  // namespace

VirtualBall::VirtualBall(const hal::sim::WorldConfig& world)
    : cfg_(world), pocket_x_cm_(hal::sim::World::pocket_x_cm(world)) {}

void VirtualBall::place(double x_cm, double y_cm, const Pose2& robot, Micros t_us) {
    s_ = VirtualBallState{};
    s_.x_cm = x_cm;
    s_.y_cm = y_cm;
    last_pose_ = robot;
    last_t_us_ = t_us;
    held_y_cm_ = 0;
    capture_armed_ = true;
    was_in_goal_ = false;
}

void VirtualBall::pocket_world(const Pose2& p, double& x, double& y) const {
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    x = p.x_cm + c * pocket_x_cm_ - s * held_y_cm_;
    y = p.y_cm + s * pocket_x_cm_ + c * held_y_cm_;
}

void VirtualBall::update(const Pose2& robot, const BodySpeed& speed, double fwd_accel_cm_s2, Micros t_us) {
    if (t_us <= last_t_us_) {
        last_pose_ = robot;
        return;
    }
    const Micros span = t_us - last_t_us_;
    const int n = static_cast<int>((span + kStepUs - 1) / kStepUs);
    const double dt = static_cast<double>(span) * 1e-6 / n;
    for (int i = 1; i <= n; ++i)
        step(dt, lerp(last_pose_, robot, static_cast<double>(i) / n), speed, fwd_accel_cm_s2);
    last_pose_ = robot;
    last_t_us_ = t_us;
}

// Field walls with the goal mouth open into a shallow box; the box walls are padded.
void VirtualBall::walls() {
    const double r = cfg_.ball.radius_cm;
    const double X = cfg_.field.length_cm / 2, Y = cfg_.field.width_cm / 2;
    const double G = cfg_.field.goal_width_cm / 2, D = cfg_.field.goal_depth_cm;
    const double ew = cfg_.ball.wall_restitution, eg = cfg_.field.goal_restitution;
    auto bounce = [](double& pos, double& vel, double limit, double sign, double e) {
        // sign +1: pos must stay <= limit; -1: pos must stay >= limit.
        if (sign * (pos - limit) <= 0) return;
        pos = limit;
        if (sign * vel > 0) vel = -e * vel;
    };
    if (s_.x_cm > X - r && std::fabs(s_.y_cm) <= G - r) {
        // In the mouth or the box: the box's side and back walls.
        bounce(s_.x_cm, s_.vx_cm_s, X + D - r, +1, eg);
        if (s_.x_cm > X) {
            bounce(s_.y_cm, s_.vy_cm_s, G - r, +1, eg);
            bounce(s_.y_cm, s_.vy_cm_s, -(G - r), -1, eg);
        }
    } else if (s_.x_cm > X) {
        // Inside the box but against a side wall (came in at an angle).
        bounce(s_.y_cm, s_.vy_cm_s, G - r, +1, eg);
        bounce(s_.y_cm, s_.vy_cm_s, -(G - r), -1, eg);
        bounce(s_.x_cm, s_.vx_cm_s, X + D - r, +1, eg);
    } else {
        bounce(s_.x_cm, s_.vx_cm_s, X - r, +1, ew);
    }
    bounce(s_.x_cm, s_.vx_cm_s, -(X - r), -1, ew);
    if (s_.x_cm <= X) {
        bounce(s_.y_cm, s_.vy_cm_s, Y - r, +1, ew);
        bounce(s_.y_cm, s_.vy_cm_s, -(Y - r), -1, ew);
    }
}

bool VirtualBall::robot_contact(const Pose2& p, const BodySpeed& speed) {
    using hal::sim::World;
    const double c0 = World::ball_clearance(cfg_, p, s_.x_cm, s_.y_cm);
    if (c0 >= 0) return false;
    // Normal from the clearance gradient (the body and fork are rectangles and capsules).
    const double h = 0.05;
    double nx = World::ball_clearance(cfg_, p, s_.x_cm + h, s_.y_cm) -
                World::ball_clearance(cfg_, p, s_.x_cm - h, s_.y_cm);
    double ny = World::ball_clearance(cfg_, p, s_.x_cm, s_.y_cm + h) -
                World::ball_clearance(cfg_, p, s_.x_cm, s_.y_cm - h);
    const double len = std::hypot(nx, ny);
    if (len < 1e-12) {
        nx = s_.x_cm - p.x_cm;
        ny = s_.y_cm - p.y_cm;
        const double l2 = std::hypot(nx, ny);
        nx = l2 > 1e-9 ? nx / l2 : 1.0;
        ny = l2 > 1e-9 ? ny / l2 : 0.0;
    } else {
        nx /= len;
        ny /= len;
    }
    s_.x_cm -= nx * c0;
    s_.y_cm -= ny * c0;
    // Velocity of the robot's surface where it touches the ball.
    const double qx = s_.x_cm - nx * cfg_.ball.radius_cm, qy = s_.y_cm - ny * cfg_.ball.radius_cm;
    const double v = speed.trans_cm_s, w = speed.rot_rad_s;
    const double svx = v * std::cos(p.theta_rad) - w * (qy - p.y_cm);
    const double svy = v * std::sin(p.theta_rad) + w * (qx - p.x_cm);
    const double vn = (s_.vx_cm_s - svx) * nx + (s_.vy_cm_s - svy) * ny;
    if (vn < 0) {
        const double e = cfg_.robot.restitution;
        s_.vx_cm_s -= (1 + e) * vn * nx;
        s_.vy_cm_s -= (1 + e) * vn * ny;
    }
    ++s_.contacts;
    return true;
}

// A goal is the whole ball behind the goal line (held or not); each entry counts once, and
// leaving needs the ball clear of the box by a centimetre, so one goal jittering on the line
// counts once.
void VirtualBall::update_goal() {
    const double X = cfg_.field.length_cm / 2, r = cfg_.ball.radius_cm;
    if (!was_in_goal_ && s_.x_cm - r > X) {
        ++s_.goals;
        was_in_goal_ = true;
    } else if (was_in_goal_ && s_.x_cm - r < X - 1.0) {
        was_in_goal_ = false;
    }
    s_.in_goal = s_.x_cm - r > X;
}

void VirtualBall::step(double dt, const Pose2& pose, const BodySpeed& speed, double fwd_accel) {
    const hal::sim::RobotConfig& rc = cfg_.robot;
    const double r = cfg_.ball.radius_cm;
    const double half_play = rc.fork_slot_cm / 2 - r;
    const double v = speed.trans_cm_s, w = speed.rot_rad_s;
    auto pocket_velocity = [&](double px, double py, double& vx, double& vy) {
        vx = v * std::cos(pose.theta_rad) - w * (py - pose.y_cm);
        vy = v * std::sin(pose.theta_rad) + w * (px - pose.x_cm);
    };

    if (s_.held) {
        double px, py;
        pocket_world(pose, px, py);
        // As in the simulator: the pocket lip holds the ball until the pull-out (the turn's
        // centripetal need plus braking) exceeds hold_accel while the pocket is fast enough for
        // the ball to roll over the lip. A shot is a hard stop after a fast run.
        const double pull = w * w * pocket_x_cm_ + std::max(0.0, -fwd_accel);
        const double pocket_speed = std::hypot(v, w * pocket_x_cm_);
        s_.x_cm = px;
        s_.y_cm = py;
        pocket_velocity(px, py, s_.vx_cm_s, s_.vy_cm_s);
        if (pull > rc.hold_accel_cm_s2 && pocket_speed >= rc.release_speed_cm_s) {
            s_.held = false;
            capture_armed_ = false;  // not again until it has left the pocket
            ++s_.releases;           // leaves with the pocket's velocity
        } else {
            const double hx = s_.x_cm, hy = s_.y_cm;
            walls();
            if (std::fabs(hx - s_.x_cm) > 1e-9 || std::fabs(hy - s_.y_cm) > 1e-9) {
                // A real robot is not stopped by a virtual wall: the ball is squeezed out.
                s_.held = false;
                capture_armed_ = false;
            }
            update_goal();
            return;
        }
    }

    const double sp = std::hypot(s_.vx_cm_s, s_.vy_cm_s);
    const double dec = cfg_.ball.rolling_decel_cm_s2 * dt;
    if (sp <= dec) {
        s_.vx_cm_s = s_.vy_cm_s = 0;
    } else {
        s_.vx_cm_s *= (sp - dec) / sp;
        s_.vy_cm_s *= (sp - dec) / sp;
    }
    s_.x_cm += s_.vx_cm_s * dt;
    s_.y_cm += s_.vy_cm_s * dt;
    walls();
    const double vx_before = s_.vx_cm_s, vy_before = s_.vy_cm_s;
    const bool contact = robot_contact(pose, speed);
    if (contact) walls();

    update_goal();

    const double c = std::cos(pose.theta_rad), sn = std::sin(pose.theta_rad);
    const double dx = s_.x_cm - pose.x_cm, dy = s_.y_cm - pose.y_cm;
    const double rx = c * dx + sn * dy, ry = -sn * dx + c * dy;
    const bool in_pocket = std::fabs(rx - pocket_x_cm_) <= 1.0 && std::fabs(ry) <= half_play + 0.5;
    if (!in_pocket) capture_armed_ = true;
    if (in_pocket && capture_armed_) {
        const double keep_y = held_y_cm_;
        held_y_cm_ = std::clamp(ry, -half_play, half_play);
        double px, py, pvx, pvy;
        pocket_world(pose, px, py);
        pocket_velocity(px, py, pvx, pvy);
        // The pad soaks up an impact slower than capture_speed; a faster one (judged on the
        // speeds before this step's bounce) kicks the ball out, not to be caught on the rebound.
        const double impact = contact ? std::hypot(vx_before - pvx, vy_before - pvy)
                                      : std::hypot(s_.vx_cm_s - pvx, s_.vy_cm_s - pvy);
        if (impact >= rc.capture_speed_cm_s) capture_armed_ = false;
        if (impact < rc.capture_speed_cm_s) {
            s_.held = true;
            s_.x_cm = px;
            s_.y_cm = py;
            s_.vx_cm_s = pvx;
            s_.vy_cm_s = pvy;
        } else {
            held_y_cm_ = keep_y;
        }
    }
}

}  // namespace hal::hil
