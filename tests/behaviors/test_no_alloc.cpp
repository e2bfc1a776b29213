// The controller's cycle allocates nothing: heap allocations are counted (tests/alloc) over
// 20,000 cycles of varied percepts (every behaviour, the avoid tree) run after init.
#include <gtest/gtest.h>

#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/subsumption.hpp"
#include "tests/alloc/alloc_counter.hpp"

TEST(NoAlloc, ControllerStepAndTreeClassifyAllocateNothing) {
    static behaviors::J48Tree tree;
    std::string err;
    ASSERT_TRUE(tree.load("models/avoid-thesis.j48", behaviors::line_feature_schema(), err)) << err;
    behaviors::Controller c;
    ASSERT_TRUE(c.init(behaviors::BehaviorConfig{}, tree, err)) << err;
    vision::Percept p;
    std::int64_t now = 0;
    alloc_counter::Scope scope;
    for (int k = 0; k < 20000; ++k, now += 58824) {
        p = vision::Percept{};
        p.t_us = now;
        switch (k % 7) {
            case 1: p.ball.seen = true; p.ball.bearing_deg = 12; p.ball.distance_cm = 90; break;
            case 2: case 3:  // held, goal to the side or centred
                p.ball.seen = true; p.ball.area_px = 1444; p.ball.cx = 39.5f; p.ball.y0 = 30; p.ball.y1 = 59;
                p.goal.seen = true; p.goal.bearing_deg = k % 7 == 2 ? -15.0f : 0.0f; p.goal.distance_cm = 60;
                break;
            case 4: p.line_seen = true; p.line_features.sr_row2 = 50; break;  // collision
            default: break;
        }
        c.step(p, now);
    }
    const long allocations = scope.count();
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(c.stats().avoid_triggers, 0u);
    EXPECT_GT(c.stats().short_shots, 0u);
}
