// logtool plot: one PNG of a run. Top left the trajectory from odometry, coloured by behaviour
// (and the ground truth, in the same start-relative frame, when the log has it); top right each
// stage's time histogram with its budget; then the behaviour timeline; then the commanded and
// the measured speeds over time.
#include "tools/log/log_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace logtool {

using namespace hal::log;

namespace {

constexpr int kBehaviours = 7;
const cv::Scalar kColour[kBehaviours] = {
    {128, 128, 128},  // none
    {200, 120, 40},   // finding ball
    {40, 160, 40},    // approaching ball
    {200, 40, 200},   // finding goal
    {220, 200, 0},    // approaching goal
    {0, 0, 230},      // shooting
    {0, 170, 255},    // avoiding
};
const cv::Scalar kBlack(0, 0, 0), kGrey(150, 150, 150), kLight(225, 225, 225), kRed(0, 0, 220), kBlue(200, 90, 0);

void label(cv::Mat& img, const std::string& s, cv::Point p, double size = 0.42, const cv::Scalar& c = kBlack) {
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, size, c, 1, cv::LINE_AA);
}

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, std::fabs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.1f", v);
    return b;
}

// A data rectangle in the image: data (x, y) to pixels, with a frame, ticks and a title.
struct Axes {
    cv::Rect r;
    double x0, x1, y0, y1;
    cv::Point at(double x, double y) const {
        const double fx = (x - x0) / (x1 - x0), fy = (y - y0) / (y1 - y0);
        return {r.x + static_cast<int>(std::lround(fx * r.width)), r.y + r.height - static_cast<int>(std::lround(fy * r.height))};
    }
    void draw(cv::Mat& img, const std::string& title, const std::string& xl, int ticks = 5) const {
        for (int i = 0; i <= ticks; ++i) {
            const double x = x0 + (x1 - x0) * i / ticks, y = y0 + (y1 - y0) * i / ticks;
            cv::line(img, at(x, y0), at(x, y1), kLight, 1);
            cv::line(img, at(x0, y), at(x1, y), kLight, 1);
            label(img, fmt(x), at(x, y0) + cv::Point(-10, 16), 0.38);
            label(img, fmt(y), at(x0, y) + cv::Point(-44, 4), 0.38);
        }
        cv::rectangle(img, r, kBlack, 1);
        label(img, title, {r.x, r.y - 8}, 0.5);
        label(img, xl, {r.x + r.width - 8 * static_cast<int>(xl.size()), r.y + r.height + 32}, 0.4);
    }
};

