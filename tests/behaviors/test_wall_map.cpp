// Tests of the wall map (line fits from the band profile, corners split, merging in the odometry
// frame, capacity, forgetting, clearance) and of the wall guard that uses it (a turn toward a
// known wall beside the robot is turned the other way; off, or with the wall far, it is not).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/subsumption.hpp"
#include "behaviors/geometry/wall_map.hpp"
#include "tests/behaviors/thesis_tree.hpp"
#include "tests/behaviors/wall_profile.hpp"

using namespace behaviors;

namespace {

// A point's clearance to line i of the map.
float point_clearance(const WallMap& m, int i, float x, float y) {
    const WallLine& L = m.line(i);
    return L.nx * x + L.ny * y - L.c;
}

}  // namespace

TEST(WallMap, FitsAStraightWallAhead) {
    vision::WallProfile w;
    add_segment(w, 60, 30, 60, -30, 30);  // a wall square ahead, 60 cm out
    WallMap m;
    m.update(w, Pose2f{}, 0, WallMapConfig{});
    ASSERT_EQ(m.size(), 1);
    EXPECT_NEAR(m.line(0).nx, -1.0f, 1e-3f);  // pointing back at the robot
    EXPECT_NEAR(point_clearance(m, 0, 0, 0), 60.0f, 0.01f);
    EXPECT_NEAR(point_clearance(m, 0, 60, 10), 0.0f, 0.01f);
    EXPECT_NEAR(m.line(0).length_cm, 60.0f, 0.01f);
}

TEST(WallMap, SplitsACornerIntoTwoWalls) {
    vision::WallProfile w;
    add_segment(w, 30, 50, 80, 50, 20);   // the left wall, running ahead
    add_segment(w, 80, 47, 80, -20, 25);  // the end wall ahead
    WallMap m;
    m.update(w, Pose2f{}, 0, WallMapConfig{});
    ASSERT_EQ(m.size(), 2);
    int left = std::fabs(m.line(0).ny) > 0.9f ? 0 : 1;
    EXPECT_NEAR(point_clearance(m, left, 0, 0), 50.0f, 0.5f);
    EXPECT_NEAR(point_clearance(m, 1 - left, 0, 0), 80.0f, 0.5f);
}

TEST(WallMap, ACornerIsKnownFromTwoWallsAtAnAngleNotFromParallelOnes) {
    WallMap m;
    EXPECT_FALSE(m.corner_known());
    vision::WallProfile a;
    add_segment(a, 30, 50, 80, 50, 20);  // the left wall
    m.update(a, Pose2f{}, 0, WallMapConfig{});
    EXPECT_FALSE(m.corner_known());
    vision::WallProfile b;
    add_segment(b, 30, -50, 80, -50, 20);  // the right wall, parallel to it
    m.update(b, Pose2f{}, 0, WallMapConfig{});
    ASSERT_EQ(m.size(), 2);
    EXPECT_FALSE(m.corner_known());
    vision::WallProfile c;
    add_segment(c, 90, 40, 90, -40, 25);  // the end wall, square to both
    m.update(c, Pose2f{}, 0, WallMapConfig{});
    EXPECT_TRUE(m.corner_known());
}

TEST(WallMap, KeepsWallsInTheOdometryFrameAndMergesRepeats) {
    WallMap m;
    const WallMapConfig cfg;
    vision::WallProfile w;
    add_segment(w, 60, 30, 60, -30, 30);
    m.update(w, Pose2f{}, 0, cfg);
    // The robot has moved 20 cm forward and turned 90 deg left: that wall (at odometry x = 60) is
    // now 40 cm to its right, out of view. Its map entry stays where it was.
    const Pose2f moved{20, 0, static_cast<float>(M_PI / 2)};
    vision::WallProfile none;
    m.update(none, moved, 100000, cfg);
    ASSERT_EQ(m.size(), 1);
    EXPECT_NEAR(point_clearance(m, 0, 20, 0), 40.0f, 0.01f);
    // Seen again from the new pose, 2 cm off (odometry drift): one wall, the newer fit.
    vision::WallProfile again;
    add_segment(again, 30, -38, 80, -38, 30);  // robot frame: x ahead (odometry +y), y left (odometry -x)
    m.update(again, moved, 200000, cfg);
    ASSERT_EQ(m.size(), 1);
    EXPECT_NEAR(point_clearance(m, 0, 20, 0), 38.0f, 0.01f);
    EXPECT_EQ(m.line(0).seen_us, 200000);
}

