// Tests of avoiding: the tree's collision answer, the manoeuvre, the forward gate, through the controller on scripted percepts.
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

TEST(Avoiding, CollisionOverridesEveryOtherBehaviourForItsManoeuvre) {
    BehaviorConfig cfg = scripted();
    const std::vector<vision::Percept> situations = {nothing(), ball_at(10, 100), holding(false),
                                                     holding(true, -15), holding(true, 0, 50)};
    for (const vision::Percept& s : situations) {
        Rig r(cfg);
        MotionCommand m = r.step(with_line(s, collision_line()));
        ASSERT_EQ(m.active, Behaviour::avoiding);
        EXPECT_EQ(r.c.report().tree_class, thesis_tree().class_index("1"));
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
        EXPECT_EQ(m.rot_deg_s, 0);
        const std::uint8_t others = r.c.report().active & ~bit(Behaviour::avoiding);
        EXPECT_EQ(r.c.report().inhibited & others, others);
        // The manoeuvre runs for its set time whatever the percepts say, backing off then turning.
        int back = 1, turn = 0;
        while (true) {
            m = r.step(s);
            if (m.active != Behaviour::avoiding) break;
            if (m.rot_deg_s == 0) {
                EXPECT_EQ(turn, 0) << "backed off again after turning";
                ++back;
            } else {
                // With the ball held the turn is capped (hold_max_rot_deg_s), or its stop throws it.
                const float lim = r.c.memory().ball_held ? std::min(cfg.avoiding.avoid_turn_deg_s, cfg.hold_max_rot_deg_s)
                                                         : cfg.avoiding.avoid_turn_deg_s;
                EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(lim));
                EXPECT_EQ(m.trans_mm_s, 0);
                ++turn;
            }
        }
        EXPECT_EQ(back, static_cast<int>((cfg.avoiding.avoid_back_us + kPeriodUs - 1) / kPeriodUs));
        EXPECT_EQ(back + turn,
                  static_cast<int>((cfg.avoiding.avoid_back_us + cfg.avoiding.avoid_turn_us + kPeriodUs - 1) / kPeriodUs));
        EXPECT_EQ(r.c.stats().avoid_triggers, 1u);
    }
}

TEST(Avoiding, NoCollisionLeavesTheOthersInCharge) {
    Rig r;
    const MotionCommand m = r.step(with_line(ball_at(5, 100), clear_line()));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().tree_class, thesis_tree().class_index("0"));
}

TEST(Avoiding, InterruptsAShotForGood) {
    BehaviorConfig cfg = scripted();
    cfg.shooting.long_shot_us = 10 * (cfg.avoiding.avoid_back_us + cfg.avoiding.avoid_turn_us);  // outlasts the manoeuvre
    Rig r(cfg);
    ASSERT_EQ(r.step(holding(true, 0, 150)).active, Behaviour::shooting);
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).active, Behaviour::avoiding);
    MotionCommand m;
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding);
    EXPECT_EQ(m.active, Behaviour::finding_ball);
}

TEST(Avoiding, TurnsAwayFromAnOffCentreLineElseTowardTheTarget) {
    BehaviorConfig cfg = scripted();
    auto turn_after_backing = [&](Rig& r, const vision::Percept& trigger) {
        r.step(trigger);
        MotionCommand m;
        do m = r.step(nothing());
        while (m.active == Behaviour::avoiding && m.rot_deg_s == 0);
        return m.rot_deg_s;
    };
    Rig a(cfg);
    EXPECT_LT(turn_after_backing(a, with_line(nothing(), collision_line(), 20)), 0);  // line left: go right
    Rig b(cfg);
    EXPECT_GT(turn_after_backing(b, with_line(nothing(), collision_line(), -20)), 0);
    Rig c(cfg);
    c.step(ball_at(30, 150));  // ball last seen left, line straight ahead
    EXPECT_GT(turn_after_backing(c, with_line(nothing(), collision_line(), 0)), 0);
}

TEST(Avoiding, UnroutableFeaturesAreCountedNotActedOn) {
    Rig r;
    vision::LineFeatures f = collision_line();
    f.sr_row2 = NAN;
    const MotionCommand m = r.step(with_line(ball_at(0, 100), f));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.stats().tree_missing, 1u);
    EXPECT_EQ(r.c.report().tree_class, -1);
}

TEST(Avoiding, ANearBallStraightAheadComesFirst) {
    // The collision line under a ball 40 cm ahead is the wall behind the ball: approach it.
    Rig r;
    MotionCommand m = r.step(with_line(ball_at(0, 40), collision_line()));
    EXPECT_EQ(m.active, Behaviour::approaching_ball);
    EXPECT_EQ(r.c.report().tree_class, -1);  // the tree was not asked
    // Off to the side, or farther than avoid_ball_ahead_cm, the tree decides as before.
    Rig side;
    EXPECT_EQ(side.step(with_line(ball_at(30, 40), collision_line())).active, Behaviour::avoiding);
    Rig far;
    EXPECT_EQ(far.step(with_line(ball_at(0, 100), collision_line())).active, Behaviour::avoiding);
    // Switched off (0), the thesis's rule: avoiding overrides everything.
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_ball_ahead_cm = 0;
    Rig thesis(cfg);
    EXPECT_EQ(thesis.step(with_line(ball_at(0, 40), collision_line())).active, Behaviour::avoiding);
}

