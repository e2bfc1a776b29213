// Draws a timing report (soccer --timing-report FILE.json) as one PNG: a panel per stage, the
// onboard work, the whole loop's work and the wake-up latency, each a histogram on a log time
// axis (1 us .. 200 ms) with log counts, the budget as a red line, p99 / p99.9 / max marked.
// Usage: timing_plot REPORT.json OUT.png
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

using nlohmann::json;

constexpr int kW = 520, kH = 230, kLeft = 50, kRight = 12, kTop = 34, kBottom = 36;
constexpr double kMinUs = 1, kMaxUs = 200000;

double x_of(double us) {
    const double t = (std::log10(std::max(us, kMinUs)) - std::log10(kMinUs)) / (std::log10(kMaxUs) - std::log10(kMinUs));
    return kLeft + std::min(1.0, std::max(0.0, t)) * (kW - kLeft - kRight);
}

void text(cv::Mat& m, const std::string& s, int x, int y, double scale = 0.42, cv::Scalar c = {30, 30, 30}) {
    cv::putText(m, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

void vline(cv::Mat& m, double us, cv::Scalar c, const std::string& label, int row) {
    const int x = static_cast<int>(x_of(us));
    cv::line(m, {x, kTop}, {x, kH - kBottom}, c, 1);
    text(m, label, std::min(x + 3, kW - 80), kTop + 12 + 12 * row, 0.36, c);
}

cv::Mat panel(const std::string& title, const json& h, double budget_us) {
    cv::Mat m(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
    const int y0 = kH - kBottom, y1 = kTop;
    cv::rectangle(m, {kLeft, y1}, {kW - kRight, y0}, {160, 160, 160}, 1);
    for (double d = 1; d <= kMaxUs; d *= 10) {
        const int x = static_cast<int>(x_of(d));
        cv::line(m, {x, y0}, {x, y0 + 4}, {90, 90, 90}, 1);
        const std::string l = d >= 1000 ? std::to_string(static_cast<int>(d / 1000)) + " ms" : std::to_string(static_cast<int>(d)) + " us";
        text(m, l, x - 14, y0 + 17, 0.36);
    }
    double max_count = 1;
    for (const json& b : h["histogram"]) max_count = std::max(max_count, b[2].get<double>());
    const double top = std::log10(max_count) + 0.2;
    for (const json& b : h["histogram"]) {
        const double lo = b[0].get<double>(), hi = b[1].get<double>() < 0 ? lo * 2 : b[1].get<double>();
        const double c = b[2].get<double>();
        const int xa = static_cast<int>(x_of(lo)), xb = std::max(xa + 1, static_cast<int>(x_of(hi)));
        const int y = y0 - static_cast<int>((std::log10(c) + 0.2) / top * (y0 - y1));
        cv::rectangle(m, {xa, y}, {xb - 1, y0}, {180, 110, 40}, cv::FILLED);
    }
    text(m, "1", kLeft - 14, y0, 0.36);
    text(m, std::to_string(static_cast<long long>(max_count)), 2, y1 + 10, 0.36);
    if (budget_us > 0) vline(m, budget_us, {0, 0, 220}, "budget", 0);
    vline(m, h["p99_us"].get<double>(), {0, 130, 0}, "p99", 1);
    vline(m, h["p999_us"].get<double>(), {0, 90, 160}, "p99.9", 2);
    vline(m, h["max_us"].get<double>(), {90, 0, 90}, "max", 3);
    char s[200];
    std::snprintf(s, sizeof s, "%s  n=%lld p50 %lld p99 %lld p99.9 %lld max %lld us", title.c_str(),
                  h["n"].get<long long>(), h["p50_us"].get<long long>(), h["p99_us"].get<long long>(),
                  h["p999_us"].get<long long>(), h["max_us"].get<long long>());
    text(m, s, 6, 20, 0.38);
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: timing_plot REPORT.json OUT.png\n");
        return 2;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::fprintf(stderr, "timing_plot: %s: cannot open\n", argv[1]);
        return 2;
    }
    json r;
    try {
        in >> r;
        std::vector<cv::Mat> panels;
        for (const json& s : r["stages"]) {
            const std::string t = s["name"].get<std::string>() + (s["onboard"].get<bool>() ? "" : " (simulated world)");
            panels.push_back(panel(t, s, s["budget_us"].get<double>()));
        }
        double onboard_budget = 0;
        for (const json& s : r["stages"])
            if (s["onboard"].get<bool>()) onboard_budget += s["budget_us"].get<double>();
        panels.push_back(panel("onboard work per cycle", r["onboard"], onboard_budget));
        panels.push_back(panel("loop work per cycle", r["loop"], 0));
        panels.push_back(panel("wake-up latency", r["wake"], r["period_us"].get<double>()));
        const int cols = 3, rows = static_cast<int>((panels.size() + cols - 1) / cols);
        cv::Mat page(rows * kH + 40, cols * kW, CV_8UC3, cv::Scalar(255, 255, 255));
        for (std::size_t i = 0; i < panels.size(); ++i)
            panels[i].copyTo(page(cv::Rect(static_cast<int>(i % cols) * kW, 40 + static_cast<int>(i / cols) * kH, kW, kH)));
        char head[400];
        std::snprintf(head, sizeof head, "%lld cycles, clock %s, load %s, %s (%d CPUs), %s; deadline misses %lld, slips %lld",
                      r["cycles"].get<long long>(), r["clock"].get<std::string>().c_str(), r["load"].get<std::string>().c_str(),
                      r["cpu_model"].get<std::string>().c_str(), r["cpus"].get<int>(), r["rt"].get<std::string>().c_str(),
                      r["deadline_misses"].get<long long>(), r["slips"].get<long long>());
        text(page, head, 8, 26, 0.5);
        if (!cv::imwrite(argv[2], page)) {
            std::fprintf(stderr, "timing_plot: %s: cannot write\n", argv[2]);
            return 1;
        }
    } catch (const json::exception& e) {
        std::fprintf(stderr, "timing_plot: %s: not a timing report (%s)\n", argv[1], e.what());
        return 2;
    }
    std::printf("timing_plot: %s\n", argv[2]);
    return 0;
}
