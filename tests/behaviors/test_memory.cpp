// Tests of the memory module: remembered sides, the wall line, the ball-in-gripper decision, through the controller on scripted percepts.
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

TEST(Memory, RemembersSideAndAgeOfBallAndGoal) {
    BehaviorConfig cfg = scripted();
    Memory m;
    vision::Percept p;
    p.ball = object(20, 100);
    p.goal = object(-3, 150);
    m.update(p, 1000, cfg.memory);
    EXPECT_EQ(m.ball.side, Side::left);
    EXPECT_EQ(m.goal.side, Side::centre);
    EXPECT_EQ(m.goal.lateral, Side::unknown);
    m.update(ball_at(-20, 100), 2000, cfg.memory);
    EXPECT_EQ(m.ball.side, Side::right);
    EXPECT_EQ(m.goal.side, Side::centre);  // not seen: remembered
    EXPECT_FALSE(m.goal.seen_now);
    EXPECT_EQ(m.goal.age_us(5000), 4000);
    m.update(ball_at(2, 100), 3000, cfg.memory);
    EXPECT_EQ(m.ball.side, Side::centre);
    EXPECT_EQ(m.ball.lateral, Side::right);  // a centred sighting keeps the last lateral side
    EXPECT_EQ(Memory{}.ball.age_us(10), -1);
}

TEST(Memory, ForgetsAfterForgetUsOnlyWhenSet) {
    BehaviorConfig cfg = scripted();
    Memory m;
    m.update(ball_at(20, 100), 0, cfg.memory);
    m.update(nothing(), 100000000, cfg.memory);
    EXPECT_EQ(m.ball.side, Side::left);  // default: never forgets
    cfg.memory.forget_us = 1000000;
    m.update(nothing(), 100000001, cfg.memory);
    EXPECT_EQ(m.ball.side, Side::unknown);
}

TEST(Memory, RemembersTheLastWallLineFolded) {
    BehaviorConfig cfg = scripted();
    Memory m;
    vision::Percept p;
    p.line_seen = true;
    p.line_features.phi = static_cast<float>(-M_PI) + 0.1f;  // a band tilted by 0.1 rad, HALCON's way
    p.line_features.sr_row2 = 17;
    m.update(p, 1000, cfg.memory);
    EXPECT_TRUE(m.wall.seen_now);
    EXPECT_NEAR(m.wall.tilt_deg, 0.1f * 57.29578f, 1e-3);
    EXPECT_EQ(m.wall.bottom_row, 17);
    m.update(vision::Percept{}, 2000, cfg.memory);
    EXPECT_FALSE(m.wall.seen_now);
    EXPECT_EQ(m.wall.last_seen_us, 1000);
    EXPECT_NEAR(m.wall.tilt_deg, 0.1f * 57.29578f, 1e-3);
}

TEST(Gripper, LargeBottomCentreBlobIsHeldOthersAreNot) {
    BehaviorConfig cfg = scripted();
    EXPECT_TRUE(ball_in_gripper(held_ball(), cfg.memory));
    vision::ObjectObservation o = held_ball();
    o.area_px = static_cast<std::int32_t>(cfg.memory.grip_min_area_px - 1);
    EXPECT_FALSE(ball_in_gripper(o, cfg.memory));
    o = held_ball();
    o.y1 = static_cast<std::int16_t>(59 - cfg.memory.grip_bottom_margin_px - 1);
    EXPECT_FALSE(ball_in_gripper(o, cfg.memory));
    o = held_ball();
    o.cx = 39.5f + cfg.memory.grip_max_offset_px + 1;
    EXPECT_FALSE(ball_in_gripper(o, cfg.memory));
    o = held_ball();  // 6 cm short of the pocket: as large, but its top is higher
    o.y0 = 22;
    o.area_px = 1590;
    EXPECT_FALSE(ball_in_gripper(o, cfg.memory));
    o = held_ball();
    o.seen = false;
    EXPECT_FALSE(ball_in_gripper(o, cfg.memory));
}

TEST(Gripper, HeldStateBridgesShortDropoutsOnly) {
    BehaviorConfig cfg = scripted();
    Memory m;
    m.update(holding(false), 0, cfg.memory);
    EXPECT_TRUE(m.ball_held);
    m.update(nothing(), cfg.memory.grip_hold_us, cfg.memory);  // out of view, within the hold time
    EXPECT_TRUE(m.ball_held);
    m.update(nothing(), cfg.memory.grip_hold_us + 1, cfg.memory);
    EXPECT_FALSE(m.ball_held);
    m.update(holding(false), 10000000, cfg.memory);
    EXPECT_TRUE(m.ball_held);
    m.update(ball_at(10, 80), 10000001, cfg.memory);  // seen away from the gripper: released at once
    EXPECT_FALSE(m.ball_held);
}

TEST(MemoryModule, ReleaseForgetsTheHeldBallAtOnce) {
    const MemoryConfig cfg;
    Memory m;
    m.update(holding(false), 0, cfg);
    ASSERT_TRUE(m.ball_held);
    m.release();
    EXPECT_FALSE(m.ball_held);
    m.update(nothing(), 1000, cfg);  // within grip_hold_us, but released: not held
    EXPECT_FALSE(m.ball_held);
}
