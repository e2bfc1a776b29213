// Tests of approaching goal (the servo on the goal's bearing), through the controller on scripted percepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/memory.hpp"
#include "behaviors/subsumption.hpp"
#include "tests/behaviors/scripted.hpp"
#include "tests/behaviors/thesis_tree.hpp"
#include "tests/behaviors/wall_profile.hpp"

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

TEST(ApproachingGoalModule, InLineWhenTheHeadingPassesWithinTheAimHalfWidthOfTheGoalsCentre) {
    const MemoryConfig mc;
    ApproachingGoalConfig cfg;
    cfg.goal_centred_deg = 4;
    cfg.goal_aim_half_cm = 15;
    Memory m;
    m.update(holding(true, 10, 70), 0, mc);  // 70 cm * sin 10 deg = 12.2 cm off the centre
    EXPECT_TRUE(goal_in_line(m, cfg));
    EXPECT_FALSE(goal_centred(m, cfg));  // the bearing alone: not centred
    m.update(holding(true, -10, 70), 1000, mc);
    EXPECT_TRUE(goal_in_line(m, cfg));
    m.update(holding(true, 10, 100), 2000, mc);  // 17.4 cm: not
    EXPECT_FALSE(goal_in_line(m, cfg));
    cfg.goal_aim_half_cm = 0;  // off
    m.update(holding(true, 10, 70), 3000, mc);
    EXPECT_FALSE(goal_in_line(m, cfg));
    cfg.goal_aim_half_cm = 15;
    m.update(holding(false), 4000, mc);  // no goal in view
    EXPECT_FALSE(goal_in_line(m, cfg));
}

namespace {

// Holding the ball beside a wall on the left (seen ahead before turning along it, y = 24 cm:
// the rear corner 5 cm from it), the goal 10 deg to the right at 70 cm: the turn toward it
// swings the rear corner into the wall. Returns the winners of the first and second cycle.
std::pair<Behaviour, Behaviour> held_beside_wall(float aim_half_cm, bool* filtered) {
    BehaviorConfig cfg = scripted();
    cfg.approaching_goal.goal_aim_half_cm = aim_half_cm;
    Controller c;
    std::string err;
    EXPECT_TRUE(c.init(cfg, thesis_tree(), err)) << err;
    Odometry odo;
    odo.valid = true;
    odo.th_rad = static_cast<float>(M_PI / 2);
    vision::Percept p;
    add_segment(p.wall, 24, 40, 24, -40, 30);
    c.step(p, 0, false, odo);
    odo.th_rad = 0;
    std::int64_t t = kPeriodUs;
    odo.t_us = t;
    vision::Percept h = holding(true, -10, 70);
    h.t_us = t;
    const Behaviour first = c.step(h, t, false, odo).active;
    *filtered = c.report().filtered;
    t += kPeriodUs;
    odo.t_us = t;
    h.t_us = t;
    return {first, c.step(h, t, false, odo).active};
}

}  // namespace

TEST(ApproachingGoal, AHeldTurnWithTheGoalInLineShoots) {
    bool filtered = false;
    const auto on = held_beside_wall(15, &filtered);
    EXPECT_EQ(on.first, Behaviour::approaching_goal);
    ASSERT_TRUE(filtered) << "the safety filter holds the turn toward the goal";
    EXPECT_EQ(on.second, Behaviour::shooting);
    const auto off = held_beside_wall(0, &filtered);  // the bearing alone: 10 deg is not centred
    EXPECT_TRUE(filtered);
    EXPECT_EQ(off.second, Behaviour::approaching_goal);
}
