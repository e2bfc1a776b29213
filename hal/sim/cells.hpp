// The thesis's experiment geometry (section 4.3): ball cells 1-24, robot cells 1-9 and
// orientations 1-4, mapped to initial poses on the simulated field. Drawn in docs/cells.png.
#pragma once
#include <cstddef>

#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"

namespace hal::sim {

// (ball cell, robot cell, orientation) as the thesis writes its trials.
struct Triplet {
    int ball_cell = 1;    // 1-24: 6 rows x 4 columns of 30 x 30 cm
    int robot_cell = 1;   // 1-9: 3 rows x 3 columns of 60 x 40 cm
    int orientation = 1;  // goal 1 in front, 2 left, 3 behind, 4 right of the robot
};

// Numbering: row 1 is the row at the goal end, rows go away from the goal; within a row,
// column 1 is on the +y side (the left when facing the goal), i.e. reading order on a top view
// with the goal at the top. With this numbering cells 1, 4, 21, 24 are the corners, and exactly
// trials 1, 2, 3, 7 and 12 have the ball in a corner, as the thesis says of its Figure 4.5.
constexpr int kThesisTrialCount = 20;
extern const Triplet kThesisTrials[kThesisTrialCount];

struct CellRect {
    double x0_cm = 0, y0_cm = 0, x1_cm = 0, y1_cm = 0;
};
bool ball_cell_rect(const FieldConfig& f, int cell, CellRect& out);
bool robot_cell_rect(const FieldConfig& f, int cell, CellRect& out);
// Heading (rad, field frame) for an orientation: 1 -> 0 (facing the goal), 2 -> -pi/2,
// 3 -> pi, 4 -> +pi/2. false for anything but 1-4.
bool orientation_heading(int orientation, double& theta_rad);

struct InitialPoses {
    Pose2 robot;
    double ball_x_cm = 0, ball_y_cm = 0;
    double robot_shift_cm = 0;  // how far each was moved from its cell centre to fit
    double ball_shift_cm = 0;
};

// A person places the robot in its cell by hand, not touching a wall: body and fork keep at
// least this much from every wall (side walls, end walls, goal posts) at the start.
constexpr double kPlacementWallClearanceCm = 5.0;

// True when the robot at p fits and keeps clear_cm from every wall: it still fits shifted by
// clear_cm (and by half of it) in 16 directions. Exact for the axis-aligned walls; the goal
// posts are points, kept at >= 0.98 clear_cm.
bool robot_wall_clearance_ok(const WorldConfig& w, const Pose2& p, double clear_cm);

// Robot at its cell centre with the orientation's heading and the ball at its cell centre;
// where that does not fit (robot through a wall or closer than kPlacementWallClearanceCm to one,
// ball in the fork or under the robot) both are moved, on a 1 cm grid, the least total distance
// that makes the robot fit with that clearance, the ball fit and the ball clear the robot by
// >= 5 cm, keeping the ball inside its cell when any layout allows. false (with a message) for
// cell numbers out of range.
bool initial_poses(const Triplet& t, const WorldConfig& w, InitialPoses& out, char* err,
                   std::size_t n);

}  // namespace hal::sim
