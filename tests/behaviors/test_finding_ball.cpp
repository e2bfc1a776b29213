// Tests of finding ball and its search module, through the controller on scripted percepts.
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

TEST(FindingBall, TurnsTowardTheSideLastSeen) {
    Rig r;
    r.step(ball_at(25, 120));  // ball seen on the left
    MotionCommand m = r.step(nothing());
    EXPECT_EQ(m.active, Behaviour::finding_ball);
    EXPECT_EQ(m.trans_mm_s, 0);
    EXPECT_EQ(m.rot_deg_s, static_cast<int>(BehaviorConfig{}.finding_ball.ball_search_rot_deg_s));
    r.step(ball_at(-25, 120));
    m = r.step(nothing());
    EXPECT_EQ(m.rot_deg_s, -static_cast<int>(BehaviorConfig{}.finding_ball.ball_search_rot_deg_s));
    r.step(ball_at(1, 120));  // centred, last lateral side right
    EXPECT_LT(r.step(nothing()).rot_deg_s, 0);
}

TEST(FindingBall, UnknownSideIsASeededRandomSideKeptForTheSearch) {
    int left = 0, right = 0;
    for (int seed = 1; seed <= 40; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        Rig a(cfg), b(cfg);
        const int first = a.step(nothing()).rot_deg_s;
        EXPECT_NE(first, 0);
        for (int k = 0; k < 20; ++k) EXPECT_EQ(a.step(nothing()).rot_deg_s, first) << "changed side mid-search";
        EXPECT_EQ(b.step(nothing()).rot_deg_s, first) << "same seed, other side";
        (first > 0 ? left : right)++;
    }
    EXPECT_GT(left, 5);
    EXPECT_GT(right, 5);
}

TEST(FindingBall, DrivesAStraightLegAfterACircleWithoutTheBall) {
    BehaviorConfig cfg = scripted();
    Rig r(cfg);
    const std::int64_t circle_us =
        static_cast<std::int64_t>(360.0f / cfg.finding_ball.ball_search_rot_deg_s * 1e6f) + cfg.finding_ball.search_wander_margin_us;
    int turning = 0, straight = 0, turning_after = 0;
    for (std::int64_t t = 0; t < circle_us + cfg.finding_ball.search_wander_us + 2000000; t += kPeriodUs) {
        const MotionCommand m = r.step(nothing());
        ASSERT_EQ(m.active, Behaviour::finding_ball);
        if (m.trans_mm_s == 0) {
            EXPECT_EQ(std::abs(m.rot_deg_s), static_cast<int>(cfg.finding_ball.ball_search_rot_deg_s));
            (straight ? turning_after : turning)++;
        } else {
            EXPECT_EQ(m.trans_mm_s, static_cast<int>(cfg.finding_ball.search_wander_mm_s));
            EXPECT_EQ(m.rot_deg_s, 0);
            EXPECT_EQ(turning_after, 0) << "a second straight leg before another circle";
            ++straight;
        }
    }
    EXPECT_NEAR(turning * kPeriodUs, circle_us, kPeriodUs);
    EXPECT_NEAR(straight * kPeriodUs, cfg.finding_ball.search_wander_us, kPeriodUs);
    EXPECT_GT(turning_after, 0);
    // A ball seen restarts the count: it was just in view, turning finds it again.
    Rig seen(cfg);
    for (std::int64_t t = 0; t < circle_us - kPeriodUs; t += kPeriodUs) seen.step(nothing());
    seen.step(ball_at(60, 200));  // far to the side: approaching turns toward it
    for (int i = 0; i < 10; ++i) EXPECT_EQ(seen.step(nothing()).trans_mm_s, 0);
}

