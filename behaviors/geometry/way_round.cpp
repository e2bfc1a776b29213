// The way round a ball at a wall: a point off it along the wall's normal, then face the ball.
#include "behaviors/geometry/way_round.hpp"

#include <cmath>

namespace behaviors {

namespace {
// Bearing (deg, + = left) of the odometry-frame point (x, y) seen from pose q.
float bearing_deg_to(const Pose2f& q, float x, float y) {
    const float cs = std::cos(q.th_rad), sn = std::sin(q.th_rad), dx = x - q.x_cm, dy = y - q.y_cm;
    return std::atan2(-sn * dx + cs * dy, cs * dx + sn * dy) * 57.29578f;
}
}  // namespace

void WayRound::reset() {
    active_ = false;
    phase_ = 0;
    since_us_ = done_us_ = -1;
}

void WayRound::update(const Playback& pb, const GeometryConfig& gc, bool on, const vision::Percept& p, bool ball_held,
                      bool avoid_running, std::int64_t now_us) {
    const WayRoundConfig& cfg = gc.way_round;
    if (cfg.via_out_cm <= 0 || !on || ball_held) {
        active_ = false;
        return;
    }
    const WallMap& map = pb.map();
    const Pose2f q = pb.track().pose_at(now_us);
    const float cs = std::cos(q.th_rad), sn = std::sin(q.th_rad);
    // The ball in the odometry frame, from this percept.
    float bx = 0, by = 0;
    const bool ball = p.ball.seen && p.ball.range_ok;
    if (ball) {
        const Pose2f f = pb.track().pose_at(p.t_us);
        const float b = p.ball.bearing_deg * 0.017453293f;
        const float rx = gc.camera_x_cm + p.ball.distance_cm * std::cos(b), ry = p.ball.distance_cm * std::sin(b);
        bx = f.x_cm + std::cos(f.th_rad) * rx - std::sin(f.th_rad) * ry;
        by = f.y_cm + std::sin(f.th_rad) * rx + std::cos(f.th_rad) * ry;
    }
    if (active_) {
        if (now_us - since_us_ > cfg.via_timeout_us || (ball && std::hypot(bx - ball_x_, by - ball_y_) > 20.0f)) {
            active_ = false;
            done_us_ = now_us;  // given up: not again for this ball for a while
        }
    }
    // Once handed over, not again for the same ball for a while: the approach from the point
    // must not be called back out to it when it drifts a little off the way in.
    const bool recent =
        done_us_ >= 0 && now_us - done_us_ < cfg.via_timeout_us && std::hypot(bx - ball_x_, by - ball_y_) < 20.0f;
    if (!active_ && ball && !recent) {
        const float r = std::hypot(bx - q.x_cm, by - q.y_cm);
        int wall = -1;
        float dmin = 1e9f;
        for (int i = 0; i < map.size(); ++i) {
            const WallLine& L = map.line(i);
            const float d = L.nx * bx + L.ny * by - L.c;
            if (d < dmin) {
                dmin = d;
                wall = i;
            }
        }
        if (wall >= 0 && dmin < cfg.via_wall_cm && r > cfg.via_min_cm && r < cfg.via_max_cm) {
            const WallLine& L = map.line(wall);
            // The way in: square to the wall; in a corner (a second wall near the ball), along
            // the corner's bisector, where a ball 15 cm from both walls leaves the fork tips
            // ~5 cm and the bumper ~9 cm of room.
            float nx = L.nx, ny = L.ny;
            bool corner = false;
            for (int i = 0; i < map.size(); ++i) {
                const WallLine& o = map.line(i);
                if (i != wall && o.nx * L.nx + o.ny * L.ny < 0.7f && o.nx * bx + o.ny * by - o.c < cfg.via_wall_cm + 20.0f) {
                    corner = true;
                    const float mx = L.nx + o.nx, my = L.ny + o.ny, mn = std::hypot(mx, my);
                    if (mn > 1e-3f) {
                        nx = mx / mn;
                        ny = my / mn;
                    }
                }
            }
            const float facing = -(cs * nx + sn * ny);  // cos of the angle to the way in
            const float angle_deg = std::acos(facing > 1 ? 1.0f : (facing < -1 ? -1.0f : facing)) * 57.29578f;
            const float vx = bx + nx * cfg.via_out_cm, vy = by + ny * cfg.via_out_cm;
            bool room = true;
            for (int i = 0; i < map.size(); ++i) {
                const WallLine& o = map.line(i);
                if (o.nx * vx + o.ny * vy - o.c < cfg.via_clear_cm) room = false;
            }
            const float limit_deg = corner ? cfg.via_corner_angle_deg : cfg.via_angle_deg;
            if (room && limit_deg > 0 && angle_deg > limit_deg) {
                active_ = true;
                phase_ = 0;
                since_us_ = now_us;
                x_ = vx;
                y_ = vy;
                ball_x_ = bx;
                ball_y_ = by;
            }
        }
    }
    if (!active_) return;
    // The point is reached, or the avoid layer had to step in on the way (a wall ahead): face
    // the ball from here.
    if (phase_ == 0 && (std::hypot(x_ - q.x_cm, y_ - q.y_cm) < cfg.via_reach_cm || avoid_running)) phase_ = 1;
    if (phase_ == 1) {
        if (std::fabs(bearing_deg_to(q, ball_x_, ball_y_)) < 10.0f && p.ball.seen) {  // the normal approach takes over
            active_ = false;
            done_us_ = now_us;
        }
    }
}

Waypoint WayRound::waypoint(const Playback& pb, const GeometryConfig& cfg, std::int64_t now_us) const {
    const Pose2f q = pb.track().pose_at(now_us);
    const float tx = phase_ == 0 ? x_ : ball_x_, ty = phase_ == 0 ? y_ : ball_y_;
    Waypoint w;
    w.bearing_deg = bearing_deg_to(q, tx, ty);
    w.distance_cm = std::hypot(tx - q.x_cm, ty - q.y_cm);
    w.drive = phase_ == 0;
    w.max_mm_s = cfg.way_round.via_speed_mm_s;
    return w;
}

WayRoundVet WayRound::vet(const Playback& pb, const GeometryConfig& cfg, const vision::Percept& p,
                          std::int64_t now_us, float back_mm_s, MotionCommand& out) {
    const bool tips = !(p.ball.seen && p.ball.distance_cm < cfg.guard.guard_ball_cm);
    const float clear_now = pb.clearance_now(now_us, tips);
    const auto back = static_cast<std::int32_t>(-std::lround(back_mm_s));
    if (pb.command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips) && cfg.way_round.via_back_off &&
        !pb.command_unsafe(back, 0, now_us, clear_now, tips)) {
        // No room to turn here: back straight off (along the wall) until there is.
        out.trans_mm_s = back;
        out.rot_deg_s = 0;
        return WayRoundVet::back_off;
    }
    if (pb.command_unsafe(out.trans_mm_s, out.rot_deg_s, now_us, clear_now, tips)) {
        active_ = false;
        done_us_ = now_us;
        return WayRoundVet::gave_up;
    }
    return WayRoundVet::keep;
}

}  // namespace behaviors
