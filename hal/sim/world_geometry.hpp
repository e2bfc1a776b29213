// The simulated field's geometry helpers, shared by the world's parts (world.cpp: state, time
// and the step; world_robot.cpp: the robot's motion and what fits; world_ball.cpp: the ball):
// enclosure segments, robot shape, signed distances and frame changes. Inline, as when they
// lived in one file. Not for other rooms: the public interface is world.hpp.
#pragma once
#include <algorithm>
#include <cmath>

#include "hal/sim/world.hpp"

namespace hal::sim::world_geometry {

constexpr int kWalls = World::kWalls;
constexpr int kSlipEvery = 10;  // physics steps per slip update
// Margin of the bounding tests that skip an exact distance test: far above the rounding of the
// few operations between the bound and the exact figure, far below anything physical.
constexpr double kBoundMargin_cm = 1e-6;

// The enclosure as segments: side walls, back wall, the end wall either side of the mouth and
// the goal box (two sides and the back).
inline void wall_segments(const FieldConfig& f, Seg out[kWalls]) {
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

inline void closest_on_segment(const Seg& s, double px, double py, double& qx, double& qy) {
    const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((px - s.x0) * dx + (py - s.y0) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    qx = s.x0 + t * dx;
    qy = s.y0 + t * dy;
}

inline bool inside_region(const FieldConfig& f, double x, double y) {
    const double X = f.length_cm / 2, Y = f.width_cm / 2, G = f.goal_width_cm / 2;
    if (std::fabs(x) <= X && std::fabs(y) <= Y) return true;
    return x >= X && x <= X + f.goal_depth_cm && std::fabs(y) <= G;
}

inline RobotShape robot_shape(const WorldConfig& c) {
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
inline double rect_distance(const Rect& r, double px, double py, double& nx, double& ny, double& qx,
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

inline double capsule_distance(const Capsule& c, double px, double py, double& nx, double& ny,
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
inline void to_robot(const Pose2& p, double c, double s, double x, double y, double& rx, double& ry) {
    const double dx = x - p.x_cm, dy = y - p.y_cm;
    rx = c * dx + s * dy;
    ry = -s * dx + c * dy;
}

inline void to_world(const Pose2& p, double c, double s, double rx, double ry, double& x, double& y) {
    x = p.x_cm + c * rx - s * ry;
    y = p.y_cm + s * rx + c * ry;
}

inline void to_robot(const Pose2& p, double x, double y, double& rx, double& ry) {
    to_robot(p, std::cos(p.theta_rad), std::sin(p.theta_rad), x, y, rx, ry);
}

inline double wrap_angle(double a) {
    while (a > M_PI) a -= 2 * M_PI;
    while (a <= -M_PI) a += 2 * M_PI;
    return a;
}

}  // namespace hal::sim::world_geometry
