// Tests of finding goal (the search module on the goal's side), through the controller on scripted percepts.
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

TEST(FindingGoal, TurnsWithTheBallTowardTheGoalsLastSide) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    vision::Percept p = ball_at(0, 100);
    p.goal = object(-30, 200);  // goal seen on the right while going for the ball
    r.step(p);
    MotionCommand m = r.step(holding(false));
    EXPECT_EQ(m.active, Behaviour::finding_goal);
    EXPECT_EQ(m.rot_deg_s, -static_cast<int>(cfg.finding_goal.goal_search_rot_deg_s));
    EXPECT_GT(m.trans_mm_s, 0);  // still ramping down from the approach (see CarryingTheBall)
    // finding goal runs the search module on its own input: finding ball is suppressed.
    EXPECT_TRUE(r.c.report().suppressed & bit(Behaviour::finding_ball));
    EXPECT_TRUE(r.c.report().active & bit(Behaviour::finding_ball));
}

TEST(FindingGoalModule, ActiveWithTheBallHeldAndTheGoalOutOfViewItsInputTheGoalsSide) {
    const MemoryConfig mc;
    Memory m;
    m.update(holding(true, 20), 0, mc);  // goal seen on the left
    EXPECT_FALSE(finding_goal_active(m));
    m.update(holding(false), 1000, mc);
    EXPECT_TRUE(finding_goal_active(m));
    const FindingGoalConfig cfg;
    const SearchInput in = finding_goal_input(m, cfg);
    EXPECT_TRUE(in.goal);
    EXPECT_EQ(in.side, Side::left);
    EXPECT_EQ(in.target, &m.goal);
    EXPECT_EQ(in.rot_deg_s, cfg.goal_search_rot_deg_s);
    Memory free_ball;
    free_ball.update(nothing(), 0, mc);
    EXPECT_FALSE(finding_goal_active(free_ball));
}