TEST(AvoidGate, ACollisionTakesOverWhenTheLevelBelowDrivesForward) {
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_min_forward_mm_s = 100;
    Rig r(cfg);
    // A ball far off to the side (no ball-first rule) that the approach drives toward.
    const MotionCommand m = r.step(with_line(ball_at(12, 200), collision_line()));
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
    EXPECT_EQ(m.rot_deg_s, 0);
    EXPECT_EQ(r.c.report().inhibited & bit(Behaviour::approaching_ball), bit(Behaviour::approaching_ball));
    EXPECT_EQ(r.c.stats().avoid_triggers, 1u);
    // The whole manoeuvre: back-off then turn, as without the gate.
    int n = 1;
    while (r.step(ball_at(12, 200)).active == Behaviour::avoiding) ++n;
    EXPECT_EQ(n, static_cast<int>((cfg.avoiding.avoid_back_us + cfg.avoiding.avoid_turn_us + kPeriodUs - 1) / kPeriodUs));
}

TEST(AvoidGate, TurningTowardAWallOnlyBacksOffBrieflyStillTurning) {
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_min_forward_mm_s = 100;
    cfg.avoiding.avoid_turning_back_us = 600000;
    Rig r(cfg);
    // Nothing seen: finding ball turns on the spot; the first cycle picks its side.
    const MotionCommand search = r.step(nothing());
    ASSERT_EQ(search.active, Behaviour::finding_ball);
    ASSERT_EQ(search.trans_mm_s, 0);
    ASSERT_NE(search.rot_deg_s, 0);
    MotionCommand m = r.step(with_line(nothing(), collision_line()));
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
    EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
    int n = 1;
    while ((m = r.step(nothing())).active == Behaviour::avoiding) {
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
        EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
        ++n;
    }
    EXPECT_EQ(n, static_cast<int>((cfg.avoiding.avoid_turning_back_us + kPeriodUs - 1) / kPeriodUs));
    // Then the search carries on the same way, and no turn phase came in between.
    EXPECT_EQ(m.active, Behaviour::finding_ball);
    EXPECT_EQ(m.rot_deg_s, search.rot_deg_s);
    // With avoid_turning_back_us = 0 a collision answer while turning changes nothing.
    cfg.avoiding.avoid_turning_back_us = 0;
    Rig q(cfg);
    const MotionCommand s0 = q.step(nothing());
    for (int i = 0; i < 10; ++i) {
        const MotionCommand k = q.step(with_line(nothing(), collision_line()));
        EXPECT_EQ(k.active, Behaviour::finding_ball) << i;
        EXPECT_EQ(k.rot_deg_s, s0.rot_deg_s) << i;
    }
    EXPECT_EQ(q.c.stats().avoid_triggers, 0u);
    EXPECT_GT(q.c.stats().tree_queries, 0u);
}

TEST(AvoidGate, AShotAboutToStartIsForwardDriving) {
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_min_forward_mm_s = 100;
    Rig r(cfg);
    ASSERT_EQ(r.step(holding(false)).active, Behaviour::finding_goal);
    // Goal centred: a shot would start now, but the tree says collision.
    const MotionCommand m = r.step(with_line(holding(true, 0, 60), collision_line()));
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(r.c.stats().short_shots + r.c.stats().long_shots, 0u);
}


TEST(AvoidGate, ABlockedShortBackOffBecomesAFullEscape) {
    BehaviorConfig cfg = scripted();
    cfg.avoiding.avoid_min_forward_mm_s = 100;
    cfg.avoiding.avoid_turning_back_us = 5 * cfg.stall.stall_escape_after_us;  // outlasts the stall delay
    Rig r(cfg);
    const MotionCommand search = r.step(nothing());
    ASSERT_EQ(r.step(with_line(nothing(), collision_line())).trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s));
    // The wheels stall while it backs off turning: after stall_escape_after_us an escape starts,
    // driving forward (it was reversing) and turning against the blocked turn.
    MotionCommand m;
    for (int i = 0; i < 20 && !r.c.report().stall_escape; ++i) {
        vision::Percept p = nothing();
        p.t_us = r.now_us;
        m = r.c.step(p, r.now_us, true);
        r.now_us += kPeriodUs;
    }
    ASSERT_TRUE(r.c.report().stall_escape);
    EXPECT_EQ(r.c.stats().stall_escapes, 1u);
    EXPECT_EQ(m.active, Behaviour::avoiding);
    EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.avoiding.avoid_back_mm_s));
    // The escape's turn phase goes against the turn that was blocked.
    do m = r.step(nothing());
    while (m.active == Behaviour::avoiding && m.trans_mm_s != 0);
    ASSERT_EQ(m.active, Behaviour::avoiding);
    EXPECT_LT(static_cast<long>(m.rot_deg_s) * search.rot_deg_s, 0);
}