TEST(WallMap, RefusesShortSparseOrCurvedStretches) {
    const WallMapConfig cfg;
    WallMap m;
    vision::WallProfile few;
    add_segment(few, 60, 20, 60, -20, cfg.min_points - 1);
    m.update(few, Pose2f{}, 0, cfg);
    EXPECT_EQ(m.size(), 0);
    vision::WallProfile short_one;
    add_segment(short_one, 60, 5, 60, -5, 10);  // 10 cm < min_length_cm
    m.update(short_one, Pose2f{}, 0, cfg);
    EXPECT_EQ(m.size(), 0);
    vision::WallProfile far;
    add_segment(far, cfg.max_range_cm + 10, 30, cfg.max_range_cm + 10, -30, 30);
    m.update(far, Pose2f{}, 0, cfg);
    EXPECT_EQ(m.size(), 0);
    // Points scattered +-4 cm about a line: a split, and neither half fits within max_rms_cm.
    vision::WallProfile zigzag;
    for (int i = 0; i < 12; ++i) {
        zigzag.col[i] = static_cast<std::int16_t>(i);
        zigzag.x_cm[i] = 60 + ((i & 1) ? 4.0f : -4.0f);
        zigzag.y_cm[i] = 30 - 5.0f * static_cast<float>(i);
    }
    zigzag.n = 12;
    m.update(zigzag, Pose2f{}, 0, cfg);
    EXPECT_EQ(m.size(), 0);
    EXPECT_EQ(m.last_fits(), 0);
}

TEST(WallMap, FullMapDropsTheOldestAndCountsIt) {
    WallMap m;
    const WallMapConfig cfg;
    // Walls square ahead at 40, 55, ... cm: each more than merge_cm from the others.
    for (int i = 0; i <= WallMap::kCapacity; ++i) {
        vision::WallProfile w;
        const float d = 40.0f + 15.0f * static_cast<float>(i);
        add_segment(w, d, 30, d, -30, 20);
        m.update(w, Pose2f{}, i * 1000, cfg);
    }
    EXPECT_EQ(m.size(), WallMap::kCapacity);
    EXPECT_EQ(m.overflows(), 1u);
    for (int i = 0; i < m.size(); ++i) EXPECT_GT(point_clearance(m, i, 0, 0), 45.0f) << "the 40 cm wall was the oldest";
}

TEST(WallMap, ForgetsWallsNotSeenAgain) {
    WallMapConfig cfg;
    cfg.forget_us = 1000000;
    WallMap m;
    vision::WallProfile w;
    add_segment(w, 60, 30, 60, -30, 30);
    m.update(w, Pose2f{}, 0, cfg);
    vision::WallProfile none;
    m.update(none, Pose2f{}, cfg.forget_us, cfg);
    EXPECT_EQ(m.size(), 1);
    m.update(none, Pose2f{}, cfg.forget_us + 1, cfg);
    EXPECT_EQ(m.size(), 0);
}

TEST(WallMap, ClearanceIsTheNearestSelectedPoint) {
    WallMap m;
    EXPECT_GT(m.clearance(Pose2f{}, point_at(0, 0)), 1e8f) << "no walls: unbounded";
    vision::WallProfile w;
    add_segment(w, 60, 30, 60, -30, 30);
    m.update(w, Pose2f{}, 0, WallMapConfig{});
    Footprint f = point_at(0, 0);
    f.x_cm[2] = 50;  // a fork tip 10 cm from the wall
    EXPECT_NEAR(m.clearance(Pose2f{}, f), 10.0f, 0.01f);
    EXPECT_NEAR(m.clearance(Pose2f{}, f, 0x3fu & ~(1u << 2)), 60.0f, 0.01f);
    // Turned 90 deg left the tip points along the wall: 60 cm again.
    EXPECT_NEAR(m.clearance(Pose2f{0, 0, static_cast<float>(M_PI / 2)}, f), 60.0f, 0.01f);
}

