// Tests of what the wall map knows beyond the walls it has fitted: the goal mouth (an opening in
// the wall the goal is on), the walls that follow from the field's size (WallMap::infer_field),
// walls off square to the others (misfits), and of the controller's safety filter that holds
// every command to one the base can still stop short of the known walls with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "behaviors/subsumption.hpp"
#include "behaviors/geometry/wall_map.hpp"
#include "tests/behaviors/thesis_tree.hpp"
#include "tests/behaviors/wall_profile.hpp"

using namespace behaviors;

namespace {

constexpr float kLength = 180.0f, kWidth = 120.0f, kSlack = 2.0f;

float clearance_of(const WallMap& m, float x, float y) { return m.clearance(Pose2f{}, point_at(x, y)); }

// A map (robot at the origin, heading 0 = the odometry frame) with the given straight walls
// seen, each as one profile of its own (so no corner splitting is involved).
struct Seg {
    float x0, y0, x1, y1;
};
WallMap map_of(std::initializer_list<Seg> segs) {
    WallMap m;
    std::int64_t t = 0;
    for (const Seg& s : segs) {
        vision::WallProfile w;
        add_segment(w, s.x0, s.y0, s.x1, s.y1, 30);
        m.update(w, Pose2f{}, t, WallMapConfig{});
        t += 1000;
    }
    return m;
}

}  // namespace

TEST(GoalMouth, PointsInTheMouthDoNotCountAgainstItsWall) {
    WallMap m = map_of({{60, 50, 60, -50}});  // a wall square ahead, 60 cm out
    ASSERT_EQ(m.size(), 1);
    EXPECT_NEAR(clearance_of(m, 59, 10), 1.0f, 0.05f);
    m.set_mouth(60, 0, m.line(0).nx, m.line(0).ny, 25);
    EXPECT_GT(clearance_of(m, 59, 10), 1e8f) << "inside the mouth: that wall does not count";
    EXPECT_GT(clearance_of(m, 70, -20), 1e8f) << "beyond the wall line, still in the mouth";
    EXPECT_NEAR(clearance_of(m, 59, 30), 1.0f, 0.05f) << "beside the mouth the wall is solid";
    // A mouth on a different wall (not square with this one) opens nothing here.
    m.set_mouth(60, 0, 0, 1, 25);
    EXPECT_NEAR(clearance_of(m, 59, 10), 1.0f, 0.05f);
    m.clear_mouth();
    EXPECT_NEAR(clearance_of(m, 59, 10), 1.0f, 0.05f);
}

TEST(GoalMouth, PointsNotLetThroughTheMouthCountItsWall) {
    // The rear corners (goal_mouth_rear_solid): the mouth is wall to them.
    WallMap m = map_of({{60, 50, 60, -50}});
    m.set_mouth(60, 0, m.line(0).nx, m.line(0).ny, 25);
    Footprint fp = point_at(59, 10);
    EXPECT_GT(m.clearance(Pose2f{}, fp), 1e8f);
    for (bool& t : fp.through_mouth) t = false;
    EXPECT_NEAR(m.clearance(Pose2f{}, fp), 1.0f, 0.05f);
}

TEST(GoalMouth, RayHitFindsTheWallAhead) {
    const WallMap m = map_of({{60, 50, 60, -50}, {-20, 40, 40, 40}});  // ahead x = 60, left y = 40
    float t = 0;
    const int ahead = m.ray_hit(0, 0, 1, 0, t);
    ASSERT_GE(ahead, 0);
    EXPECT_NEAR(t, 60.0f, 0.05f);
    const int left = m.ray_hit(0, 0, 0, 1, t);
    ASSERT_GE(left, 0);
    EXPECT_NE(left, ahead);
    EXPECT_NEAR(t, 40.0f, 0.05f);
    EXPECT_EQ(m.ray_hit(0, 0, -1, 0, t), -1) << "nothing known behind";
}

TEST(FieldModel, NothingFollowsFromOneWallAlone) {
    WallMap m = map_of({{60, 50, 60, -50}});
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
    EXPECT_EQ(m.known(), 1);
    EXPECT_NEAR(clearance_of(m, -100, 0), 160.0f, 0.1f) << "only the wall ahead counts";
}