void nice_range(double& lo, double& hi) {
    if (!(hi > lo)) {
        lo -= 1;
        hi += 1;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
}

void trajectory(cv::Mat& img, const cv::Rect& r, const LogData& log) {
    double xmin = 1e18, xmax = -1e18, ymin = 1e18, ymax = -1e18;
    auto grow = [&](double x, double y) {
        xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    };
    for (const CycleRecord& c : log.cycles) grow(c.base.x_mm * 0.1, c.base.y_mm * 0.1);
    // Truth in the frame odometry starts in: relative to the first truth pose.
    std::vector<cv::Point2d> truth;
    if (!log.truth.empty()) {
        const TruthRecord& t0 = log.truth.front();
        const double c = std::cos(-t0.robot_theta_rad), s = std::sin(-t0.robot_theta_rad);
        for (const TruthRecord& t : log.truth) {
            const double dx = t.robot_x_cm - t0.robot_x_cm, dy = t.robot_y_cm - t0.robot_y_cm;
            truth.emplace_back(c * dx - s * dy, s * dx + c * dy);
            grow(truth.back().x, truth.back().y);
        }
    }
    if (log.cycles.empty() && truth.empty()) grow(0, 0);
    nice_range(xmin, xmax);
    nice_range(ymin, ymax);
    // Equal scale on both axes: widen the narrower range.
    const double sx = (xmax - xmin) / r.width, sy = (ymax - ymin) / r.height, sc = std::max(sx, sy);
    const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
    const Axes ax{r, cx - sc * r.width / 2, cx + sc * r.width / 2, cy - sc * r.height / 2, cy + sc * r.height / 2};
    ax.draw(img, "trajectory from odometry (cm; x ahead at the start, y left)", "x cm");
    for (std::size_t i = 1; i < truth.size(); ++i)
        cv::line(img, ax.at(truth[i - 1].x, truth[i - 1].y), ax.at(truth[i].x, truth[i].y), kGrey, 3, cv::LINE_AA);
    for (std::size_t i = 1; i < log.cycles.size(); ++i) {
        const CycleRecord& a = log.cycles[i - 1];
        const CycleRecord& b = log.cycles[i];
        const int k = std::min<int>(b.command.active, kBehaviours - 1);
        cv::line(img, ax.at(a.base.x_mm * 0.1, a.base.y_mm * 0.1), ax.at(b.base.x_mm * 0.1, b.base.y_mm * 0.1), kColour[k], 2,
                 cv::LINE_AA);
    }
    if (!log.cycles.empty()) {
        const CycleRecord& e = log.cycles.back();
        cv::circle(img, ax.at(0, 0), 5, kBlack, 2);
        const cv::Point p = ax.at(e.base.x_mm * 0.1, e.base.y_mm * 0.1);
        cv::circle(img, p, 5, kBlack, cv::FILLED);
        cv::line(img, p, p + cv::Point(static_cast<int>(18 * std::cos(e.base.theta_rad)), static_cast<int>(-18 * std::sin(e.base.theta_rad))),
                 kBlack, 2);
    }
    if (!truth.empty()) label(img, "grey: ground truth", {r.x + 6, r.y + 16}, 0.4, kGrey);
}

void stage_histograms(cv::Mat& img, const cv::Rect& area, const LogData& log) {
    const LogFile* h = log.first_header();
    const int n = h ? static_cast<int>(h->header.stage_count) : 0;
    label(img, "time per stage (log2 buckets, us); red: the budget", {area.x, area.y - 8}, 0.5);
    if (n == 0) return;
    const int cols = 2, rows = (n + 1) / 2;
    const int w = area.width / cols, hgt = area.height / rows;
    constexpr int kB = 16;  // buckets [0,1) [1,2) [2,4) ... [2^14, inf) us
    for (int i = 0; i < n; ++i) {
        const StageInfo& s = h->header.stages[i];
        const cv::Rect r(area.x + (i % cols) * w + 10, area.y + (i / cols) * hgt + 22, w - 30, hgt - 48);
        int count[kB] = {};
        std::vector<std::uint32_t> v;
        for (const CycleRecord& c : log.cycles) {
            if (c.stage_us[i] == kNotRun) continue;
            v.push_back(c.stage_us[i]);
            int b = 0;
            while (b < kB - 1 && c.stage_us[i] >= (1u << b)) ++b;
            ++count[b];
        }
        std::sort(v.begin(), v.end());
        const int peak = std::max(1, *std::max_element(count, count + kB));
        cv::rectangle(img, r, kBlack, 1);
        for (int b = 0; b < kB; ++b) {
            const int x0 = r.x + b * r.width / kB, x1 = r.x + (b + 1) * r.width / kB - 2;
            const int y = r.y + r.height - static_cast<int>(std::lround(static_cast<double>(count[b]) / peak * (r.height - 2)));
            if (count[b]) cv::rectangle(img, cv::Point(x0 + 1, y), cv::Point(x1, r.y + r.height - 1), kBlue, cv::FILLED);
            if (b % 3 == 0) label(img, b == 0 ? "0" : fmt(1u << (b - 1)), {x0, r.y + r.height + 13}, 0.32);
        }
        // The budget's place on the log2 axis.
        const double pos = s.budget_us > 0 ? 1 + std::log2(static_cast<double>(s.budget_us)) : 0;
        const int bx = r.x + static_cast<int>(std::lround(pos / kB * r.width));
        cv::line(img, {bx, r.y}, {bx, r.y + r.height}, kRed, 2);
        label(img, std::to_string(s.budget_us), {bx + 3, r.y + 12}, 0.34, kRed);
        char t[160];
        if (v.empty())
            std::snprintf(t, sizeof t, "%s: never ran", s.name);
        else
            std::snprintf(t, sizeof t, "%s: p50 %u, p99 %u, max %u", s.name, v[v.size() / 2],
                          v[std::min(v.size() - 1, v.size() * 99 / 100)], v.back());
        label(img, t, {r.x, r.y - 5}, 0.38);
    }
}

double t_of(const CycleRecord& c, const CycleRecord& first) {
    return static_cast<double>(c.deadline_us - first.deadline_us) * 1e-6;
}

void timeline(cv::Mat& img, const cv::Rect& r, const LogData& log) {
    label(img, "behaviour over time (s)", {r.x, r.y - 8}, 0.5);
    cv::rectangle(img, r, kBlack, 1);
    if (log.cycles.empty()) return;
    const CycleRecord& f = log.cycles.front();
    const double T = std::max(1e-6, t_of(log.cycles.back(), f));
    const int row = r.height / (kBehaviours - 1);
    for (int b = 1; b < kBehaviours; ++b)
        label(img, behaviour_label(static_cast<std::uint8_t>(b)), {r.x + 4, r.y + (b - 1) * row + row / 2 + 4}, 0.36);
    const int lx = r.x + 130, lw = r.width - 134;
    for (std::size_t i = 0; i < log.cycles.size(); ++i) {
        const CycleRecord& c = log.cycles[i];
        const int b = c.command.active;
        if (b < 1 || b >= kBehaviours) continue;
        const double t0 = t_of(c, f), t1 = i + 1 < log.cycles.size() ? t_of(log.cycles[i + 1], f) : t0 + 0.06;
        const int x0 = lx + static_cast<int>(t0 / T * lw), x1 = std::max(x0 + 1, lx + static_cast<int>(t1 / T * lw));
        cv::rectangle(img, cv::Point(x0, r.y + (b - 1) * row + 3), cv::Point(std::min(x1, lx + lw), r.y + b * row - 3), kColour[b],
                      cv::FILLED);
        if (c.flags & kCycSafeState) cv::line(img, {x0, r.y}, {x0, r.y + r.height}, kRed, 1);
    }
    for (int i = 0; i <= 10; ++i) label(img, fmt(T * i / 10), {lx + lw * i / 10 - 8, r.y + r.height + 14}, 0.36);
}

void speeds(cv::Mat& img, const cv::Rect& r, const LogData& log, bool rot) {
    if (log.cycles.empty()) return;
    const CycleRecord& f = log.cycles.front();
    std::vector<double> t, cmd, meas;
    for (std::size_t i = 0; i < log.cycles.size(); ++i) {
        const CycleRecord& c = log.cycles[i];
        t.push_back(t_of(c, f));
        cmd.push_back(rot ? c.command.sent_rot_deg_s : c.command.sent_trans_mm_s);
        double m = 0;
        if (!rot) {
            m = 0.5 * (c.base.left_mm_s + c.base.right_mm_s);
        } else if (i > 0) {  // heading change between odometry reports
            const CycleRecord& p = log.cycles[i - 1];
            const double dt = static_cast<double>(c.base.t_us - p.base.t_us) * 1e-6;
            double dth = c.base.theta_rad - p.base.theta_rad;
            dth = std::remainder(dth, 2 * M_PI);
            m = dt > 0 ? dth / dt * 180 / M_PI : (meas.empty() ? 0 : meas.back());
        }
        meas.push_back(m);
    }
    double lo = 0, hi = 0;
    for (std::size_t i = 0; i < t.size(); ++i) lo = std::min({lo, cmd[i], meas[i]}), hi = std::max({hi, cmd[i], meas[i]});
    nice_range(lo, hi);
    const Axes ax{r, 0, std::max(1e-6, t.back()), lo, hi};
    ax.draw(img, rot ? "rotation (deg/s): black commanded, blue measured (odometry heading)"
                     : "translation (mm/s): black commanded, blue measured (mean wheel speed)",
            "t s");
    for (std::size_t i = 1; i < t.size(); ++i) {
        cv::line(img, ax.at(t[i - 1], meas[i - 1]), ax.at(t[i], meas[i]), kBlue, 1, cv::LINE_AA);
        cv::line(img, ax.at(t[i - 1], cmd[i - 1]), ax.at(t[i], cmd[i - 1]), kBlack, 1);
        cv::line(img, ax.at(t[i], cmd[i - 1]), ax.at(t[i], cmd[i]), kBlack, 1);
    }
}

}  // namespace

bool write_plot(const LogData& log, const std::string& path, std::string& error) {
    cv::Mat img(1400, 1300, CV_8UC3, cv::Scalar(255, 255, 255));
    trajectory(img, cv::Rect(70, 50, 520, 470), log);
    stage_histograms(img, cv::Rect(640, 50, 640, 500), log);
    timeline(img, cv::Rect(70, 600, 1200, 240), log);
    speeds(img, cv::Rect(70, 900, 1200, 200), log, false);
    speeds(img, cv::Rect(70, 1160, 1200, 200), log, true);
    for (int b = 1; b < kBehaviours; ++b) {
        const int x = 70 + (b - 1) * 200;
        cv::rectangle(img, cv::Point(x, 560), cv::Point(x + 14, 572), kColour[b], cv::FILLED);
        label(img, behaviour_label(static_cast<std::uint8_t>(b)), {x + 20, 571}, 0.4);
    }
    if (!cv::imwrite(path, img)) {
        error = path + ": cannot write";
        return false;
    }
    return true;
}

}  // namespace logtool
