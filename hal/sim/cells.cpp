// Experiment cells -> initial poses: cell rectangles, headings and the nearest layout that fits.
#include "hal/sim/cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace hal::sim {

const Triplet kThesisTrials[kThesisTrialCount] = {
    {24, 7, 1}, {24, 8, 1}, {21, 2, 2}, {8, 8, 4},  {18, 7, 3}, {22, 9, 2}, {24, 4, 4},
    {7, 4, 3},  {6, 4, 3},  {8, 2, 2},  {15, 1, 3}, {21, 4, 1}, {12, 2, 2}, {11, 9, 1},
    {7, 8, 4},  {20, 9, 1}, {7, 9, 4},  {11, 9, 4}, {10, 5, 2}, {6, 2, 3}};

namespace {

bool grid_cell(const FieldConfig& f, int cell, int rows, int cols, CellRect& out) {
    if (cell < 1 || cell > rows * cols) return false;
    const int row = (cell - 1) / cols, col = (cell - 1) % cols;
    const double dx = f.length_cm / rows, dy = f.width_cm / cols;
    out.x1_cm = f.length_cm / 2 - row * dx;
    out.x0_cm = out.x1_cm - dx;
    out.y1_cm = f.width_cm / 2 - col * dy;
    out.y0_cm = out.y1_cm - dy;
    return true;
}

struct Cand {
    double x, y, d;
};

// Every wall of the field is axis-aligned, so the robot keeps `clear_cm` from a wall exactly
// when it still fits shifted by clear_cm toward it; the 16 directions and the half shift cover
// the goal posts (point corners) to within 2% of clear_cm.
bool fits_with_clearance(const WorldConfig& w, const Pose2& p, double clear_cm) {
    if (!World::robot_fits(w, p)) return false;
    if (clear_cm <= 0) return true;
    constexpr int kDirs = 16;
    for (double r : {clear_cm / 2, clear_cm})
        for (int k = 0; k < kDirs; ++k) {
            const double a = 2 * M_PI * k / kDirs;
            if (!World::robot_fits(w, Pose2{p.x_cm + r * std::cos(a), p.y_cm + r * std::sin(a),
                                            p.theta_rad}))
                return false;
        }
    return true;
}

}  // namespace

bool ball_cell_rect(const FieldConfig& f, int cell, CellRect& out) { return grid_cell(f, cell, 6, 4, out); }
bool robot_cell_rect(const FieldConfig& f, int cell, CellRect& out) { return grid_cell(f, cell, 3, 3, out); }

bool orientation_heading(int o, double& theta) {
    switch (o) {
        case 1: theta = 0; return true;
        case 2: theta = -M_PI / 2; return true;
        case 3: theta = M_PI; return true;
        case 4: theta = M_PI / 2; return true;
    }
    return false;
}

bool robot_wall_clearance_ok(const WorldConfig& w, const Pose2& p, double clear_cm) {
    return fits_with_clearance(w, p, clear_cm);
}

bool initial_poses(const Triplet& t, const WorldConfig& w, InitialPoses& out, char* err,
                   std::size_t n) {
    CellRect bc, rc;
    double th = 0;
    if (!ball_cell_rect(w.field, t.ball_cell, bc)) {
        std::snprintf(err, n, "ball cell %d is not in 1-24", t.ball_cell);
        return false;
    }
    if (!robot_cell_rect(w.field, t.robot_cell, rc)) {
        std::snprintf(err, n, "robot cell %d is not in 1-9", t.robot_cell);
        return false;
    }
    if (!orientation_heading(t.orientation, th)) {
        std::snprintf(err, n, "orientation %d is not in 1-4", t.orientation);
        return false;
    }
    const double rcx = (rc.x0_cm + rc.x1_cm) / 2, rcy = (rc.y0_cm + rc.y1_cm) / 2;
    const double bcx = (bc.x0_cm + bc.x1_cm) / 2, bcy = (bc.y0_cm + bc.y1_cm) / 2;
    constexpr double kClear = 5.0;
    std::vector<Cand> robots, balls;
    const int reach = static_cast<int>(std::max(w.field.length_cm, w.field.width_cm));
    for (int dx = -reach; dx <= reach; ++dx)
        for (int dy = -reach; dy <= reach; ++dy) {
            const double x = rcx + dx, y = rcy + dy;
            if (std::fabs(x) <= w.field.length_cm / 2 && std::fabs(y) <= w.field.width_cm / 2 &&
                World::robot_fits(w, Pose2{x, y, th}))
                robots.push_back({x, y, std::hypot(dx, dy)});
            const double bx = bcx + dx, by = bcy + dy;
            if (std::fabs(bx) <= w.field.length_cm / 2 && std::fabs(by) <= w.field.width_cm / 2 &&
                World::ball_fits(w, bx, by))
                balls.push_back({bx, by, std::hypot(dx, dy)});
        }
    auto by_d = [](const Cand& a, const Cand& b) {
        return a.d < b.d || (a.d == b.d && (a.x < b.x || (a.x == b.x && a.y < b.y)));
    };
    std::sort(robots.begin(), robots.end(), by_d);
    std::sort(balls.begin(), balls.end(), by_d);
    // The ball's cell is what a trial names: keep the ball inside it when any layout allows.
    std::vector<Cand> in_cell;
    for (const Cand& b : balls)
        if (b.x >= bc.x0_cm && b.x <= bc.x1_cm && b.y >= bc.y0_cm && b.y <= bc.y1_cm) in_cell.push_back(b);
    double best = 1e30;
    for (const std::vector<Cand>* pool : {&in_cell, &balls}) {
    for (const Cand& r : robots) {
        if (r.d >= best) break;
        // Checked here, not when listing: only the few nearest candidates get this far.
        if (!fits_with_clearance(w, Pose2{r.x, r.y, th}, kPlacementWallClearanceCm)) continue;
        for (const Cand& b : *pool) {
            if (r.d + b.d >= best) break;
            if (World::ball_clearance(w, Pose2{r.x, r.y, th}, b.x, b.y) >= kClear) {
                best = r.d + b.d;
                out.robot = Pose2{r.x, r.y, th};
                out.ball_x_cm = b.x;
                out.ball_y_cm = b.y;
                out.robot_shift_cm = r.d;
                out.ball_shift_cm = b.d;
                break;
            }
        }
    }
        if (best < 1e30) break;
    }
    if (best >= 1e30) {
        std::snprintf(err, n, "no layout fits for (%d,%d,%d)", t.ball_cell, t.robot_cell, t.orientation);
        return false;
    }
    return true;
}

}  // namespace hal::sim