TEST(FieldModel, TwoOppositeWallsTellWhichWayTheFieldLies) {
    // Side walls at y = +40 and y = -80 (120 cm apart: the width), an end wall ahead at x = 60:
    // the end wall behind follows 180 cm back.
    WallMap m = map_of({{-20, 40, 40, 40}, {-20, -80, 40, -80}, {60, 30, 60, -70}});
    ASSERT_EQ(m.size(), 3);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 1);
    EXPECT_EQ(m.known(), 4);
    EXPECT_NEAR(clearance_of(m, -110, -20), 12.0f, 0.3f) << "behind at x = -120, slack 2 cm farther";
    // Two walls 90 cm apart are not this field: nothing is inferred.
    WallMap odd = map_of({{-20, 40, 40, 40}, {-20, -50, 40, -50}, {60, 30, 60, -40}});
    EXPECT_EQ(odd.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
    EXPECT_EQ(odd.known(), 3);
}

TEST(FieldModel, TheMouthMarksAnEndWall) {
    // A corner: the goal's end wall ahead (x = 60) and a side wall left (y = 40); the mouth on
    // the end wall makes the x axis the long one: behind at x = -120, the other side at y = -80.
    WallMap m = map_of({{60, 30, 60, -40}, {-20, 40, 40, 40}});
    m.set_mouth(60, -20, m.line(0).nx, m.line(0).ny, 25);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 2);
    EXPECT_NEAR(clearance_of(m, -115, 0), 7.0f, 0.3f);
    EXPECT_NEAR(clearance_of(m, 0, -75), 7.0f, 0.3f);
    // The same corner with the mouth on the side wall instead: that one is the end wall.
    WallMap swapped = map_of({{60, 30, 60, -40}, {-20, 40, 40, 40}});
    swapped.set_mouth(0, 40, swapped.line(1).nx, swapped.line(1).ny, 25);
    EXPECT_EQ(swapped.infer_field(kLength, kWidth, kSlack, Pose2f{}), 2);
    EXPECT_NEAR(clearance_of(swapped, -55, 0), 7.0f, 0.3f) << "x = -60: 120 behind the x = 60 side wall";
    EXPECT_NEAR(clearance_of(swapped, 0, -135), 7.0f, 0.3f) << "y = -140: 180 from the y = 40 end wall";
}

TEST(FieldModel, SideWallsFollowFromTheMouthAlone) {
    // Only the goal's end wall seen, the mouth on it centred 10 cm left: the side walls at
    // y = 10 +- 60, and (it is an end wall) the other end wall 180 cm back.
    WallMap m = map_of({{60, 50, 60, -50}});
    m.set_mouth(60, 10, m.line(0).nx, m.line(0).ny, 25);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 3);
    EXPECT_NEAR(clearance_of(m, 0, 65), 7.0f, 0.3f);
    EXPECT_NEAR(clearance_of(m, 0, -45), 7.0f, 0.3f);
    EXPECT_NEAR(clearance_of(m, -100, 10), 22.0f, 0.3f);
}

TEST(FieldModel, TheGoalSeenPlacesTheEndWallBehind) {
    // A robot at its own end: a side wall seen 40 cm to the right (y = -40), the goal seen
    // 150 cm ahead at y = 20 (60 cm from that wall: it is a side wall, the goal on an end wall
    // ahead). The end wall behind lies 180 cm back from the goal (x = -30), the other side wall
    // 60 cm left of the goal (y = 80); the goal's own wall is not made up (no mouth is known).
    WallMap m = map_of({{-20, -40, 40, -40}});
    m.set_goal_point(150, 20, 25, 0);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 2);
    EXPECT_NEAR(clearance_of(m, -20, 0), 12.0f, 0.3f) << "behind at x = -30, slack 2 cm farther";
    EXPECT_NEAR(clearance_of(m, 0, 70), 12.0f, 0.3f) << "left at y = 80";
    EXPECT_NEAR(clearance_of(m, 149, 20), 60.0f, 0.3f) << "only the side walls, 60 cm away: no goal wall made up";
    // Without the goal point the one wall places nothing.
    m.clear_goal_point();
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
}

TEST(FieldModel, TheGoalSeenFromTheEndWallBehind) {
    // The end wall behind seen (x = -30) and the goal 180 cm from it at y = 10: the side walls
    // follow 60 cm each side of the goal; the goal's wall from the seen one, open at the goal.
    WallMap m = map_of({{-30, 50, -30, -50}});
    m.set_goal_point(150, 10, 25, 0);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 3);
    EXPECT_NEAR(clearance_of(m, 0, 60), 12.0f, 0.3f);
    EXPECT_NEAR(clearance_of(m, 0, -40), 12.0f, 0.3f);
    EXPECT_NEAR(clearance_of(m, 140, 40), 12.0f, 0.3f) << "beside the goal its wall is solid (x = 152)";
    EXPECT_NEAR(clearance_of(m, 149, 10), 62.0f, 0.3f) << "in front of the goal it is open: the side walls count";
}