namespace {

// A search that must turn left (the ball was last seen on the left), next to a wall on the
// robot's left that it saw ahead earlier: the wall at y = wall_y_cm in the odometry frame. The
// robot turns as commanded (odometry follows the command at once); returns the largest heading
// reached (deg) over cycles cycles and whether the guard ever took over.
struct SearchRun {
    float max_heading_deg = 0;
    float min_heading_deg = 0;
    bool guarded = false;
    bool avoiding = false;
    int walls = 0;
};

SearchRun search_beside_wall(bool guard, float wall_y_cm, int cycles = 40) {
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    cfg.geometry.wall_guard = guard;
    // One wall known: the turn would be slowed until a corner is (tested in
    // test_geometric_layer.cpp); here the guard alone.
    cfg.geometry.safety.safety_unplaced_rot_deg_s = 0;
    Controller c;
    std::string err;
    EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    std::int64_t t = 0;
    Odometry odo;
    odo.valid = true;
    // The robot stood turned 90 deg left and saw the wall ahead (and the ball to its left).
    odo.th_rad = static_cast<float>(M_PI / 2);
    vision::Percept p;
    p.t_us = t;
    add_segment(p.wall, wall_y_cm, 40, wall_y_cm, -40, 30);
    p.ball.seen = true;
    p.ball.bearing_deg = 20;
    p.ball.distance_cm = 150;
    c.step(p, t, false, odo);
    // Now it faces along the wall (odometry heading 0) and sees nothing: finding ball, left.
    odo.th_rad = 0;
    SearchRun run;
    constexpr std::int64_t kPeriodUs = 58824;
    for (int k = 0; k < cycles; ++k) {
        t += kPeriodUs;
        odo.t_us = t;
        vision::Percept empty;
        empty.t_us = t;
        const MotionCommand m = c.step(empty, t, false, odo);
        run.guarded |= c.report().guarded;
        run.avoiding |= m.active == Behaviour::avoiding;
        odo.th_rad += static_cast<float>(m.rot_deg_s) * 0.017453293f * static_cast<float>(kPeriodUs) * 1e-6f;
        const float deg = odo.th_rad * 57.29578f;
        if (k > 0) {  // the first cycle still sees the jump from the 90 deg pose
            run.max_heading_deg = std::max(run.max_heading_deg, deg);
            run.min_heading_deg = std::min(run.min_heading_deg, deg);
        }
    }
    run.walls = c.wall_map().size();
    return run;
}

}  // namespace

TEST(WallGuard, TurnsAwayFromAKnownWallBeside) {
    // Off: the search turns left toward the remembered ball, on round past the wall 33 cm to the
    // left (the fork tips, 39.6 cm from the centre of rotation, meet it at ~36 deg).
    const SearchRun off = search_beside_wall(false, 33);
    EXPECT_GT(off.max_heading_deg, 90.0f);
    EXPECT_FALSE(off.guarded);
    EXPECT_EQ(off.walls, 0) << "no guard: no map kept";
    // On: it turns left until the tips would come within the margin, then the other way.
    const SearchRun on = search_beside_wall(true, 33);
    EXPECT_TRUE(on.guarded);
    EXPECT_TRUE(on.avoiding);
    EXPECT_EQ(on.walls, 1);
    EXPECT_LT(on.max_heading_deg, 36.0f);
    EXPECT_LT(on.min_heading_deg, -30.0f) << "it went on turning right";
}

TEST(WallGuard, LeavesTurnsThatClearTheWallAlone) {
    const SearchRun r = search_beside_wall(true, 50);  // beyond the 39.6 cm sweep
    EXPECT_GT(r.max_heading_deg, 90.0f);
    EXPECT_FALSE(r.guarded);
    EXPECT_EQ(r.walls, 1);
}

