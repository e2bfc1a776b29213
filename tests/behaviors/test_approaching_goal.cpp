// Tests of approaching goal (the servo on the goal's bearing), through the controller on scripted percepts.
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

TEST(ApproachingGoal, TurnsUntilTheGoalIsCentredThenShoots) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    MotionCommand m = r.step(holding(true, -15, 150));
    EXPECT_EQ(m.active, Behaviour::approaching_goal);
    EXPECT_LT(m.rot_deg_s, 0);
    EXPECT_GE(-m.rot_deg_s, static_cast<int>(cfg.approaching_goal.goal_min_rot_deg_s));
    EXPECT_LE(-m.rot_deg_s, static_cast<int>(cfg.approaching_goal.goal_max_rot_deg_s));
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.approaching_goal.goal_creep_mm_s));
    EXPECT_TRUE(r.c.report().suppressed & bit(Behaviour::approaching_ball));
    m = r.step(holding(true, 6, 150));
    EXPECT_EQ(m.active, Behaviour::approaching_goal);
    EXPECT_GT(m.rot_deg_s, 0);
    m = r.step(holding(true, cfg.approaching_goal.goal_centred_deg - 0.5f, 150));
    EXPECT_EQ(m.active, Behaviour::shooting);
}

TEST(ApproachingGoalModule, ActiveHeldWithTheGoalOffCentreItsInputTheGoalsBearing) {
    const MemoryConfig mc;
    const ApproachingGoalConfig cfg;
    Memory m;
    m.update(holding(true, 10), 0, mc);
    EXPECT_TRUE(approaching_goal_active(m, cfg));
    EXPECT_FALSE(goal_centred(m, cfg));
    MotionCommand out = servo(approaching_goal_input(m, cfg));
    EXPECT_EQ(out.rot_deg_s, 15);  // 1.5 deg/s per deg
    EXPECT_EQ(out.trans_mm_s, static_cast<int>(cfg.goal_creep_mm_s));
    m.update(holding(true, 5), 1000, mc);  // 7.5 deg/s is below the base's deadband: 8
    EXPECT_EQ(servo(approaching_goal_input(m, cfg)).rot_deg_s, 8);
    m.update(holding(true, 3), 2000, mc);
    EXPECT_TRUE(goal_centred(m, cfg));
    EXPECT_FALSE(approaching_goal_active(m, cfg));
}

TEST(ApproachingGoalModule, CentredWhenTheHeadingPassesWithinTheAimHalfWidthOfTheGoalsCentre) {
    const MemoryConfig mc;
    ApproachingGoalConfig cfg;
    cfg.goal_centred_deg = 4;
    cfg.goal_aim_half_cm = 15;
    Memory m;
    m.update(holding(true, 10, 70), 0, mc);  // 70 cm * sin 10 deg = 12.2 cm off the centre
    EXPECT_TRUE(goal_centred(m, cfg));
    EXPECT_FALSE(approaching_goal_active(m, cfg));
    m.update(holding(true, -10, 70), 1000, mc);
    EXPECT_TRUE(goal_centred(m, cfg));
    m.update(holding(true, 10, 100), 2000, mc);  // 17.4 cm: not
    EXPECT_FALSE(goal_centred(m, cfg));
    EXPECT_TRUE(approaching_goal_active(m, cfg));
    m.update(holding(true, 3, 400), 3000, mc);  // 20.9 cm, but within the bearing
    EXPECT_TRUE(goal_centred(m, cfg));
    cfg.goal_aim_half_cm = 0;  // off: the bearing alone
    m.update(holding(true, 10, 70), 4000, mc);
    EXPECT_FALSE(goal_centred(m, cfg));
    m.update(holding(false), 5000, mc);  // no goal in view: never centred
    cfg.goal_aim_half_cm = 15;
    EXPECT_FALSE(goal_centred(m, cfg));
}
