// Experiment geometry: numbering, headings and the initial poses of the thesis trials.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/sim/cells.hpp"

using namespace hal::sim;

TEST(Cells, NumberingPutsRowOneAtTheGoalAndColumnOneOnTheLeft) {
    FieldConfig f;
    CellRect c;
    ASSERT_TRUE(ball_cell_rect(f, 1, c));
    EXPECT_EQ(c.x1_cm, 90);
    EXPECT_EQ(c.y1_cm, 60);
    ASSERT_TRUE(ball_cell_rect(f, 24, c));
    EXPECT_EQ(c.x0_cm, -90);
    EXPECT_EQ(c.y0_cm, -60);
    ASSERT_TRUE(robot_cell_rect(f, 5, c));
    EXPECT_EQ(c.x0_cm, -30);
    EXPECT_EQ(c.x1_cm, 30);
    EXPECT_EQ(c.y0_cm, -20);
    EXPECT_EQ(c.y1_cm, 20);
    EXPECT_FALSE(ball_cell_rect(f, 25, c));
    EXPECT_FALSE(robot_cell_rect(f, 0, c));
}

TEST(Cells, ExactlyTheFiveThesisCornerTrialsHaveTheBallInACorner) {
    FieldConfig f;
    int corner_trials[kThesisTrialCount];
    int n = 0;
    for (int i = 0; i < kThesisTrialCount; ++i) {
        CellRect c;
        ASSERT_TRUE(ball_cell_rect(f, kThesisTrials[i].ball_cell, c));
        const bool corner = (std::fabs(c.x0_cm) == 90 || std::fabs(c.x1_cm) == 90) &&
                            (std::fabs(c.y0_cm) == 60 || std::fabs(c.y1_cm) == 60);
        if (corner) corner_trials[n++] = i + 1;
    }
    ASSERT_EQ(n, 5);
    const int expect[5] = {1, 2, 3, 7, 12};  // Figure 4.5 (a), (b), (c), (g), (l)
    for (int i = 0; i < 5; ++i) EXPECT_EQ(corner_trials[i], expect[i]);
}

TEST(Cells, OrientationPutsTheGoalWhereItSays) {
    const double goal_x = 90, goal_y = 0, rx = -30, ry = 20;
    const double want_deg[5] = {0, 0, 90, 180, -90};  // bearing of the goal, + = left
    for (int o = 1; o <= 4; ++o) {
        double th;
        ASSERT_TRUE(orientation_heading(o, th));
        double b = std::atan2(goal_y - ry, goal_x - rx) - th;
        b = std::remainder(b, 2 * M_PI) * 180 / M_PI;
        // axis-aligned, so the goal centre is within 10 degrees of the named side here
        EXPECT_NEAR(std::fabs(std::remainder(b - want_deg[o], 360)), 0, 10) << o;
    }
    double th;
    EXPECT_FALSE(orientation_heading(5, th));
}

TEST(Cells, EveryThesisTrialGetsAFeasibleLayoutNearItsCells) {
    WorldConfig w;
    for (int i = 0; i < kThesisTrialCount; ++i) {
        InitialPoses p;
        char err[128];
        ASSERT_TRUE(initial_poses(kThesisTrials[i], w, p, err, sizeof err)) << err;
        EXPECT_TRUE(World::robot_fits(w, p.robot)) << i + 1;
        EXPECT_TRUE(World::ball_fits(w, p.ball_x_cm, p.ball_y_cm)) << i + 1;
        EXPECT_GE(World::ball_clearance(w, p.robot, p.ball_x_cm, p.ball_y_cm), 5.0 - 1e-9) << i + 1;
        double th;
        orientation_heading(kThesisTrials[i].orientation, th);
        EXPECT_EQ(p.robot.theta_rad, th);
        CellRect bc;
        ball_cell_rect(w.field, kThesisTrials[i].ball_cell, bc);
        // Balls stay in their cells (corner cells: as near the corner as the ball's size allows).
        EXPECT_GE(p.ball_x_cm, bc.x0_cm - 1e-9) << i + 1;
        EXPECT_LE(p.ball_x_cm, bc.x1_cm + 1e-9) << i + 1;
        EXPECT_GE(p.ball_y_cm, bc.y0_cm - 1e-9) << i + 1;
        EXPECT_LE(p.ball_y_cm, bc.y1_cm + 1e-9) << i + 1;
        EXPECT_LT(p.robot_shift_cm, 40) << i + 1;
        World world(w);
        EXPECT_TRUE(world.place_robot(p.robot));
        EXPECT_TRUE(world.place_ball(p.ball_x_cm, p.ball_y_cm));
    }
}

TEST(Cells, CentresAreUsedWhenTheyFit) {
    WorldConfig w;
    InitialPoses p;
    char err[128];
    ASSERT_TRUE(initial_poses(Triplet{2, 5, 1}, w, p, err, sizeof err));  // ball ahead, near the goal
    EXPECT_EQ(p.robot.x_cm, 0);
    EXPECT_EQ(p.robot.y_cm, 0);
    EXPECT_EQ(p.ball_x_cm, 75);
    EXPECT_EQ(p.ball_y_cm, 15);
    EXPECT_FALSE(initial_poses(Triplet{10, 5, 7}, w, p, err, sizeof err));
    EXPECT_NE(std::string(err).find("orientation 7"), std::string::npos);
}