TEST(FieldModel, AGoalPointThatFitsNoWallPlacesNothing) {
    // The point 100 cm from the only wall seen: neither on it, half the width nor the length
    // away (a stale point after odometry drift, or a bad range): nothing follows from it.
    WallMap m = map_of({{-20, -40, 40, -40}});
    m.set_goal_point(100, 60, 25, 0);
    EXPECT_EQ(m.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
    EXPECT_EQ(m.known(), 1);
    // Forgotten like a wall not seen again (WallMapConfig::forget_us).
    WallMap f = map_of({{-20, -40, 40, -40}});
    f.set_goal_point(150, 20, 25, 0);
    vision::WallProfile w;
    add_segment(w, -20, -40, 40, -40, 30);
    f.update(w, Pose2f{}, WallMapConfig{}.forget_us + 1000, WallMapConfig{});
    EXPECT_EQ(f.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
}

TEST(FieldModel, ARobotFarFromAWallMakesItAnEndWall) {
    // One wall 150 cm ahead: farther than the field is wide, so it is an end wall; the other end
    // wall follows 180 cm back. Seen from 100 cm it could be either: nothing.
    WallMap far = map_of({{150, 40, 150, -40}});
    EXPECT_EQ(far.infer_field(kLength, kWidth, kSlack, Pose2f{}), 1);
    EXPECT_NEAR(clearance_of(far, -20, 0), 12.0f, 0.3f);
    WallMap near = map_of({{100, 40, 100, -40}});
    EXPECT_EQ(near.infer_field(kLength, kWidth, kSlack, Pose2f{}), 0);
}

TEST(FieldModel, AWallOffSquareIsAMisfit) {
    // Two square walls and one 30 deg off (a fit across a corner, say): the odd one is marked,
    // still counts for clearance, but is no wall the mouth or the field is taken from.
    WallMap m = map_of({{60, 50, 60, -50}, {-20, 40, 40, 40}, {30, -30, 50, -18}});
    ASSERT_EQ(m.size(), 3);
    m.infer_field(kLength, kWidth, kSlack, Pose2f{});
    EXPECT_FALSE(m.line(0).misfit);
    EXPECT_FALSE(m.line(1).misfit);
    EXPECT_TRUE(m.line(2).misfit);
    const WallLine& odd = m.line(2);
    const float odd_clear = odd.nx * 10.0f + odd.ny * -10.0f - odd.c;
    EXPECT_NEAR(clearance_of(m, 10, -10), std::min(odd_clear, 30.0f), 0.05f);
    float t = 0;
    const int hit = m.ray_hit(0, 0, 0.8f, -0.6f, t);
    EXPECT_NE(hit, 2) << "the ray passes through the misfit";
}

namespace {

// A kinematic closed loop: the robot (a unicycle with the base's acceleration limits, exact
// odometry) sees a ball straight ahead beyond a wall across its way at x = wall_x (a wall it
// knows: the band is in view). Nothing else stops it (no wall-line region for the tree).
// Returns the front's closest approach to the wall and how often the filter changed a command.
struct FilterRun {
    float min_clear_cm = 1e9f;
    std::uint64_t changes = 0;
    float final_x_cm = 0;
};

FilterRun drive_at_wall(bool filter, float wall_x) {
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    cfg.stall.stall_escape_after_us = 0;
    cfg.geometry.safety.safety_filter = filter;
    Controller c;
    std::string err;
    EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    FilterRun run;
    float x = 0, v = 0;
    constexpr std::int64_t kPeriodUs = 58824;
    const float dt = static_cast<float>(kPeriodUs) * 1e-6f;
    for (int k = 0; k < 17 * 8; ++k) {
        const std::int64_t t = k * kPeriodUs;
        vision::Percept p;
        p.t_us = t;
        add_segment(p.wall, wall_x - x, 40, wall_x - x, -40, 30);
        p.ball.seen = true;
        p.ball.range_ok = true;
        p.ball.distance_cm = wall_x + 60 - x - cfg.geometry.camera_x_cm;
        p.ball.area_px = 150;
        p.ball.cx = 39.5f;
        p.ball.cy = 20;
        Odometry odo;
        odo.valid = true;
        odo.t_us = t;
        odo.x_cm = x;
        const MotionCommand m = c.step(p, t, false, odo);
        const float target = 0.1f * static_cast<float>(m.trans_mm_s);
        const float step = (std::fabs(target) > std::fabs(v) ? cfg.geometry.base_trans_accel_cm_s2 : cfg.geometry.base_trans_decel_cm_s2) * dt;
        v = target > v ? std::min(target, v + step) : std::max(target, v - step);
        x += v * dt;
        run.min_clear_cm = std::min(run.min_clear_cm, wall_x - (x + cfg.geometry.fork_tip_cm));
    }
    run.changes = c.stats().filter_changes;
    run.final_x_cm = x;
    return run;
}

}  // namespace

TEST(SafetyFilter, StopsShortOfAKnownWall) {
    const FilterRun on = drive_at_wall(true, 120);
    EXPECT_GT(on.changes, 0u);
    EXPECT_GT(on.min_clear_cm, 2.0f) << "the floor is 2.5 cm";
    EXPECT_LT(on.min_clear_cm, 8.0f) << "it got near (the margin is 6 cm), it was not stopped far off";
    const FilterRun off = drive_at_wall(false, 120);
    EXPECT_EQ(off.changes, 0u);
    EXPECT_LT(off.min_clear_cm, 0.0f) << "without it the fork tips go through the wall";
}

TEST(SafetyFilter, LeavesCommandsAloneFarFromWalls) {
    // The same drive with the wall far beyond where 8 s of driving gets to.
    const FilterRun r = drive_at_wall(true, 400);
    EXPECT_EQ(r.changes, 0u);
    EXPECT_GT(r.final_x_cm, 100.0f);
}

TEST(SafetyFilter, PrefersAnotherMotionToStandingStill) {
    // The robot beside a wall on its left (y = 30, 11 cm from its side) that it saw ahead
    // before; a search turning left would sweep the fork tips into it. The filter picks some
    // other motion, not a stop, and the turn left goes no further than the wall allows.
    BehaviorConfig cfg;
    cfg.stall.visual_stall_us = 0;
    cfg.geometry.wall_guard = true;
    cfg.geometry.guard.guard_searches = 0;  // the guard leaves searches alone: the filter alone is tested
    Controller c;
    std::string err;
    ASSERT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    Odometry odo;
    odo.valid = true;
    odo.th_rad = static_cast<float>(M_PI / 2);
    vision::Percept p;
    add_segment(p.wall, 30, 40, 30, -40, 30);
    p.ball.seen = true;  // the ball seen to the left: the search will turn left
    p.ball.bearing_deg = 20;
    p.ball.distance_cm = 150;
    p.ball.range_ok = true;
    c.step(p, 0, false, odo);
    odo.th_rad = 0;
    constexpr std::int64_t kPeriodUs = 58824;
    float th = 0, w = 0, max_deg = 0;
    int stopped = 0, changed = 0;
    for (int k = 1; k <= 40; ++k) {
        const std::int64_t t = k * kPeriodUs;
        odo.t_us = t;
        odo.th_rad = th;
        vision::Percept empty;
        empty.t_us = t;
        const MotionCommand m = c.step(empty, t, false, odo);
        if (c.report().filtered) {
            ++changed;
            if (m.trans_mm_s == 0 && m.rot_deg_s == 0) ++stopped;
        }
        const float target = static_cast<float>(m.rot_deg_s) * 0.017453293f;
        const float step = cfg.geometry.base_rot_accel_deg_s2 * 0.017453293f * static_cast<float>(kPeriodUs) * 1e-6f;
        w = target > w ? std::min(target, w + step) : std::max(target, w - step);
        th += w * static_cast<float>(kPeriodUs) * 1e-6f;
        odo.x_cm += 0.1f * static_cast<float>(m.trans_mm_s) * std::cos(th) * static_cast<float>(kPeriodUs) * 1e-6f;
        odo.y_cm += 0.1f * static_cast<float>(m.trans_mm_s) * std::sin(th) * static_cast<float>(kPeriodUs) * 1e-6f;
        max_deg = std::max(max_deg, th * 57.29578f);
    }
    EXPECT_GT(changed, 0);
    EXPECT_EQ(stopped, 0) << "a stop was never the choice while motion was wanted";
    // The left fork tip (37, 14) meets y = 30 at about 29 deg of turn, comes within the 2.5 cm
    // floor at about 23 deg.
    EXPECT_LT(max_deg, 24.0f);
}
