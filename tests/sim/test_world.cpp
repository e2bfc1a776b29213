// Physics of the simulated field: friction, bounces, goal, limits, walls, fork, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hal/sim/world.hpp"

using hal::Micros;
using hal::sim::Pose2;
using hal::sim::World;
using hal::sim::WorldConfig;

namespace {

WorldConfig quiet() {
    WorldConfig c;
    c.robot.slip_sigma = 0;
    c.robot.odom_error = 0;
    c.robot.command_latency_us = 0;
    return c;
}

// Robot parked in a corner away from the ball tests.
void park(World& w) { ASSERT_TRUE(w.place_robot(Pose2{-60, 35, 0})); }

double ball_speed(const World& w) { return std::hypot(w.truth().ball_vx_cm_s, w.truth().ball_vy_cm_s); }

}  // namespace

TEST(SimWorld, RollingFrictionStopsBallAtTheExpectedDistance) {
    World w(quiet());
    park(w);
    ASSERT_TRUE(w.place_ball(-40, -30, 60, 0));
    w.advance_to(10'000'000);
    const double a = w.config().ball.rolling_decel_cm_s2;
    EXPECT_EQ(ball_speed(w), 0.0);
    EXPECT_NEAR(w.truth().ball_x_cm - (-40), 60.0 * 60.0 / (2 * a), 1.0);
    const double x = w.truth().ball_x_cm;
    w.advance_to(12'000'000);
    EXPECT_EQ(w.truth().ball_x_cm, x);  // stays put once stopped
}

TEST(SimWorld, BallBouncesOffSideWallWithRestitution) {
    WorldConfig c = quiet();
    c.ball.rolling_decel_cm_s2 = 0;
    World w(c);
    park(w);
    ASSERT_TRUE(w.place_ball(0, -30, 0, -100));
    w.advance_to(500'000);  // 20.5 cm to the wall at 100 cm/s: bounced by now
    EXPECT_GT(w.truth().ball_vy_cm_s, 0);
    EXPECT_NEAR(w.truth().ball_vy_cm_s, 100 * c.ball.wall_restitution, 1e-6);
    EXPECT_GE(w.truth().ball_y_cm, -60 + c.ball.radius_cm - 1e-9);
}

TEST(SimWorld, BallIntoTheMouthIsAGoalBesideItIsNot) {
    World w(quiet());
    park(w);
    ASSERT_TRUE(w.place_ball(40, 0, 80, 0));
    w.advance_to(3'000'000);
    EXPECT_TRUE(w.truth().ball_in_goal);
    EXPECT_EQ(w.truth().goals, 1u);
    EXPECT_GT(w.truth().first_goal_us, 0);
    EXPECT_LT(w.truth().first_goal_us, 1'500'000);
    EXPECT_GT(w.truth().ball_x_cm, 90 + w.config().ball.radius_cm);

    ASSERT_TRUE(w.place_ball(40, 45, 80, 0));  // aimed at the end wall beside the goal
    w.advance_to(6'000'000);
    EXPECT_FALSE(w.truth().ball_in_goal);
    EXPECT_EQ(w.truth().goals, 0u);
    EXPECT_LT(w.truth().ball_x_cm, 90.0);
    EXPECT_TRUE(w.truth().ball_in_play);
}

TEST(SimWorld, TranslationFollowsAccelerationAndDecelerationLimits) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(-60, 45));
    w.command(75, 0, 0);
    w.advance_to(1'000'000);
    EXPECT_NEAR(w.truth().trans_cm_s, 30.0, 0.05);           // 0.3 m/s^2
    EXPECT_NEAR(w.truth().robot.x_cm, -60 + 0.5 * 30.0, 0.2);  // x = a t^2 / 2
    w.command(0, 0, w.now_us());
    w.advance_to(1'250'000);
    EXPECT_NEAR(w.truth().trans_cm_s, 30.0 - 60 * 0.25, 0.05);  // 0.6 m/s^2 braking
    w.command(500, 0, w.now_us());
    w.advance_to(5'000'000);
    EXPECT_NEAR(w.truth().trans_cm_s, 0.0, 1e-9);  // drove into the wall... or capped
}

