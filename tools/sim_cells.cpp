// Draws the experiment cell numbering (ball cells, robot cells, orientations) and the initial
// layouts of the 20 thesis trials to a PNG (docs/cells.png), from hal/sim/cells.hpp itself.
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/sim/cells.hpp"

using namespace hal::sim;

namespace {

const cv::Scalar kFloor(58, 118, 62), kGoal(214, 178, 0), kWall(148, 42, 118), kBall(18, 105, 250);
const cv::Scalar kRobot(60, 60, 190), kInk(20, 20, 20), kWhite(255, 255, 255);

// Top view with the goal at the top: field +x is up, +y is left.
struct View {
    double ox, oy, s;
    const FieldConfig* f;
    cv::Point P(double x, double y) const {
        return cv::Point(static_cast<int>(std::lround(ox + (f->width_cm / 2 - y) * s)),
                         static_cast<int>(std::lround(oy + (f->length_cm / 2 + f->goal_depth_cm - x) * s)));
    }
};

void field(cv::Mat& img, const View& v) {
    const FieldConfig& f = *v.f;
    const double X = f.length_cm / 2, Y = f.width_cm / 2, G = f.goal_width_cm / 2;
    cv::rectangle(img, v.P(X, Y), v.P(-X, -Y), kFloor, cv::FILLED);
    cv::rectangle(img, v.P(X + f.goal_depth_cm, G), v.P(X, -G), kGoal, cv::FILLED);
    cv::rectangle(img, v.P(X, Y), v.P(-X, -Y), kWall, 2);
}

void robot(cv::Mat& img, const View& v, const WorldConfig& w, const Pose2& p) {
    const RobotConfig& r = w.robot;
    const double front = r.body_offset_cm + r.body_length_cm / 2, back = front - r.body_length_cm;
    const double hw = r.body_width_cm / 2, c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    auto R = [&](double rx, double ry) { return v.P(p.x_cm + c * rx - s * ry, p.y_cm + s * rx + c * ry); };
    cv::Point body[4] = {R(back, hw), R(front, hw), R(front, -hw), R(back, -hw)};
    cv::fillConvexPoly(img, body, 4, kRobot);
    const double tip = front + r.fork_pad_cm + r.fork_length_cm, ya = r.fork_slot_cm / 2;
    cv::line(img, R(front, ya), R(tip, ya + r.fork_flare_cm), kInk, 2);
    cv::line(img, R(front, -ya), R(tip, -ya - r.fork_flare_cm), kInk, 2);
    cv::arrowedLine(img, R(0, 0), R(front - 2, 0), kWhite, 2, cv::LINE_AA, 0, 0.35);
}

void text(cv::Mat& img, const std::string& t, cv::Point at, double scale, cv::Scalar col = kInk, int th = 1) {
    int base = 0;
    const cv::Size sz = cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, scale, th, &base);
    cv::putText(img, t, cv::Point(at.x - sz.width / 2, at.y + sz.height / 2), cv::FONT_HERSHEY_SIMPLEX, scale,
                col, th, cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : "docs/cells.png";
    WorldConfig w;
    const FieldConfig& f = w.field;
    const double s = 2.0;  // px per cm for the three big panels
    const int pw = static_cast<int>(f.width_cm * s) + 40;
    const int ph = static_cast<int>((f.length_cm + f.goal_depth_cm) * s) + 60;
    const double ms = 0.9;  // trial panels
    const int mw = static_cast<int>(f.width_cm * ms) + 14, mh = static_cast<int>((f.length_cm + f.goal_depth_cm) * ms) + 26;
    cv::Mat img(ph + 4 * mh + 30, std::max(3 * pw, 5 * mw) + 20, CV_8UC3, kWhite);

    // (a) ball cells, (b) robot cells.
    for (int panel = 0; panel < 2; ++panel) {
        View v{20.0 + panel * pw, 40.0, s, &f};
        field(img, v);
        const int n = panel == 0 ? 24 : 9;
        for (int c = 1; c <= n; ++c) {
            CellRect r;
            if (panel == 0) ball_cell_rect(f, c, r);
            else robot_cell_rect(f, c, r);
            cv::rectangle(img, v.P(r.x1_cm, r.y1_cm), v.P(r.x0_cm, r.y0_cm), kWhite, 1);
            text(img, std::to_string(c), v.P((r.x0_cm + r.x1_cm) / 2, (r.y0_cm + r.y1_cm) / 2), 0.6, kWhite, 2);
        }
        text(img, panel == 0 ? "(a) ball cells 1-24 (30 x 30 cm)" : "(b) robot cells 1-9 (60 x 40 cm)",
             cv::Point(static_cast<int>(v.ox + f.width_cm * s / 2), 18), 0.5);
        text(img, "goal", v.P(f.length_cm / 2 + f.goal_depth_cm / 2, 0), 0.45, kInk);
    }
    // (c) orientations: the robot in the centre cell for each.
    {
        View v{20.0 + 2 * pw, 40.0, s, &f};
        field(img, v);
        const double off[4][2] = {{45, 25}, {-25, -10}, {45, -25}, {-65, 10}};
        for (int o = 1; o <= 4; ++o) {
            double th;
            orientation_heading(o, th);
            const Pose2 p{off[o - 1][0], off[o - 1][1], th};
            robot(img, v, w, Pose2{p.x_cm, p.y_cm, th});
            text(img, std::to_string(o), v.P(p.x_cm, p.y_cm), 0.7, kWhite, 2);
        }
        text(img, "(c) orientation: goal 1 ahead, 2 left,", cv::Point(static_cast<int>(v.ox + f.width_cm * s / 2), 12), 0.45);
        text(img, "3 behind, 4 right of the robot", cv::Point(static_cast<int>(v.ox + f.width_cm * s / 2), 28), 0.45);
        text(img, "goal", v.P(f.length_cm / 2 + f.goal_depth_cm / 2, 0), 0.45, kInk);
    }
    // (d) the 20 thesis trials.
    text(img, "(d) thesis trials (ball cell, robot cell, orientation) -> initial layout used by the simulator",
         cv::Point(img.cols / 2, ph + 4), 0.5);
    for (int i = 0; i < kThesisTrialCount; ++i) {
        const Triplet t = kThesisTrials[i];
        View v{10.0 + (i % 5) * mw, ph + 22.0 + (i / 5) * mh, ms, &f};
        field(img, v);
        InitialPoses p;
        char err[128];
        if (!initial_poses(t, w, p, err, sizeof err)) {
            std::fprintf(stderr, "sim_cells: trial %d: %s\n", i + 1, err);
            return 1;
        }
        CellRect bc;
        ball_cell_rect(f, t.ball_cell, bc);
        cv::rectangle(img, v.P(bc.x1_cm, bc.y1_cm), v.P(bc.x0_cm, bc.y0_cm), kBall, 1);
        robot(img, v, w, p.robot);
        cv::circle(img, v.P(p.ball_x_cm, p.ball_y_cm), static_cast<int>(w.ball.radius_cm * ms), kBall, cv::FILLED, cv::LINE_AA);
        char label[64];
        std::snprintf(label, sizeof label, "%d: (%d,%d,%d)", i + 1, t.ball_cell, t.robot_cell, t.orientation);
        text(img, label, cv::Point(static_cast<int>(v.ox + f.width_cm * ms / 2), static_cast<int>(v.oy + mh - 18)), 0.4);
    }
    if (!cv::imwrite(out, img)) {
        std::fprintf(stderr, "sim_cells: cannot write %s\n", out.c_str());
        return 1;
    }
    std::printf("sim_cells: wrote %s\n", out.c_str());
    return 0;
}
