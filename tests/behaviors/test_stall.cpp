// Tests of the stall rules (wheel and visual) and the escapes, through the controller on scripted percepts.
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

TEST(StallEscape, WheelStallWhileTurningBacksOffAndTurnsTheOtherWay) {
    BehaviorConfig cfg = scripted();
    cfg.seed = 3;
    Rig r(cfg);
    r.step(ball_at(30, 150));  // ball last seen left: the search turns left
    MotionCommand m = r.step(nothing());
    ASSERT_EQ(m.active, Behaviour::finding_ball);
    ASSERT_GT(m.rot_deg_s, 0);
    const int cycles_to_escape = static_cast<int>((cfg.stall.stall_escape_after_us + kPeriodUs - 1) / kPeriodUs);
    for (int k = 0; k < cycles_to_escape; ++k) {
        m = r.c.step(nothing(), r.now_us, true);
        r.now_us += kPeriodUs;
        EXPECT_EQ(m.active, Behaviour::finding_ball) << k;
    }
    m = r.c.step(nothing(), r.now_us, true);
    r.now_us += kPeriodUs;
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_TRUE(r.c.report().stall_escape);
    EXPECT_EQ(r.c.stats().stall_escapes, 1u);
    EXPECT_EQ(r.c.stats().avoid_triggers, 0u);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding && m.rot_deg_s == 0);
    EXPECT_LT(m.rot_deg_s, 0);  // blocked turning left: escape to the right
}

TEST(StallEscape, BlockedWhileBackingOffGoesForwardInstead) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).active, Behaviour::avoiding);
    MotionCommand m;
    for (int k = 0; k < 20; ++k) {
        m = r.c.step(nothing(), r.now_us, true);  // the back-off is blocked
        r.now_us += kPeriodUs;
        if (m.trans_mm_s > 0) break;
    }
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.avoiding.avoid_back_mm_s));
}

TEST(StallEscape, NoMotionCommandedOrDisabledMeansNoEscape) {
    BehaviorConfig cfg;
    // A stall report before anything was commanded is not a stall.
    Rig r(cfg);
    EXPECT_EQ(r.c.step(holding(false), 0, true).active, Behaviour::finding_goal);
    // With both stall rules off nothing escapes, however long the wheels stall.
    cfg.stall.stall_escape_after_us = 0;
    cfg.stall.visual_stall_us = 0;
    Rig off(cfg);
    for (int k = 0; k < 60; ++k) {
        const MotionCommand m = off.c.step(nothing(), off.now_us, true);
        off.now_us += kPeriodUs;
        EXPECT_NE(m.active, Behaviour::avoiding);
    }
    EXPECT_EQ(off.c.stats().stall_escapes, 0u);
}

TEST(StallEscape, AnImageThatStopsMovingWhileTurningIsAStall) {
    BehaviorConfig cfg;
    cfg.stall.stall_escape_after_us = 0;  // camera only
    // The wall line in view, not a collision for the tree, and it does not move.
    const vision::Percept still = with_line(nothing(), clear_line(), 5);
    Rig r(cfg);
    int k = 0;
    MotionCommand m;
    for (; k < 60; ++k) {
        m = r.step(still);
        if (m.active == Behaviour::avoiding) break;
    }
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(r.c.stats().visual_stalls, 1u);
    EXPECT_NEAR(k * kPeriodUs, cfg.stall.visual_stall_us, 2 * kPeriodUs);
    // The same line drifting across the image as the robot turns: no stall.
    Rig moving(cfg);
    for (int j = 0; j < 60; ++j) {
        vision::Percept p = still;
        p.line.cx = static_cast<float>(10 + (j * 3) % 60);
        EXPECT_NE(moving.step(p).active, Behaviour::avoiding) << j;
    }
    // A held ball is always still in the image: alone it is no evidence of a stall.
    Rig held(cfg);
    for (int j = 0; j < 60; ++j) EXPECT_NE(held.step(holding(false)).active, Behaviour::avoiding) << j;
}

// ---- the rules added for the simulated field (docs/experiments.md) ----

TEST(StallEscape, SlowDriftIsNoVisualStall) {
    // Backing away from a wall moves its line less than a pixel a frame; over a second that is
    // several pixels, so the image is not still.
    BehaviorConfig cfg;  // the camera-only stall rule on
    Rig r(cfg);
    for (int i = 0; i < 40; ++i) {
        vision::Percept p = with_line(nothing(), clear_line());
        p.line.cy = 20.0f + 0.4f * static_cast<float>(i);
        r.step(p);
    }
    EXPECT_EQ(r.c.stats().visual_stalls, 0u);
    // The same line standing still is one.
    Rig still(cfg);
    for (int i = 0; i < 40; ++i) still.step(with_line(nothing(), clear_line()));
    EXPECT_GE(still.c.stats().visual_stalls, 1u);
}

TEST(StallRulesModule, WheelStallWhileDrivenIsDueAfterItsTimeOnly) {
    const StallConfig cfg;
    StallRules s;
    s.reset();
    MotionCommand moving;
    moving.rot_deg_s = 40;
    const MotionCommand still;
    EXPECT_FALSE(s.update(nothing(), true, false, moving, moving, -1, 0, cfg));
    EXPECT_FALSE(s.update(nothing(), true, false, moving, moving, 0, 200000, cfg));
    EXPECT_TRUE(s.update(nothing(), true, false, moving, moving, 200000, 300000, cfg));
    EXPECT_FALSE(s.update(nothing(), true, false, still, still, 300000, 400000, cfg));  // not driven
    EXPECT_FALSE(s.update(nothing(), true, false, still, still, 400000, 900000, cfg));
}

TEST(StallRulesModule, AnImageThatStopsMovingWhileDrivenIsAVisualStall) {
    const StallConfig cfg;
    StallRules s;
    s.reset();
    MotionCommand moving;
    moving.trans_mm_s = 200;
    const vision::Percept p = ball_at(10, 100);
    std::int64_t t = 0;
    bool due = false;
    for (; t <= 1200000 && !due; t += kPeriodUs) due = s.update(p, false, false, moving, moving, t - kPeriodUs, t, cfg);
    EXPECT_TRUE(due);
    EXPECT_GE(t, cfg.visual_stall_us);
    EXPECT_EQ(s.visual_stalls(), 1u);
    vision::Percept moved = p;  // a frame that moved resets the run
    moved.ball.cx += 3;
    EXPECT_FALSE(s.update(moved, false, false, moving, moving, t, t + kPeriodUs, cfg));
}