TEST(SimWorld, SpeedAndTurnRateAreCapped) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{0, 0, 0}));
    ASSERT_TRUE(w.place_ball(-70, 45));
    w.command(0, 10.0, 0);
    w.advance_to(1'500'000);  // before the 2 s watchdog
    EXPECT_NEAR(w.truth().rot_rad_s, 1.74, 1e-9);
}

TEST(SimWorld, DrivingIntoAWallBlocksStallsAndBecomesStuck) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{0, 10, M_PI / 2}));
    ASSERT_TRUE(w.place_ball(-70, -45));
    w.command(30, 0, 0);
    w.advance_to(1'900'000);
    w.command(30, 0, w.now_us());
    EXPECT_TRUE(w.truth().blocked);
    EXPECT_FALSE(w.truth().stuck);
    // Front of the fork against the wall at y = 60.
    const double reach = w.config().robot.body_offset_cm + w.config().robot.body_length_cm / 2 +
                         w.config().robot.fork_pad_cm + w.config().robot.fork_length_cm;
    EXPECT_GT(w.truth().robot.y_cm + reach, 55.0);
    EXPECT_LE(w.truth().robot.y_cm + reach, 60.0);
    const auto& s = w.sample_at(w.now_us());
    EXPECT_TRUE(s.left_stall && s.right_stall);
    for (int k = 0; k < 4; ++k) {  // keep pushing (the watchdog would stop it)
        w.command(30, 0, w.now_us());
        w.advance_to(w.now_us() + 1'000'000);
    }
    EXPECT_TRUE(w.truth().stuck);
    EXPECT_GE(w.truth().blocked_for_us, w.config().robot.stuck_after_us);
    w.command(-20, 0, w.now_us());  // backing off frees it
    w.advance_to(7'000'000);
    EXPECT_FALSE(w.truth().blocked);
    EXPECT_FALSE(w.truth().stuck);
}

TEST(SimWorld, ForkCapturesCarriesThroughATurnAndReleasesOnAShot) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{-60, 30, -M_PI / 2}));
    const double pocket = World::pocket_x_cm(w.config());
    ASSERT_TRUE(w.place_ball(-60 + 0.5, 30 - (pocket + 15)));  // 0.5 cm to the robot's left
    w.command(20, 0, 0);
    w.advance_to(1'500'000);
    ASSERT_TRUE(w.truth().ball_held);
    // Stop gently, then turn 90 degrees left at 45 deg/s with the ball.
    w.command(0, M_PI / 4, w.now_us());
    w.advance_to(w.now_us() + 2'300'000);
    w.command(0, 0, w.now_us());
    w.advance_to(w.now_us() + 1'000'000);
    EXPECT_TRUE(w.truth().ball_held);
    const Pose2 p = w.truth().robot;
    EXPECT_NEAR(p.theta_rad, 0.0, 0.15);
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    EXPECT_NEAR(w.truth().ball_x_cm, p.x_cm + pocket * c - 0.5 * s, 1e-6);
    EXPECT_NEAR(w.truth().ball_y_cm, p.y_cm + pocket * s + 0.5 * c, 1e-6);
    // Shot along +x: speed up, then stop; the ball leaves at the robot's speed.
    w.command(60, 0, w.now_us());
    for (int k = 0; k < 5000 && w.truth().trans_cm_s < 40; ++k) w.advance_to(w.now_us() + 1000);
    const double v_shot = w.truth().trans_cm_s;
    EXPECT_GE(v_shot, 40.0);
    EXPECT_TRUE(w.truth().ball_held);
    w.command(0, 0, w.now_us());
    w.advance_to(w.now_us() + 2000);
    EXPECT_FALSE(w.truth().ball_held);
    EXPECT_NEAR(std::hypot(w.truth().ball_vx_cm_s, w.truth().ball_vy_cm_s), v_shot, 1.0);
    w.advance_to(w.now_us() + 1'000'000);
    EXPECT_FALSE(w.truth().ball_held);
    EXPECT_GT(w.truth().ball_x_cm - w.truth().robot.x_cm, pocket + 5);
}

