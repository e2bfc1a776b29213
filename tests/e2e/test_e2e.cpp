// End to end in the simulated field: the whole firmware (config/soccer.ini, the vision pipeline,
// the behaviours with the simulator's avoid tree, the simulated camera and base) plays one
// experiment trial through fw::run_trial, the harness of `make run`. Run from the repository root.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "firmware/trial.hpp"
#include "hal/sim/cells.hpp"

namespace {

fw::Config soccer_config() {
    fw::Config cfg;
    std::string err;
    EXPECT_TRUE(fw::load_config("config/soccer.ini", cfg, err)) << err;
    return cfg;
}

std::unique_ptr<fw::TrialResult> play(const fw::Config& cfg, int ball_cell, int robot_cell, int orientation,
                                      std::uint64_t seed, std::int64_t timeout_us = 120000000) {
    fw::TrialSpec spec;
    spec.index = 1;
    spec.triplet.ball_cell = ball_cell;
    spec.triplet.robot_cell = robot_cell;
    spec.triplet.orientation = orientation;
    spec.seed = seed;
    spec.timeout_us = timeout_us;
    auto r = std::make_unique<fw::TrialResult>();
    fw::run_trial(cfg, spec, *r);
    return r;
}

// Thesis trial 14 (11,9,1): ball mid-field ahead, robot facing the goal.
TEST(E2E, ScoresFromAnEasyConfiguration) {
    const fw::Config cfg = soccer_config();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        auto r = play(cfg, 11, 9, 1, seed);
        EXPECT_EQ(r->outcome, fw::Outcome::goal) << "seed " << seed << ": " << fw::outcome_name(r->outcome) << " "
                                                  << r->error;
        EXPECT_TRUE(r->ball_ever_held) << "seed " << seed;
        EXPECT_LT(r->duration_s, 20.0) << "seed " << seed;
        EXPECT_EQ(r->safe_states, 0u) << "seed " << seed;
    }
}

// Ball cells 1 and 4 are the corners at the goal end (15 cm from both walls). The corner must be
// regained (ball in the fork) before the goal. The robot starts in each of the nine robot cells
// facing the goal, two seeds: 36 plays, at least 31 must regain the ball and score within 60 s
// (measured: 34 with models/avoid-sim.j48, the slow turn until a corner is known and the held
// turn's in-line shot; 30 without that shot, 29 before both). The regain rate over --random
// 1000 x 3 seeds is ~96% (docs/experiments.md) but not the same from every cell (robot cell 2, next to the
// corner, ~75%), so a handful of fixed plays would test a seed, not the behaviour. Every play
// must be a corner trial without a fault.
TEST(E2E, RegainsABallFromACornerAndScores) {
    const fw::Config cfg = soccer_config();
    int plays = 0, scored = 0;
    std::string lost;
    for (int ball_cell : {1, 4}) {
        ASSERT_TRUE(fw::is_corner_cell(ball_cell));
        for (int robot_cell = 1; robot_cell <= 9; ++robot_cell) {
            for (std::uint64_t seed = 1; seed <= 2; ++seed) {
                auto r = play(cfg, ball_cell, robot_cell, 1, seed);
                const std::string what = "(" + std::to_string(ball_cell) + "," + std::to_string(robot_cell) + ",1) seed " +
                                         std::to_string(seed);
                EXPECT_TRUE(r->corner) << what;
                EXPECT_EQ(r->safe_states, 0u) << what;
                ++plays;
                if (r->regained && r->outcome == fw::Outcome::goal && r->duration_s < 60.0)
                    ++scored;
                else
                    lost += what + ": " + fw::outcome_name(r->outcome) + (r->regained ? "" : ", not regained") + "; ";
            }
        }
    }
    std::printf("corner plays: %d of %d regained and scored; lost: %s\n", scored, plays, lost.c_str());
    EXPECT_GE(scored, 31) << "regained and scored " << scored << " of " << plays << "; lost: " << lost;
}

// The harness's stop rule: a robot that cannot move at all is stuck once it has stayed put for
// 10 s (every command clamped to zero here).
TEST(E2E, APinnedRobotIsStuckAfterTenSeconds) {
    fw::Config cfg = soccer_config();
    cfg.behaviors.params.max_trans_mm_s = 0;
    cfg.behaviors.params.max_rot_deg_s = 0;
    auto r = play(cfg, 11, 9, 1, 1);
    EXPECT_EQ(r->outcome, fw::Outcome::stuck);
    EXPECT_GE(r->duration_s, 10.0);
    EXPECT_LT(r->duration_s, 10.5);
}

// Thesis trial 5 (18,7,3) starts next to a side wall (5 cm now, the placement clearance; it was
// 1 cm): a robot that backs off along the wall may be reported blocked by the World (its own 3 s
// "stuck"). The harness must not stop a robot that moves on.
TEST(E2E, ARobotThatFreesItselfIsNotStuck) {
    const fw::Config cfg = soccer_config();
    auto r = play(cfg, 18, 7, 3, 1000003ull * 1 + 5, 12000000);
    EXPECT_NE(r->outcome, fw::Outcome::stuck) << "after " << r->duration_s << " s";
    EXPECT_GT(std::hypot(r->path[r->path_n - 1].robot_x_cm - r->start_robot_x_cm,
                         r->path[r->path_n - 1].robot_y_cm - r->start_robot_y_cm),
              10.0);
}

}  // namespace
