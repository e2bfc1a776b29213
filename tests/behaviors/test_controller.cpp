// Tests of the controller: the wiring, the arbiter's invariants, the output stage (limits, carrying), init, through the controller on scripted percepts.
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

TEST(Arbiter, WiringPointsFromHigherToLowerLevels) {
    for (const Wire& w : kWiring) EXPECT_GT(static_cast<int>(w.from), static_cast<int>(w.to)) << w.why;
}

// Random percept streams: every cycle exactly one active level survives the wiring, it is the
// winner, it is reported, and every other active level was inhibited or suppressed.

TEST(Arbiter, ExactlyOneActiveLevelSurvivesEachCycle) {
    std::srand(7);
    Rig r;
    for (int k = 0; k < 5000; ++k) {
        vision::Percept p;
        const int kind = std::rand() % 6;
        if (kind == 1) p = ball_at(static_cast<float>(std::rand() % 60 - 30), 20 + std::rand() % 200);
        if (kind == 2) p = holding(false);
        if (kind >= 3) p = holding(true, static_cast<float>(std::rand() % 40 - 20), 30 + std::rand() % 150);
        if (std::rand() % 10 == 0) p = with_line(p, std::rand() % 2 ? collision_line() : clear_line());
        const MotionCommand m = r.step(p);
        const ArbiterReport& rep = r.c.report();
        ASSERT_NE(m.active, Behaviour::none);
        EXPECT_EQ(m.active, rep.winner);
        EXPECT_TRUE(rep.active & bit(rep.winner));
        const std::uint8_t losers = rep.active & ~bit(rep.winner);
        EXPECT_EQ((rep.inhibited | rep.suppressed) & losers, losers) << "cycle " << k;
        EXPECT_FALSE((rep.inhibited | rep.suppressed) & bit(rep.winner));
        EXPECT_LE(std::abs(m.trans_mm_s), 750);
        EXPECT_LE(std::abs(m.rot_deg_s), 100);
    }
    std::uint64_t sum = 0;
    for (int b = 0; b < kBehaviourCount; ++b) sum += r.c.stats().cycles_in[b];
    EXPECT_EQ(sum, 5000u);
    for (int b = 1; b < kBehaviourCount; ++b) EXPECT_GT(r.c.stats().cycles_in[b], 0u) << behaviour_name(static_cast<Behaviour>(b));
}

TEST(Arbiter, DeterministicForASeedAndResetReplays) {
    auto run = [](Rig& r, unsigned stream) {
        std::srand(stream);
        std::vector<int> out;
        for (int k = 0; k < 2000; ++k) {
            vision::Percept p;
            const int kind = std::rand() % 5;
            if (kind == 1) p = ball_at(static_cast<float>(std::rand() % 60 - 30), 100);
            if (kind == 2) p = holding(false);
            if (kind == 3) p = holding(true, static_cast<float>(std::rand() % 40 - 20), 100);
            if (std::rand() % 8 == 0) p = with_line(p, collision_line(), 0);
            const MotionCommand m = r.step(p);
            out.push_back(m.trans_mm_s * 1000 + m.rot_deg_s * 10 + static_cast<int>(m.active));
        }
        return out;
    };
    BehaviorConfig cfg = scripted();
    cfg.seed = 42;
    Rig a(cfg), b(cfg);
    const std::vector<int> ra = run(a, 3);
    EXPECT_EQ(ra, run(b, 3));
    a.c.reset();
    a.now_us = 0;
    EXPECT_EQ(ra, run(a, 3));
}

TEST(Arbiter, CommandsAreClampedToTheBasesLimits) {
    BehaviorConfig cfg = scripted();
    cfg.approaching_ball.approach_max_mm_s = 2000;
    cfg.approaching_ball.approach_max_rot_deg_s = 400;
    cfg.approaching_ball.approach_gain_deg_s_per_deg = 50;
    Rig r(cfg);
    const MotionCommand m = r.step(ball_at(10, 300));
    EXPECT_EQ(m.trans_mm_s, 750);
    EXPECT_EQ(m.rot_deg_s, 100);
}