TEST(WallGuard, NeedsOdometry) {
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    cfg.geometry.wall_guard = true;
    Controller c;
    std::string err;
    ASSERT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    vision::Percept p;
    add_segment(p.wall, 33, 40, 33, -40, 30);
    c.step(p, 0);  // no odometry argument: no map
    EXPECT_EQ(c.wall_map().size(), 0);
}

namespace {

// A percept with the wall y = +60 (robot frame, the robot at the odometry origin heading 0) and a
// ball at (bx, by) in the robot frame, ranged as vision does (from the camera's foot point).
vision::Percept wall_and_ball(const BehaviorConfig& cfg, float bx, float by, std::int64_t t) {
    vision::Percept p;
    p.t_us = t;
    add_segment(p.wall, 40, 60, 140, 60, 30);
    p.ball.seen = true;
    p.ball.range_ok = true;
    const float dx = bx - cfg.geometry.camera_x_cm;
    p.ball.distance_cm = std::hypot(dx, by);
    p.ball.bearing_deg = std::atan2(by, dx) * 57.29578f;
    p.ball.area_px = 200;
    p.ball.cx = 39.5f - p.ball.bearing_deg;
    p.ball.cy = 20;
    return p;
}

}  // namespace

namespace {

// A kinematic closed loop: the robot (a unicycle that does what it is told) in a half-plane
// field bounded by the wall y = 60 cm, a ball resting at (bx, by). The camera sees the ball and
// the wall within +-24 deg of its heading; odometry is exact. Runs until the fork pocket reaches
// the ball or the time is up; reports the bumper corners' and fork tips' closest approach to the
// wall, and whether the way round was taken.
struct WallBallRun {
    float min_clear_cm = 1e9f;
    bool reached = false;
    bool via_seen = false;
    float final_heading_deg = 0;
};

WallBallRun wall_ball_loop(const BehaviorConfig& cfg, float start_x, float start_y, float start_deg, float bx,
                           float by) {
    Controller c;
    std::string err;
    EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    constexpr float kWallY = 60.0f, kHalfFov = 24.0f, kPocket = 36.5f;
    float x = start_x, y = start_y, th = start_deg * 0.017453293f;
    WallBallRun run;
    constexpr std::int64_t kPeriodUs = 58824;
    for (int k = 0; k < 17 * 30; ++k) {
        const std::int64_t t = k * kPeriodUs;
        const float cs = std::cos(th), sn = std::sin(th);
        vision::Percept p;
        p.t_us = t;
        const float camx = x + cfg.geometry.camera_x_cm * cs, camy = y + cfg.geometry.camera_x_cm * sn;
        // The wall band, column by column (bearings across the view), where the ray meets y = 60.
        for (int i = 0; i < 40; ++i) {
            const float b = (kHalfFov - 1.2f * static_cast<float>(i)) * 0.017453293f;
            const float dy = std::sin(th + b);
            if (dy <= 1e-3f) continue;
            const float r = (kWallY - camy) / dy;
            if (r > 150.0f) continue;
            const float rx = cfg.geometry.camera_x_cm + r * std::cos(b), ry = r * std::sin(b);
            p.wall.col[p.wall.n] = static_cast<std::int16_t>(i);
            p.wall.x_cm[p.wall.n] = rx;
            p.wall.y_cm[p.wall.n] = ry;
            ++p.wall.n;
        }
        // The ball, if in view.
        const float ddx = bx - camx, ddy = by - camy;
        const float rel_deg = std::remainder(std::atan2(ddy, ddx) - th, 6.2831853f) * 57.29578f;
        if (std::fabs(rel_deg) < kHalfFov) {
            p.ball.seen = true;
            p.ball.range_ok = true;
            p.ball.distance_cm = std::hypot(ddx, ddy);
            p.ball.bearing_deg = rel_deg;
            p.ball.area_px = 300;
            p.ball.cx = 39.5f - rel_deg;
            p.ball.cy = 25;
        }
        Odometry odo;
        odo.valid = true;
        odo.t_us = t;
        odo.x_cm = x;
        odo.y_cm = y;
        odo.th_rad = th;
        const MotionCommand m = c.step(p, t, false, odo);
        run.via_seen |= c.report().via >= 0;
        // Clearance of bumper corners and fork tips to the wall.
        const float pts[4][2] = {{cfg.geometry.body_front_cm, cfg.geometry.body_half_width_cm}, {cfg.geometry.body_front_cm, -cfg.geometry.body_half_width_cm},
                                 {cfg.geometry.fork_tip_cm, cfg.geometry.fork_tip_half_cm}, {cfg.geometry.fork_tip_cm, -cfg.geometry.fork_tip_half_cm}};
        const float px = x + kPocket * cs, py = y + kPocket * sn;
        for (const auto& q : pts) run.min_clear_cm = std::min(run.min_clear_cm, kWallY - (y + sn * q[0] + cs * q[1]));
        if (std::hypot(px - bx, py - by) < 5.0f) {
            run.reached = true;
            break;
        }
        const float dt = static_cast<float>(kPeriodUs) * 1e-6f;
        const float v = 0.1f * static_cast<float>(m.trans_mm_s), w = static_cast<float>(m.rot_deg_s) * 0.017453293f;
        x += v * dt * std::cos(th + 0.5f * w * dt);
        y += v * dt * std::sin(th + 0.5f * w * dt);
        th += w * dt;
    }
    run.final_heading_deg = std::remainder(th, 6.2831853f) * 57.29578f;
    return run;
}

}  // namespace