TEST(SimWorld, FastTurnFlingsTheBallOut) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{-40, 0, 0}));
    const double pocket = World::pocket_x_cm(w.config());
    ASSERT_TRUE(w.place_ball(-40 + pocket + 10, 0));
    w.command(15, 0, 0);
    w.advance_to(2'500'000);
    ASSERT_TRUE(w.truth().ball_held);
    w.command(0, 1.74, w.now_us());  // 100 deg/s: more pull than the pocket lip holds
    w.advance_to(w.now_us() + 2'000'000);
    EXPECT_FALSE(w.truth().ball_held);
}

TEST(SimWorld, SetpointsActAfterTheLatencyAndTheWatchdogStopsTheRobot) {
    WorldConfig c = quiet();
    c.robot.command_latency_us = 20000;
    World w(c);
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(-60, 45));
    w.command(20, 0, w.now_us() + c.robot.command_latency_us);
    w.advance_to(19'000);
    EXPECT_EQ(w.truth().trans_cm_s, 0.0);
    w.advance_to(25'000);
    EXPECT_GT(w.truth().trans_cm_s, 0.0);
    w.advance_to(2'000'000);
    EXPECT_NEAR(w.truth().trans_cm_s, 20.0, 1e-9);
    w.advance_to(2'600'000);  // no command since t = 20 ms: watchdog at 2.02 s, then braking
    EXPECT_EQ(w.truth().trans_cm_s, 0.0);
}

TEST(SimWorld, OdometryDriftsWithSlipAndNoiseButStaysClose) {
    World w(WorldConfig{});
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(-60, 45));
    for (int k = 0; k < 4; ++k) {
        w.command(30, 0, w.now_us());
        w.advance_to(w.now_us() + 1'000'000);
    }
    const auto& s = w.sample_at(w.now_us());
    const double true_d = w.truth().robot.x_cm + 60;
    EXPECT_GT(true_d, 80);
    EXPECT_NE(s.odom.x_cm, true_d);
    EXPECT_NEAR(s.odom.x_cm, true_d, 0.1 * true_d);
}

TEST(SimWorld, SameSeedSameTrajectoryBitForBit) {
    auto run = [](std::uint64_t seed, double* out) {
        WorldConfig c;
        c.seed = seed;
        World w(c);
        w.place_robot(Pose2{-50, 10, 0.3});
        w.place_ball(20, -20, -40, 25);
        for (int k = 0; k < 60; ++k) {
            w.command(40 * std::sin(k * 0.3), 0.8 * std::cos(k * 0.2), w.now_us() + 20000);
            w.advance_to((k + 1) * 58'823);
        }
        const auto& s = w.sample_at(w.now_us());
        const double v[8] = {w.truth().robot.x_cm, w.truth().robot.y_cm, w.truth().robot.theta_rad,
                             w.truth().ball_x_cm, w.truth().ball_y_cm, s.odom.x_cm, s.odom.y_cm,
                             s.odom.theta_rad};
        std::memcpy(out, v, sizeof v);
    };
    double a[8], b[8], c[8];
    run(7, a);
    run(7, b);
    run(8, c);
    EXPECT_EQ(std::memcmp(a, b, sizeof a), 0);
    EXPECT_NE(std::memcmp(a, c, sizeof a), 0);
}

TEST(SimWorld, BallPinnedAgainstAWallBlocksTheRobot) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{-20, 0, M_PI / 2}));
    ASSERT_TRUE(w.place_ball(-26, 60 - 9.5 - 0.1));  // against the wall, off the fork's axis
    for (int k = 0; k < 5; ++k) {
        w.command(20, 0, w.now_us());
        w.advance_to(w.now_us() + 1'000'000);
    }
    EXPECT_TRUE(w.truth().blocked);
    EXPECT_TRUE(w.truth().ball_in_play);
    EXPECT_LE(w.truth().ball_y_cm, 60 - 9.5 + 0.31);
}

