// Trajectory and summary pictures of experiment trials.
#include "tools/expt/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sys/stat.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace expt {

namespace {
constexpr int kB = static_cast<int>(behaviors::Behaviour::count);
constexpr int kScale = 4, kMargin = 40;
}  // namespace

const cv::Scalar kColour[kB] = {
    {128, 128, 128},  // none
    {200, 120, 40},   // finding ball: blue-ish
    {40, 160, 40},    // approaching ball: green
    {200, 40, 200},   // finding goal: magenta
    {220, 200, 0},    // approaching goal: cyan
    {0, 0, 230},      // shooting: red
    {0, 200, 255},    // avoiding: yellow
};
const char* const kShort[kB] = {"none", "find ball", "appr ball", "find goal", "appr goal", "shooting", "avoiding"};

cv::Point to_px(const hal::sim::FieldConfig& f, double x, double y) {
    return {kMargin + static_cast<int>(std::lround((x + f.length_cm / 2) * kScale)),
            kMargin + static_cast<int>(std::lround((f.width_cm / 2 - y) * kScale))};
}

cv::Mat draw_field(const hal::sim::FieldConfig& f) {
    cv::Mat img(static_cast<int>(f.width_cm * kScale) + 2 * kMargin + 40,
                static_cast<int>(f.length_cm * kScale) + 2 * kMargin + 60, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(img, to_px(f, -f.length_cm / 2, f.width_cm / 2), to_px(f, f.length_cm / 2, -f.width_cm / 2),
                  cv::Scalar(70, 130, 60), cv::FILLED);
    cv::rectangle(img, to_px(f, -f.length_cm / 2, f.width_cm / 2), to_px(f, f.length_cm / 2, -f.width_cm / 2),
                  cv::Scalar(150, 40, 120), 3);
    cv::rectangle(img, to_px(f, f.length_cm / 2, f.goal_width_cm / 2),
                  to_px(f, f.length_cm / 2 + f.goal_depth_cm / 2, -f.goal_width_cm / 2), cv::Scalar(214, 178, 0), cv::FILLED);
    // ball cells grid
    for (int i = 1; i < 6; ++i) {
        const double x = -f.length_cm / 2 + i * f.length_cm / 6;
        cv::line(img, to_px(f, x, f.width_cm / 2), to_px(f, x, -f.width_cm / 2), cv::Scalar(90, 150, 80), 1);
    }
    for (int i = 1; i < 4; ++i) {
        const double y = -f.width_cm / 2 + i * f.width_cm / 4;
        cv::line(img, to_px(f, -f.length_cm / 2, y), to_px(f, f.length_cm / 2, y), cv::Scalar(90, 150, 80), 1);
    }
    return img;
}

void legend(cv::Mat& img, int y) {
    int x = kMargin;
    for (int b = 1; b < kB; ++b) {
        cv::rectangle(img, {x, y - 10}, {x + 14, y + 2}, kColour[b], cv::FILLED);
        cv::putText(img, kShort[b], {x + 18, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
        x += 120;
    }
}

void trajectory_png(const fw::TrialResult& r, const hal::sim::FieldConfig& f, const std::string& path) {
    cv::Mat img = draw_field(f);
    for (int i = 1; i < r.path_n; ++i) {
        const fw::PathPoint& a = r.path[i - 1];
        const fw::PathPoint& b = r.path[i];
        cv::line(img, to_px(f, a.ball_x_cm, a.ball_y_cm), to_px(f, b.ball_x_cm, b.ball_y_cm), cv::Scalar(0, 120, 255), 2);
        cv::line(img, to_px(f, a.robot_x_cm, a.robot_y_cm), to_px(f, b.robot_x_cm, b.robot_y_cm),
                 kColour[static_cast<int>(b.active)], 3);
    }
    cv::circle(img, to_px(f, r.start_ball_x_cm, r.start_ball_y_cm), static_cast<int>(9.5 * kScale), cv::Scalar(0, 120, 255), 2);
    const cv::Point rs = to_px(f, r.start_robot_x_cm, r.start_robot_y_cm);
    cv::circle(img, rs, 8, cv::Scalar(0, 0, 0), 2);
    cv::line(img, rs,
             to_px(f, r.start_robot_x_cm + 25 * std::cos(r.start_robot_theta_rad),
                   r.start_robot_y_cm + 25 * std::sin(r.start_robot_theta_rad)),
             cv::Scalar(0, 0, 0), 2);
    char title[200];
    std::snprintf(title, sizeof title, "trial %d (%d,%d,%d): %s after %.1f s", r.spec.index, r.spec.triplet.ball_cell,
                  r.spec.triplet.robot_cell, r.spec.triplet.orientation, fw::outcome_name(r.outcome), r.duration_s);
    cv::putText(img, title, {kMargin, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
    legend(img, img.rows - 15);
    cv::imwrite(path, img);
}

void summary_png(const std::vector<fw::TrialResult>& rs, const std::string& path) {
    const int w = 900, row = 22, h = 90 + row * static_cast<int>(std::min<std::size_t>(rs.size(), 40));
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(img, "time per behaviour per trial (s); outcome", {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
    const double px_per_s = 5.0;
    for (std::size_t i = 0; i < rs.size() && i < 40; ++i) {
        const fw::TrialResult& r = rs[i];
        const int y = 45 + static_cast<int>(i) * row;
        char lab[32];
        std::snprintf(lab, sizeof lab, "%3d", r.spec.index);
        cv::putText(img, lab, {5, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
        double x = 45;
        for (int b = 1; b < kB; ++b) {
            const double len = r.behaviour_s[b] * px_per_s;
            cv::rectangle(img, cv::Point(static_cast<int>(x), y), cv::Point(static_cast<int>(x + len), y + row - 4), kColour[b], cv::FILLED);
            x += len;
        }
        cv::putText(img, fw::outcome_name(r.outcome), {static_cast<int>(x) + 6, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                    r.outcome == fw::Outcome::goal ? cv::Scalar(0, 140, 0) : cv::Scalar(0, 0, 200), 1);
    }
    legend(img, h - 15);
    cv::imwrite(path, img);
}

void make_dirs(const std::string& path) {
    for (std::size_t i = 1; i <= path.size(); ++i)
        if (i == path.size() || path[i] == '/') mkdir(path.substr(0, i).c_str(), 0755);
}

}  // namespace expt