TEST(ViaApproach, ABallAlongAWallIsApproachedFromTheFieldSide) {
    // The ball lies 13 cm from the wall, 110 cm ahead; the robot runs parallel to the wall.
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    const WallBallRun on = wall_ball_loop(cfg, -60, 20, 0, 50, 47);
    EXPECT_TRUE(on.via_seen);
    EXPECT_TRUE(on.reached);
    EXPECT_GT(on.min_clear_cm, 2.0f) << "no corner came near the wall on the way";
    EXPECT_GT(on.final_heading_deg, 50.0f) << "taken nearly square to the wall (90 deg)";
    // Off: straight at the ball, and a bumper corner meets the wall on the way (the safety
    // filter, which would stop it short, off too: this is the way round's own doing).
    BehaviorConfig off = cfg;
    off.geometry.way_round.via_out_cm = 0;
    off.geometry.safety.safety_filter = false;
    const WallBallRun plain = wall_ball_loop(off, -60, 20, 0, 50, 47);
    EXPECT_FALSE(plain.via_seen);
    EXPECT_LT(plain.min_clear_cm, 0.75f) << "closer than the trials count as touching";
}

TEST(ViaApproach, NotForABallOutInTheFieldNorWhenSquare) {
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    std::string err;
    Odometry odo;
    odo.valid = true;
    {
        Controller c;
        ASSERT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
        c.step(wall_and_ball(cfg, 100, 10, 0), 0, false, odo);  // 50 cm from the wall
        EXPECT_EQ(c.report().via, -1);
    }
    {
        // Facing the wall square (heading +90 deg in odometry, the wall 60 cm ahead): the ball at
        // the wall is straight ahead, no detour.
        Controller c;
        ASSERT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
        vision::Percept p;
        add_segment(p.wall, 60, 40, 60, -40, 30);
        p.ball.seen = true;
        p.ball.range_ok = true;
        p.ball.distance_cm = 45 - cfg.geometry.camera_x_cm;
        p.ball.area_px = 300;
        p.ball.cx = 39.5f;
        p.ball.cy = 25;
        odo.th_rad = static_cast<float>(M_PI / 2);
        c.step(p, 0, false, odo);
        EXPECT_EQ(c.wall_map().size(), 1);
        EXPECT_EQ(c.report().via, -1);
    }
}