TEST(Controller, InitRefusesAMissingTreeOrCollisionClass) {
    Controller c;
    std::string err;
    J48Tree empty;
    EXPECT_FALSE(c.init(BehaviorConfig{}, empty, err));
    EXPECT_NE(err.find("not loaded"), std::string::npos);
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_collision_label = "crash";
    EXPECT_FALSE(c.init(cfg, thesis_tree(), err));
    EXPECT_NE(err.find("no class 'crash'"), std::string::npos) << err;
}

TEST(CarryingTheBall, SpeedFallsNoFasterThanHoldDecel) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    const MotionCommand approach = r.step(ball_at(0, 200));
    ASSERT_EQ(approach.trans_mm_s, static_cast<int>(cfg.approaching_ball.approach_max_mm_s));
    // Caught: finding goal wants 0 mm/s, the command ramps down at hold_decel_mm_s2.
    int prev = approach.trans_mm_s, cycles = 0;
    while (true) {
        const MotionCommand m = r.step(holding(false));
        ASSERT_EQ(m.active, Behaviour::finding_goal);
        EXPECT_LE(m.trans_mm_s, prev);
        EXPECT_GE(m.trans_mm_s, prev - static_cast<int>(cfg.hold_decel_mm_s2 * kPeriodUs * 1e-6) - 1);
        prev = m.trans_mm_s;
        ++cycles;
        if (m.trans_mm_s == 0) break;
        ASSERT_LT(cycles, 100);
    }
    const double want_s = cfg.approaching_ball.approach_max_mm_s / cfg.hold_decel_mm_s2;
    EXPECT_NEAR(cycles * kPeriodUs * 1e-6, want_s, 2 * kPeriodUs * 1e-6);
    // Without the ball there is no ramp: losing it stops the robot at once.
    Rig free_robot(cfg);
    free_robot.step(ball_at(0, 200));
    EXPECT_EQ(free_robot.step(nothing()).trans_mm_s, 0);
}

TEST(Carrying, NoTurnFasterThanTheHoldLimitWithTheBall) {
    BehaviorConfig cfg = scripted();
    cfg.finding_goal.goal_search_rot_deg_s = 80;  // asks for more than the fork holds
    Rig r(cfg);
    for (int i = 0; i < 5; ++i) {
        const MotionCommand m = r.step(holding(false));
        EXPECT_EQ(m.active, Behaviour::finding_goal);
        EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(cfg.hold_max_rot_deg_s));
    }
    // Without the ball the same search turns at its own rate.
    BehaviorConfig b = scripted();
    b.finding_ball.ball_search_rot_deg_s = 80;
    Rig free_robot(b);
    EXPECT_EQ(std::abs(free_robot.step(nothing()).rot_deg_s), 80);
}

TEST(ArbiterModule, TheHighestUnblockedActiveLevelWinsWithItsMasks) {
    Arbitration a = arbitrate(bit(Behaviour::finding_ball));
    EXPECT_EQ(a.winner, Behaviour::finding_ball);
    EXPECT_EQ(a.inhibited, 0);
    a = arbitrate(bit(Behaviour::finding_ball) | bit(Behaviour::finding_goal));
    EXPECT_EQ(a.winner, Behaviour::finding_goal);
    EXPECT_EQ(a.suppressed, bit(Behaviour::finding_ball));
    a = arbitrate(bit(Behaviour::finding_ball) | bit(Behaviour::approaching_goal));
    EXPECT_EQ(a.winner, Behaviour::approaching_goal);
    EXPECT_EQ(a.suppressed, bit(Behaviour::approaching_ball));
    EXPECT_EQ(a.inhibited, bit(Behaviour::finding_ball));
    a = arbitrate(bit(Behaviour::finding_ball) | bit(Behaviour::shooting) | bit(Behaviour::avoiding));
    EXPECT_EQ(a.winner, Behaviour::avoiding);
    EXPECT_TRUE(a.inhibited & bit(Behaviour::shooting));
}
