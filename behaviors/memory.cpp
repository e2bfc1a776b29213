// Memory module: remembered sides of ball and goal, and the ball-in-gripper decision.
#include "behaviors/memory.hpp"

#include <cmath>

#include "vision/image.hpp"

namespace behaviors {

const char* side_name(Side s) {
    switch (s) {
        case Side::unknown: return "unknown";
        case Side::left: return "left";
        case Side::centre: return "centre";
        case Side::right: return "right";
    }
    return "?";
}

Side side_of(float bearing_deg, float centre_band_deg) {
    if (std::fabs(bearing_deg) <= centre_band_deg) return Side::centre;
    return bearing_deg > 0 ? Side::left : Side::right;
}

bool ball_in_gripper(const vision::ObjectObservation& ball, const MemoryConfig& cfg) {
    if (!ball.seen) return false;
    const float mid_x = 0.5f * static_cast<float>(vision::kWorkWidth - 1);
    return ball.area_px >= cfg.grip_min_area_px && ball.y0 >= cfg.grip_min_top_row_px &&
           ball.y1 >= vision::kWorkHeight - 1 - cfg.grip_bottom_margin_px &&
           std::fabs(ball.cx - mid_x) <= cfg.grip_max_offset_px;
}

namespace {

void observe(Sighting& s, const vision::ObjectObservation& o, std::int64_t now_us, const MemoryConfig& cfg) {
    s.seen_now = o.seen;
    if (o.seen) {
        s.side = side_of(o.bearing_deg, cfg.centre_band_deg);
        if (s.side != Side::centre) s.lateral = s.side;
        s.last_seen_us = now_us;
        s.bearing_deg = o.bearing_deg;
        s.distance_cm = o.distance_cm;
    } else if (cfg.forget_us > 0 && s.last_seen_us >= 0 && now_us - s.last_seen_us > cfg.forget_us) {
        s.side = Side::unknown;
        s.lateral = Side::unknown;
    }
}

}  // namespace

void Memory::update(const vision::Percept& p, std::int64_t now_us, const MemoryConfig& cfg) {
    observe(ball, p.ball, now_us, cfg);
    observe(goal, p.goal, now_us, cfg);
    wall.seen_now = p.line_seen;
    if (p.line_seen) {
        // The vision layer's orientation is HALCON's, in [-pi, pi) (a level band reads -pi or 0):
        // a line has no direction, so fold it to [-90, 90).
        float phi_deg = p.line_features.phi * 57.29578f;
        while (phi_deg >= 90.0f) phi_deg -= 180.0f;
        while (phi_deg < -90.0f) phi_deg += 180.0f;
        wall.tilt_deg = phi_deg;
        wall.bottom_row = p.line_features.sr_row2;
        wall.bearing_known = p.line.seen;
        wall.bearing_deg = p.line.seen ? p.line.bearing_deg : 0.0f;
        wall.last_seen_us = now_us;
    }
    if (ball_in_gripper(p.ball, cfg)) {
        if (!ball_held) held_since_us = now_us;
        ball_held = true;
        held_last_us = now_us;
    } else if (p.ball.seen) {
        ball_held = false;  // seen, and not where a held ball is: it is not held
    } else if (ball_held && now_us - held_last_us > cfg.grip_hold_us) {
        ball_held = false;
    }
}

void Memory::release() {
    ball_held = false;
    held_last_us = -1;
}

}  // namespace behaviors
