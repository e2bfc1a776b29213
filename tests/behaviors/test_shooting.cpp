// Tests of shooting: short and long shots, the kick and the brake, through the controller on scripted percepts.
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

TEST(Shooting, ShortShotUpTo65cmLongShotBeyondEachKicksThenStops) {
    BehaviorConfig cfg = scripted();
    auto cycles_for = [](std::int64_t us) { return static_cast<int>((us + kPeriodUs - 1) / kPeriodUs); };
    struct Case { float goal_cm; bool long_shot; };
    for (const Case c : {Case{40, false}, Case{65, false}, Case{65.5f, true}, Case{150, true}}) {
        Rig r(cfg);
        const MotionCommand first = r.step(holding(true, 0, c.goal_cm));
        ASSERT_EQ(first.active, Behaviour::shooting) << c.goal_cm;
        EXPECT_EQ(r.c.report().shot_long, c.long_shot) << c.goal_cm;
        EXPECT_EQ(first.trans_mm_s, static_cast<int>(c.long_shot ? cfg.shooting.long_shot_mm_s : cfg.shooting.short_shot_mm_s));
        EXPECT_EQ(first.rot_deg_s, 0);
        // The ball leaves: nothing in view; the kick goes on for its set time, then a stop.
        int kick = 1, brake = 0;
        while (true) {
            const MotionCommand m = r.step(nothing());
            if (m.active != Behaviour::shooting) break;
            if (m.trans_mm_s > 0) {
                EXPECT_EQ(brake, 0) << "kicked again after stopping";
                ++kick;
            } else {
                EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.shooting.shot_brake_mm_s));
                ++brake;
            }
        }
        EXPECT_EQ(kick, cycles_for(c.long_shot ? cfg.shooting.long_shot_us : cfg.shooting.short_shot_us)) << c.goal_cm;
        EXPECT_EQ(kick + brake, cycles_for((c.long_shot ? cfg.shooting.long_shot_us : cfg.shooting.short_shot_us) + cfg.shooting.shot_brake_us));
        EXPECT_EQ(r.c.stats().long_shots, c.long_shot ? 1u : 0u);
        EXPECT_EQ(r.c.stats().short_shots, c.long_shot ? 0u : 1u);
    }
    // The abrupt increase: the shot's speed is above everything the approach behaviours command.
    EXPECT_GT(cfg.shooting.short_shot_mm_s, cfg.approaching_ball.approach_max_mm_s);
}

TEST(Shooting, KickEndsWhenTheGoalHasComeReleaseFractionCloser) {
    BehaviorConfig cfg = scripted();
    cfg.shooting.shot_release_fraction = 0.6f;
    Rig r(cfg);
    const float start_cm = 150;
    ASSERT_EQ(r.step(holding(true, 0, start_cm)).active, Behaviour::shooting);
    EXPECT_GT(r.step(holding(true, 0, cfg.shooting.shot_release_fraction * start_cm + 1)).trans_mm_s, 0);
    const MotionCommand close = r.step(holding(true, 0, cfg.shooting.shot_release_fraction * start_cm - 1));
    EXPECT_EQ(close.active, Behaviour::shooting);
    EXPECT_EQ(close.trans_mm_s, static_cast<int>(cfg.shooting.shot_brake_mm_s));
    int brake = 1;
    while (r.step(nothing()).active == Behaviour::shooting) ++brake;
    EXPECT_EQ(brake, static_cast<int>((cfg.shooting.shot_brake_us + kPeriodUs - 1) / kPeriodUs));
    // With the fraction at 0 the kick lasts its whole time whatever the goal distance does.
    cfg.shooting.shot_release_fraction = 0;
    Rig full(cfg);
    ASSERT_EQ(full.step(holding(true, 0, 60)).active, Behaviour::shooting);
    int kick = 1;
    while (full.step(holding(true, 0, 10)).trans_mm_s > 0) ++kick;
    EXPECT_EQ(kick, static_cast<int>((cfg.shooting.short_shot_us + kPeriodUs - 1) / kPeriodUs));
}

TEST(ShootingModule, ShortOrLongByGoalDistanceKickThenBrakeInterruptEnds) {
    const ShootingConfig cfg;
    Shooting s;
    s.reset();
    EXPECT_FALSE(s.running(0));
    s.start(0, 60, cfg);
    EXPECT_FALSE(s.last_long());
    EXPECT_TRUE(s.running(0));
    EXPECT_EQ(s.command(0, cfg).trans_mm_s, 600);
    EXPECT_EQ(s.command(cfg.short_shot_us, cfg).trans_mm_s, -150);
    EXPECT_TRUE(s.running(cfg.short_shot_us + cfg.shot_brake_us - 1));
    EXPECT_FALSE(s.running(cfg.short_shot_us + cfg.shot_brake_us));
    s.start(10000000, 100, cfg);
    EXPECT_TRUE(s.last_long());
    EXPECT_EQ(s.command(10000000, cfg).trans_mm_s, 750);
    s.interrupt(10500000);
    EXPECT_FALSE(s.running(10500000));
    EXPECT_EQ(s.short_shots(), 1u);
    EXPECT_EQ(s.long_shots(), 1u);
}
