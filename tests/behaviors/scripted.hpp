// Scripted percepts and a controller rig shared by the behaviour tests (tests/behaviors/).
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "behaviors/subsumption.hpp"
#include "tests/behaviors/thesis_tree.hpp"
#include "vision/percept.hpp"

namespace behaviors_test {
using namespace behaviors;

inline constexpr std::int64_t kPeriodUs = 58824;  // 17 Hz


inline vision::ObjectObservation object(float bearing_deg, float distance_cm) {
    vision::ObjectObservation o;
    o.seen = true;
    o.bearing_deg = bearing_deg;
    o.distance_cm = distance_cm;
    o.area_px = 40;
    o.cx = 39.5f - bearing_deg;  // roughly: left of centre for + bearings
    o.cy = 30;
    o.x0 = static_cast<std::int16_t>(o.cx - 3);
    o.x1 = static_cast<std::int16_t>(o.cx + 3);
    o.y0 = 27;
    o.y1 = 33;
    return o;
}

// The ball as the gripper holds it, as a ray cast of the default CameraModel sees a 19 cm ball in
// the sim's fork pocket: a large blob at the bottom centre of the 80x60 image.
inline vision::ObjectObservation held_ball() {
    vision::ObjectObservation o;
    o.seen = true;
    o.area_px = 1444;
    o.cx = 39.5f;
    o.cy = 46.8f;
    o.x0 = 9;
    o.x1 = 70;
    o.y0 = 30;
    o.y1 = 59;
    o.bearing_deg = 0;
    o.distance_cm = 31;
    return o;
}

// Line features that the thesis tree routes to "dsrRow21 > 34: 1" (collision) or to
// "dMeanLength > 12.299213: 0" (none).
inline vision::LineFeatures collision_line() {
    vision::LineFeatures f;
    f.sr_row2 = 50;
    return f;
}
inline vision::LineFeatures clear_line() {
    vision::LineFeatures f;
    f.sr_row2 = 20;
    f.phi = 0;
    f.cont_length = 100;
    f.mean_length = 20;
    return f;
}

// Scripted percepts repeat exactly, which is what a stalled robot sees; the tests of the other
// behaviours switch the camera-only stall rule off (StallEscape tests it).
// They also take the thesis's avoid rule (a collision answer always overrides); the forward
// gate has its own tests (AvoidGate).
inline BehaviorConfig scripted() {
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    cfg.avoiding.avoid_min_forward_mm_s = 0;
    return cfg;
}

struct Rig {
    Controller c;
    std::int64_t now_us = 0;
    explicit Rig(const BehaviorConfig& cfg = scripted()) {
        std::string err;
        EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    }
    MotionCommand step(vision::Percept p) {
        p.t_us = now_us;
        const MotionCommand m = c.step(p, now_us);
        now_us += kPeriodUs;
        return m;
    }
};

inline vision::Percept nothing() { return vision::Percept{}; }
inline vision::Percept ball_at(float b, float d) {
    vision::Percept p;
    p.ball = object(b, d);
    return p;
}
inline vision::Percept holding(bool goal, float goal_bearing = 0, float goal_cm = 100) {
    vision::Percept p;
    p.ball = held_ball();
    if (goal) p.goal = object(goal_bearing, goal_cm);
    return p;
}
inline vision::Percept with_line(vision::Percept p, const vision::LineFeatures& f, float line_bearing = 0) {
    p.line_seen = true;
    p.line = object(line_bearing, 40);
    p.line_features = f;
    return p;
}


}  // namespace behaviors_test
