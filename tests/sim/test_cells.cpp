// Experiment geometry: numbering, headings and the initial poses of the thesis trials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

namespace {

// Walls within `clear` of the robot, from its outline computed here from RobotConfig (body
// rectangle and the fork's bounding box: prong tips with their flare and thickness), not from
// the placement code. Headings are axis-aligned, so the outline's world bounding box is exact
// for the body and conservative for the fork. Empty when every wall is at least `clear` away.
std::string walls_within(const WorldConfig& w, const Pose2& p, double clear) {
    const RobotConfig& r = w.robot;
    const double front = r.body_offset_cm + r.body_length_cm / 2;
    const double back = r.body_offset_cm - r.body_length_cm / 2;
    const double face = front + r.fork_pad_cm;
    const double tip_x = face + r.fork_length_cm + r.fork_thickness_cm / 2;
    const double tip_y = r.fork_slot_cm / 2 + r.fork_thickness_cm + r.fork_flare_cm;
    const double hw = r.body_width_cm / 2;
    // Two boxes in the robot frame: body, fork (from the bumper to the tips).
    const double boxes[2][4] = {{back, -hw, front, hw}, {front, -tip_y, tip_x, tip_y}};
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    const double X = w.field.length_cm / 2, Y = w.field.width_cm / 2, G = w.field.goal_width_cm / 2;
    std::string out;
    for (const auto& b : boxes) {
        double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
        for (double bx : {b[0], b[2]})
            for (double by : {b[1], b[3]}) {
                const double x = p.x_cm + c * bx - s * by, y = p.y_cm + s * bx + c * by;
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
            }
        const double e = 1e-6;
        if (y1 > Y - clear + e) out += " +y side wall";
        if (y0 < -Y + clear - e) out += " -y side wall";
        if (x0 < -X + clear - e) out += " back end wall";
        // The goal end: a box reaching past the end wall must lie inside the mouth, clear of
        // both posts, and short of the goal box's back.
        if (x1 > X - clear + e &&
            (y1 > G - clear + e || y0 < -G + clear - e || x1 > X + w.field.goal_depth_cm - clear + e))
            out += " goal end wall or post";
    }
    return out;
}

}  // namespace

TEST(Cells, ThesisStartPosesKeepTheRobotClearOfEveryWall) {
    WorldConfig w;
    for (int i = 0; i < kThesisTrialCount; ++i) {
        InitialPoses p;
        char err[128];
        ASSERT_TRUE(initial_poses(kThesisTrials[i], w, p, err, sizeof err)) << err;
        EXPECT_EQ(walls_within(w, p.robot, kPlacementWallClearanceCm), "") << "trial " << i + 1;
        EXPECT_TRUE(robot_wall_clearance_ok(w, p.robot, kPlacementWallClearanceCm)) << i + 1;
    }
    // Trial 5 (18,7,3) used to start flush with the +y side wall (body edge at y = 60).
    InitialPoses p5;
    char err[128];
    ASSERT_TRUE(initial_poses(kThesisTrials[4], w, p5, err, sizeof err));
    EXPECT_LE(p5.robot.y_cm + w.robot.body_width_cm / 2, w.field.width_cm / 2 - kPlacementWallClearanceCm + 1e-9);
}

TEST(Cells, EveryTripletKeepsTheClearanceTheBallInItsCellAndTheRobotNearItsCell) {
    WorldConfig w;
    // Whether any pose inside the robot cell (1 cm grid) keeps the clearance, per cell and heading.
    bool cell_has_room[10][5] = {};
    for (int r = 1; r <= 9; ++r)
        for (int o = 1; o <= 4; ++o) {
            CellRect rc;
            double th;
            robot_cell_rect(w.field, r, rc);
            orientation_heading(o, th);
            for (double x = rc.x0_cm; x <= rc.x1_cm && !cell_has_room[r][o]; x += 1)
                for (double y = rc.y0_cm; y <= rc.y1_cm && !cell_has_room[r][o]; y += 1)
                    cell_has_room[r][o] = robot_wall_clearance_ok(w, Pose2{x, y, th}, kPlacementWallClearanceCm);
        }
    int robot_outside_cell = 0;
    for (int b = 1; b <= 24; ++b)
        for (int r = 1; r <= 9; ++r)
            for (int o = 1; o <= 4; ++o) {
                InitialPoses p;
                char err[128];
                ASSERT_TRUE(initial_poses(Triplet{b, r, o}, w, p, err, sizeof err)) << err;
                const std::string tag = std::to_string(b) + "," + std::to_string(r) + "," + std::to_string(o);
                EXPECT_EQ(walls_within(w, p.robot, kPlacementWallClearanceCm), "") << tag;
                EXPECT_TRUE(World::ball_fits(w, p.ball_x_cm, p.ball_y_cm)) << tag;
                EXPECT_GE(World::ball_clearance(w, p.robot, p.ball_x_cm, p.ball_y_cm), 5.0 - 1e-9) << tag;
                CellRect bc, rc;
                ball_cell_rect(w.field, b, bc);
                robot_cell_rect(w.field, r, rc);
                EXPECT_TRUE(p.ball_x_cm >= bc.x0_cm - 1e-9 && p.ball_x_cm <= bc.x1_cm + 1e-9 &&
                            p.ball_y_cm >= bc.y0_cm - 1e-9 && p.ball_y_cm <= bc.y1_cm + 1e-9)
                    << tag;
                EXPECT_LT(p.robot_shift_cm, 40) << tag;
                // The robot keeps its cell when it has room there at that heading, unless the
                // ball's cell overlaps it (then the robot may make room for the ball).
                const bool overlap = bc.x0_cm < rc.x1_cm && rc.x0_cm < bc.x1_cm && bc.y0_cm < rc.y1_cm &&
                                     rc.y0_cm < bc.y1_cm;
                if (!overlap && cell_has_room[r][o] && !(p.robot.x_cm >= rc.x0_cm && p.robot.x_cm <= rc.x1_cm &&
                                  p.robot.y_cm >= rc.y0_cm && p.robot.y_cm <= rc.y1_cm)) {
                    ++robot_outside_cell;
                    ADD_FAILURE() << tag << " robot at " << p.robot.x_cm << "," << p.robot.y_cm;
                }
            }
    EXPECT_EQ(robot_outside_cell, 0);
}

TEST(Cells, ClearanceCheckRejectsARobotTouchingASideWall) {
    WorldConfig w;
    // Heading 0 at y = 41: the 38 cm body's edge is at 60, the +y wall.
    EXPECT_TRUE(World::robot_fits(w, Pose2{0, 41, 0}));
    EXPECT_FALSE(robot_wall_clearance_ok(w, Pose2{0, 41, 0}, 5));
    EXPECT_FALSE(robot_wall_clearance_ok(w, Pose2{0, 37, 0}, 5));
    EXPECT_TRUE(robot_wall_clearance_ok(w, Pose2{0, 36, 0}, 5));
    EXPECT_FALSE(walls_within(w, Pose2{0, 41, 0}, 5).empty());
    EXPECT_EQ(walls_within(w, Pose2{0, 36, 0}, 5), "");
}