TEST(FindingBall, AnUnknownSideIsDrawnAwayFromTheWallLinesSide) {
    // clear_line() is no collision, so the search runs; the line leans 20 deg left or right.
    for (int seed = 1; seed <= 20; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        Rig l(cfg), r(cfg), c(cfg);
        EXPECT_LT(l.step(with_line(nothing(), clear_line(), 20)).rot_deg_s, 0) << "line left: turn right";
        EXPECT_GT(r.step(with_line(nothing(), clear_line(), -20)).rot_deg_s, 0) << "line right: turn left";
        // A centred line says nothing: the seeded random side, as with nothing in view.
        Rig plain(cfg);
        EXPECT_EQ(c.step(with_line(nothing(), clear_line(), 0)).rot_deg_s, plain.step(nothing()).rot_deg_s);
    }
    // Off: the line is ignored, so both leanings give the seeded side.
    for (int seed = 1; seed <= 20; ++seed) {
        BehaviorConfig cfg = scripted();
        cfg.seed = seed;
        cfg.finding_ball.search_away_from_wall = false;
        Rig l(cfg), plain(cfg);
        EXPECT_EQ(l.step(with_line(nothing(), clear_line(), 20)).rot_deg_s, plain.step(nothing()).rot_deg_s);
    }
}

TEST(FindingBallModule, ConditionAlwaysHoldsAndItsInputIsTheBallsSide) {
    EXPECT_TRUE(finding_ball_active());
    Memory m;
    m.update(ball_at(25, 120), 0, MemoryConfig{});
    const FindingBallConfig cfg;
    const SearchInput in = finding_ball_input(m, cfg);
    EXPECT_EQ(in.side, Side::left);
    EXPECT_FALSE(in.goal);
    EXPECT_EQ(in.target, &m.ball);
    EXPECT_EQ(in.rot_deg_s, cfg.ball_search_rot_deg_s);
}

TEST(FindingBallModule, SearchTurnsToTheInputSideElseDrawsOneAndKeepsIt) {
    FindingBallConfig cfg;
    cfg.search_wander_us = 0;
    Memory m;
    SearchModule s;
    s.reset();
    SideRng rng(3);
    SearchInput in;
    in.side = Side::right;
    in.rot_deg_s = 40;
    in.target = &m.ball;
    MotionCommand out;
    s.command(in, m, cfg, 8.0f, rng, 0, out);
    EXPECT_EQ(out.trans_mm_s, 0);
    EXPECT_EQ(out.rot_deg_s, -40);
    in.side = Side::unknown;  // nothing seen: a drawn side, the same for the whole search
    s.command(in, m, cfg, 8.0f, rng, 1000, out);
    const int first = out.rot_deg_s;
    EXPECT_EQ(std::abs(first), 40);
    for (int k = 0; k < 20; ++k) {
        s.command(in, m, cfg, 8.0f, rng, 2000 + k, out);
        EXPECT_EQ(out.rot_deg_s, first);
    }
    s.force(first > 0 ? Side::right : Side::left);  // the guard turned it: that side from now
    s.command(in, m, cfg, 8.0f, rng, 3000, out);
    EXPECT_EQ(out.rot_deg_s, -first);
    EXPECT_TRUE(s.forced());
    s.after_arbitration(Behaviour::approaching_ball, 0);  // another winner ends the search
    EXPECT_FALSE(s.forced());
}

TEST(FindingBallModule, SearchDrivesAStraightLegAfterAFullCircle) {
    const FindingBallConfig cfg;  // 1.5 s leg after 360/50 s + 1 s of turning
    Memory m;
    SearchModule s;
    s.reset();
    s.note_cycle(0);
    SideRng rng(1);
    SearchInput in;
    in.side = Side::left;
    in.rot_deg_s = 50;
    in.target = &m.ball;
    MotionCommand out;
    s.command(in, m, cfg, 8.0f, rng, 8100000, out);
    EXPECT_EQ(out.rot_deg_s, 50);
    s.command(in, m, cfg, 8.0f, rng, 8300000, out);
    EXPECT_EQ(out.rot_deg_s, 0);
    EXPECT_EQ(out.trans_mm_s, static_cast<int>(cfg.search_wander_mm_s));
}