TEST(AvoidGate, TurningTowardTheWallLinesSideBacksOffPerAvoidTowardWallBack) {
    for (int mode = 0; mode <= 2; ++mode) {
        BehaviorConfig cfg = scripted();
        cfg.avoiding.avoid_min_forward_mm_s = 100;
        cfg.avoiding.avoid_turning_back_us = 600000;
        cfg.avoiding.avoid_toward_wall_back = mode;
        Rig r(cfg);
        const MotionCommand search = r.step(nothing());
        ASSERT_EQ(search.trans_mm_s, 0);
        ASSERT_NE(search.rot_deg_s, 0);
        // The line lies on the side the search turns to.
        const float toward = search.rot_deg_s > 0 ? 20.0f : -20.0f;
        const MotionCommand m = r.step(with_line(nothing(), collision_line(), toward));
        ASSERT_EQ(m.active, Behaviour::avoiding) << mode;
        EXPECT_EQ(m.trans_mm_s, -static_cast<int>(cfg.avoiding.avoid_back_mm_s)) << mode;
        const int want = mode == 0 ? search.rot_deg_s : mode == 1 ? 0 : -search.rot_deg_s;
        EXPECT_EQ(m.rot_deg_s, want) << mode;
        // On the other side (the turn leaves it) every mode keeps turning.
        Rig q(cfg);
        const MotionCommand s2 = q.step(nothing());
        const MotionCommand k = q.step(with_line(nothing(), collision_line(), -toward));
        ASSERT_EQ(k.active, Behaviour::avoiding) << mode;
        EXPECT_EQ(k.rot_deg_s, s2.rot_deg_s) << mode;
    }
}

TEST(AvoidingModule, TheTreesCollisionTurnsAwayFromTheLineThenBacksOffAndTurns) {
    Avoiding a;
    std::string err;
    ASSERT_TRUE(a.init(AvoidingConfig{}, thesis_tree(), err)) << err;
    SideRng rng(1);
    Memory m;
    const Collision none = a.ask(with_line(nothing(), clear_line()), m, false, rng, 0);
    EXPECT_FALSE(none.ahead);
    EXPECT_EQ(none.tree_class, 0);
    EXPECT_FALSE(a.ask(with_line(nothing(), collision_line()), m, true, rng, 0).ahead);  // ball first
    const Collision c = a.ask(with_line(nothing(), collision_line(), 20), m, false, rng, 0);  // line on the left
    ASSERT_TRUE(c.ahead);
    EXPECT_EQ(c.away, Side::right);
    a.start(0, c.away, false, 300);
    EXPECT_TRUE(a.running(0));
    MotionCommand out = a.command(0);
    EXPECT_EQ(out.trans_mm_s, -200);
    EXPECT_EQ(out.rot_deg_s, 0);
    out = a.command(1200000);
    EXPECT_EQ(out.trans_mm_s, 0);
    EXPECT_EQ(out.rot_deg_s, -60);
    EXPECT_FALSE(a.running(2100000));
    EXPECT_EQ(a.stats().avoid_triggers, 1u);
}

TEST(AvoidingModule, ForwardGateTakesOverAForwardDriveButOnlyBacksOffATurn) {
    Avoiding a;
    std::string err;
    ASSERT_TRUE(a.init(AvoidingConfig{}, thesis_tree(), err)) << err;
    Collision c;
    c.ahead = true;
    c.away = Side::left;
    MotionCommand turning;
    turning.rot_deg_s = 50;
    ASSERT_TRUE(a.take_over(c, nothing(), turning, 0, 0));
    MotionCommand out = a.command(0);
    EXPECT_EQ(out.trans_mm_s, -200);
    EXPECT_EQ(out.rot_deg_s, 50);  // still turning
    EXPECT_FALSE(a.running(450000));
    MotionCommand forward;
    forward.trans_mm_s = 300;
    ASSERT_TRUE(a.take_over(c, nothing(), forward, 300, 1000000));
    EXPECT_TRUE(a.running(1000000 + 1200000));  // the whole manoeuvre
    EXPECT_EQ(a.command(1000000 + 1200000).rot_deg_s, 60);
}

TEST(AvoidingModule, AStallEscapesThenReversesTheBlockedPhaseOnce) {
    Avoiding a;
    std::string err;
    ASSERT_TRUE(a.init(AvoidingConfig{}, thesis_tree(), err)) << err;
    SideRng rng(1);
    Memory m;
    EXPECT_TRUE(a.on_stall(0, 40, m, rng, 0));  // blocked turning left: escape turning right
    EXPECT_TRUE(a.escape());
    EXPECT_EQ(a.command(0).trans_mm_s, -200);
    EXPECT_EQ(a.command(1200000).rot_deg_s, -60);
    EXPECT_FALSE(a.on_stall(100000, 0, m, rng, -200));  // blocked backing off: forward now
    EXPECT_EQ(a.command(100000).trans_mm_s, 200);
    EXPECT_EQ(a.command(100000).rot_deg_s, -8);  // curving toward the turn side
    EXPECT_EQ(a.stats().stall_escapes, 1u);
}