TEST(SimWorld, PlacementRejectsPosesThroughWalls) {
    World w(quiet());
    EXPECT_FALSE(w.place_robot(Pose2{80, 0, 0}));
    EXPECT_FALSE(w.place_ball(0, 55));
    EXPECT_TRUE(w.place_ball(0, 50));
}

namespace {

// Ground-truth forward: approach the ball, take it in the fork, turn to the goal, shoot.
// Returns the time of the first goal, or -1; shot_from_cm: the ball's distance to the goal line
// when it left the fork last.
Micros scripted_forward(World& w, Micros limit_us, double& shot_from_cm) {
    shot_from_cm = -1;
    const double pocket = World::pocket_x_cm(w.config());
    int phase = 0;  // 0 approach, 1 turn, 2 run, 3 coast
    Micros t = w.now_us();
    while (t < limit_us && w.truth().goals == 0) {
        const auto& s = w.truth();
        const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
        auto bearing = [&](double x, double y) {
            const double dx = x - s.robot.x_cm, dy = y - s.robot.y_cm;
            return std::atan2(-sn * dx + c * dy, c * dx + sn * dy);
        };
        double v = 0, rot = 0;
        if (phase == 0) {
            const double b = bearing(s.ball_x_cm, s.ball_y_cm);
            rot = std::clamp(2.0 * b, -0.8, 0.8);
            v = std::fabs(b) < 0.25 ? 18 : 0;
            if (s.ball_held) phase = 1;
        } else if (phase == 1) {
            const double b = bearing(100, 0);
            rot = std::clamp(1.5 * b, -0.9, 0.9);
            if (!s.ball_held) phase = 0;
            if (std::fabs(b) < 0.04) phase = 2;
        } else if (phase == 2) {
            v = 75;
            if (!s.ball_held) phase = 0;
            if (s.trans_cm_s > 45 || 90 - (s.robot.x_cm + pocket * c) < 45) phase = 3;
        } else {
            v = 0;
            if (std::hypot(s.ball_vx_cm_s, s.ball_vy_cm_s) < 1 && s.trans_cm_s == 0) phase = 0;
        }
        const bool held = w.truth().ball_held;
        w.command(v, rot, t);
        t += 58'824;
        w.advance_to(t);
        if (held && !w.truth().ball_held) shot_from_cm = 90 - w.truth().ball_x_cm;
    }
    return w.truth().first_goal_us;
}

}  // namespace

TEST(SimWorld, ScriptedForwardTakesTheBallTurnsAndScores) {
    const double layouts[2][5] = {{-40, 20, 0, 20, -30}, {-60, -30, M_PI / 2, 10, 35}};
    for (const auto& l : layouts) {
        World w(WorldConfig{});
        ASSERT_TRUE(w.place_robot(Pose2{l[0], l[1], l[2]}));
        ASSERT_TRUE(w.place_ball(l[3], l[4]));
        double shot_from_cm;
        const Micros goal = scripted_forward(w, 60'000'000, shot_from_cm);
        EXPECT_GT(goal, 0) << l[0] << "," << l[1];
        EXPECT_GT(shot_from_cm, 20.0) << "the ball was shot, not pushed in";
        EXPECT_FALSE(w.truth().stuck);
    }
}

TEST(SimWorld, BallPushedObliquelyAlongAWallSlidesInsteadOfBlocking) {
    World w(quiet());
    ASSERT_TRUE(w.place_robot(Pose2{-60, 35, 0}));  // body's left edge at y = 54, wall at 60
    ASSERT_TRUE(w.place_ball(-20, 60 - 9.5 - 0.1));  // against the wall, in the way of the corner
    for (int k = 0; k < 4; ++k) {
        w.command(20, 0, w.now_us());
        w.advance_to(w.now_us() + 1'000'000);
    }
    EXPECT_GT(w.truth().ball_x_cm, 0.0);  // shoved along the wall
    EXPECT_NEAR(w.truth().ball_y_cm, 60 - 9.5, 0.5);
    EXPECT_FALSE(w.truth().blocked);
    EXPECT_GT(w.truth().robot.x_cm, -30.0);
}
