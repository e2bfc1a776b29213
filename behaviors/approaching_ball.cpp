// Approaching ball, the servo module it shares with approaching goal, and the wall-square aim.
#include "behaviors/approaching_ball.hpp"

#include <cmath>

#include "behaviors/geometry/way_round.hpp"

namespace behaviors {

namespace {
float clampf(float v, float lim) { return v > lim ? lim : (v < -lim ? -lim : v); }
}  // namespace

MotionCommand servo(const ServoInput& in) {
    const float aim = in.aim_deg;
    float rot = clampf(in.gain * aim, in.max_rot);
    if (std::fabs(aim) > in.deadband && std::fabs(rot) < in.min_rot) rot = aim > 0 ? in.min_rot : -in.min_rot;
    float speed = in.max_mm_s;
    if (in.slow_cm > 0 && in.distance_cm < in.slow_cm) {
        const float d = in.distance_cm > 0 ? in.distance_cm : 0.0f;
        speed = in.min_mm_s + (in.max_mm_s - in.min_mm_s) * d / in.slow_cm;
    }
    if (std::fabs(aim) > in.turn_only) speed = 0;
    MotionCommand out;
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(speed));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(rot));
    return out;
}

void ApproachingBall::update(const vision::Percept& p, const Memory& m, const ApproachingBallConfig& cfg) {
    aim_off_deg_ = 0;
    if (cfg.wall_square_gain <= 0 || !p.ball.seen || m.ball_held || !m.wall.seen_now) return;
    const float d = p.ball.distance_cm;
    if (d < cfg.wall_square_min_cm || d > cfg.wall_square_max_cm) return;
    if (m.wall.bottom_row < static_cast<float>(p.ball.y0) - cfg.wall_ball_rows) return;  // wall behind, not at it
    // Angle to the wall's normal (+ = the robot must turn left to face the wall square, so the
    // point in front of the ball lies to the right): a pursuit aims toward that point.
    const float angle_deg = m.wall.tilt_deg * (d + 10.0f) / cfg.wall_tilt_scale_cm;
    aim_off_deg_ = clampf(-cfg.wall_square_gain * angle_deg, cfg.wall_square_max_deg);
}

ServoInput ApproachingBall::input(const Memory& m, const ApproachingBallConfig& cfg) const {
    ServoInput in;
    in.aim_deg = m.ball.bearing_deg + aim_off_deg_;
    in.distance_cm = m.ball.distance_cm;
    in.gain = cfg.approach_gain_deg_s_per_deg;
    in.max_rot = cfg.approach_max_rot_deg_s;
    in.min_rot = 0.0f;
    in.deadband = 0.0f;
    in.max_mm_s = cfg.approach_max_mm_s;
    in.min_mm_s = cfg.approach_min_mm_s;
    in.slow_cm = cfg.approach_slow_cm;
    in.turn_only = cfg.approach_turn_only_deg;
    return in;
}

MotionCommand ApproachingBall::toward(const Waypoint& w, const ApproachingBallConfig& cfg) {
    const float rot = clampf(cfg.approach_gain_deg_s_per_deg * w.bearing_deg, cfg.approach_max_rot_deg_s);
    float speed = 0;
    if (w.drive && std::fabs(w.bearing_deg) <= cfg.approach_turn_only_deg) {
        speed = 100.0f + 3.0f * w.distance_cm;
        if (speed > w.max_mm_s) speed = w.max_mm_s;
    }
    MotionCommand out;
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(speed));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(rot));
    return out;
}

}  // namespace behaviors
