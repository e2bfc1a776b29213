// Tests of approaching ball, its servo and the wall-square aim, through the controller on scripted percepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/subsumption.hpp"
#include "tests/behaviors/scripted.hpp"
#include "tests/behaviors/thesis_tree.hpp"

using namespace behaviors;
using namespace behaviors_test;


namespace {
// A ball 60 cm ahead sitting at a wall: the wall line's lowest row is at the ball's top row.
vision::Percept ball_at_wall(float tilt_rad, float line_bottom_row) {
    vision::Percept p = ball_at(0, 60);
    p.ball.y0 = 8;
    p.line_seen = true;
    p.line = object(0, 80);
    p.line_features = clear_line();
    p.line_features.phi = tilt_rad;
    p.line_features.sr_row2 = line_bottom_row;
    return p;
}
}  // namespace

TEST(ApproachingBall, CentresAndDrivesSlowingNearTheBall) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    MotionCommand far_left = r.step(ball_at(10, 200));
    EXPECT_EQ(far_left.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().inhibited & bit(Behaviour::finding_ball), bit(Behaviour::finding_ball));
    EXPECT_GT(far_left.rot_deg_s, 0);
    EXPECT_EQ(far_left.trans_mm_s, static_cast<int>(cfg.approaching_ball.approach_max_mm_s));
    MotionCommand right = r.step(ball_at(-10, 200));
    EXPECT_LT(right.rot_deg_s, 0);
    MotionCommand near = r.step(ball_at(0, 20));
    EXPECT_LT(near.trans_mm_s, far_left.trans_mm_s);
    EXPECT_GE(near.trans_mm_s, static_cast<int>(cfg.approaching_ball.approach_min_mm_s));
    EXPECT_EQ(near.rot_deg_s, 0);
    MotionCommand wide = r.step(ball_at(cfg.approaching_ball.approach_turn_only_deg + 20, 100));
    EXPECT_EQ(wide.trans_mm_s, 0);  // turn on the spot first
    EXPECT_EQ(wide.rot_deg_s, static_cast<int>(cfg.approaching_ball.approach_max_rot_deg_s));
}

TEST(ApproachingBall, EndsWhenTheBallIsInTheGripper) {
    Rig r;
    EXPECT_EQ(r.step(ball_at(0, 15)).active, Behaviour::approaching_ball);
    EXPECT_NE(r.step(holding(false)).active, Behaviour::approaching_ball);
    EXPECT_TRUE(r.c.memory().ball_held);
}

TEST(WallSquare, ABallAtATiltedWallIsApproachedOffItTowardTheWallsNormal) {
    BehaviorConfig cfg = scripted();
    // Tilt + : the robot must turn left to face the wall square, so the point in front of the
    // ball is to its right: aim right of the ball (negative turn), by at most wall_square_max_deg.
    Rig a(cfg);
    MotionCommand m = a.step(ball_at_wall(0.1f, 8));
    ASSERT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(std::lround(-cfg.approaching_ball.approach_gain_deg_s_per_deg * cfg.approaching_ball.wall_square_max_deg)));
    Rig b(cfg);
    m = b.step(ball_at_wall(-0.01f, 8));  // -0.57 deg: about 4 deg off the normal at 60 cm
    ASSERT_EQ(m.active, Behaviour::approaching_ball);
    const float angle = 0.01f * 57.29578f * (60 + 10) / cfg.approaching_ball.wall_tilt_scale_cm;
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(std::lround(cfg.approaching_ball.approach_gain_deg_s_per_deg * cfg.approaching_ball.wall_square_gain * angle)));
    EXPECT_GT(m.rot_deg_s, 0);
    // HALCON's -pi for a level band is level (folded), not a tilt.
    Rig c(cfg);
    EXPECT_EQ(c.step(ball_at_wall(static_cast<float>(-M_PI), 8)).rot_deg_s, 0);
}

TEST(WallSquare, NotForABallInFrontOfAFarWallNorWhenOff) {
    BehaviorConfig cfg = scripted();
    Rig far(cfg);  // the line ends 10 rows above the ball's top: the wall is well behind it
    EXPECT_EQ(far.step(ball_at_wall(0.1f, 8 - cfg.approaching_ball.wall_ball_rows - 1)).rot_deg_s, 0);
    Rig close(cfg);  // closer than wall_square_min_cm: aim at the ball to catch it
    vision::Percept p = ball_at_wall(0.1f, 8);
    p.ball.distance_cm = cfg.approaching_ball.wall_square_min_cm - 1;
    EXPECT_EQ(close.step(p).rot_deg_s, 0);
    cfg.approaching_ball.wall_square_gain = 0;
    Rig off(cfg);
    EXPECT_EQ(off.step(ball_at_wall(0.1f, 8)).rot_deg_s, 0);
}

TEST(ApproachingBallModule, ActiveWhileTheBallIsSeenAndNotHeld) {
    const MemoryConfig mc;
    Memory m;
    m.update(nothing(), 0, mc);
    EXPECT_FALSE(approaching_ball_active(m, false));
    EXPECT_TRUE(approaching_ball_active(m, true));  // a way round under way
    m.update(ball_at(5, 100), 1000, mc);
    EXPECT_TRUE(approaching_ball_active(m, false));
    m.update(holding(false), 2000, mc);
    EXPECT_FALSE(approaching_ball_active(m, true));
}

TEST(ApproachingBallModule, ServoTurnsInProportionRampsDownAndTurnsOnTheSpotFarOff) {
    const ApproachingBallConfig cfg;
    const MemoryConfig mc;
    Memory m;
    ApproachingBall a;
    m.update(ball_at(10, 200), 0, mc);
    a.update(ball_at(10, 200), m, cfg);
    MotionCommand out = servo(a.input(m, cfg));
    EXPECT_EQ(out.rot_deg_s, 20);  // 2 deg/s per deg
    EXPECT_EQ(out.trans_mm_s, 400);
    m.update(ball_at(0, 40), 1000, mc);
    out = servo(a.input(m, cfg));
    EXPECT_EQ(out.trans_mm_s, 250);  // 100 + 300 * 40 / 80
    m.update(ball_at(30, 100), 2000, mc);
    out = servo(a.input(m, cfg));
    EXPECT_EQ(out.trans_mm_s, 0);
    EXPECT_EQ(out.rot_deg_s, 60);  // clamped
}

TEST(ApproachingBallModule, TowardAWaypointDrivesInPhaseZeroOnly) {
    const ApproachingBallConfig cfg;
    Waypoint w;
    w.bearing_deg = 5;
    w.distance_cm = 30;
    w.drive = true;
    w.max_mm_s = 300;
    MotionCommand out = ApproachingBall::toward(w, cfg);
    EXPECT_EQ(out.trans_mm_s, 190);  // 100 + 3 * 30
    EXPECT_EQ(out.rot_deg_s, 10);
    w.distance_cm = 100;
    EXPECT_EQ(ApproachingBall::toward(w, cfg).trans_mm_s, 300);
    w.drive = false;
    EXPECT_EQ(ApproachingBall::toward(w, cfg).trans_mm_s, 0);
}
