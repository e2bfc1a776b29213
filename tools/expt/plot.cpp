// PNG summaries of experiment result files.
#include "tools/expt/plot.hpp"

#include <getopt.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/config.hpp"
#include "tools/expt/pictures.hpp"

namespace expt {

namespace {

double column_value(const TrialRow& r, const std::string& c) {
    if (c == "gain") return r.gain;
    if (c == "read_noise_dn") return r.read_noise_dn;
    return static_cast<double>(r.latency_us) / 1000.0;  // latency in ms
}

const cv::Scalar kInk(0, 0, 0), kGrid(220, 220, 220), kBar(180, 120, 40), kWhisker(0, 0, 200);

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.45) {
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

// One panel: goal rate per bin, with the 95% interval as a whisker, on a 0-100% axis.
void rate_panel(cv::Mat& img, cv::Rect box, const std::string& title, const std::vector<Bin>& bins) {
    text(img, title, {box.x, box.y - 8}, 0.5);
    cv::rectangle(img, box, kInk, 1);
    for (int pct = 0; pct <= 100; pct += 20) {
        const int y = box.y + box.height - pct * box.height / 100;
        cv::line(img, {box.x, y}, {box.x + box.width, y}, kGrid, 1);
        text(img, std::to_string(pct) + "%", {box.x - 42, y + 4}, 0.4);
    }
    const int nb = static_cast<int>(bins.size());
    for (int i = 0; i < nb; ++i) {
        const Bin& b = bins[static_cast<std::size_t>(i)];
        const int w = box.width / nb, x0 = box.x + i * w + w / 6, x1 = box.x + (i + 1) * w - w / 6;
        auto ypx = [&](double p) { return box.y + box.height - static_cast<int>(std::lround(p * box.height)); };
        if (b.rate.n > 0) {
            cv::rectangle(img, {x0, ypx(b.rate.p)}, {x1, box.y + box.height}, kBar, cv::FILLED);
            const int xm = (x0 + x1) / 2;
            cv::line(img, {xm, ypx(b.rate.lo)}, {xm, ypx(b.rate.hi)}, kWhisker, 2);
            cv::line(img, {xm - 5, ypx(b.rate.lo)}, {xm + 5, ypx(b.rate.lo)}, kWhisker, 2);
            cv::line(img, {xm - 5, ypx(b.rate.hi)}, {xm + 5, ypx(b.rate.hi)}, kWhisker, 2);
        }
        char lab[64];
        std::snprintf(lab, sizeof lab, "%.3g", (b.lo + b.hi) / 2);  // the bin's centre
        text(img, lab, {x0, box.y + box.height + 16}, 0.35);
        std::snprintf(lab, sizeof lab, "n=%d", b.rate.n);
        text(img, lab, {x0, box.y + box.height + 30}, 0.35);
    }
}

void conditions_png(const std::vector<TrialRow>& rows, const std::string& path) {
    const char* cols[3] = {"gain", "read_noise_dn", "latency_us"};
    const char* titles[3] = {"goal rate by lighting gain (bin centres)", "by read noise (DN)", "by frame latency (ms)"};
    cv::Mat img(380, 1200, CV_8UC3, cv::Scalar(255, 255, 255));
    const Rate all = [&] {
        int k = 0, n = 0;
        for (const TrialRow& r : rows)
            if (!r.setup_error()) { ++n; k += r.goal() ? 1 : 0; }
        return wilson(k, n);
    }();
    char head[160];
    std::snprintf(head, sizeof head, "%d trials, %d goals: %.1f%% (95%% interval %.1f-%.1f%%)", all.n, all.k, 100 * all.p,
                  100 * all.lo, 100 * all.hi);
    text(img, head, {20, 24}, 0.55);
    for (int c = 0; c < 3; ++c) rate_panel(img, cv::Rect(70 + c * 390, 70, 300, 240), titles[c], rate_by(rows, cols[c], 6));
    cv::imwrite(path, img);
}

void time_png(const std::vector<TrialRow>& rows, const std::string& path) {
    constexpr int kBins = 24;  // 5 s each, 0-120 s
    int count[kBins] = {};
    std::vector<double> t;
    for (const TrialRow& r : rows)
        if (r.goal()) {
            t.push_back(r.duration_s);
            ++count[std::clamp(static_cast<int>(r.duration_s / 5.0), 0, kBins - 1)];
        }
    cv::Mat img(360, 760, CV_8UC3, cv::Scalar(255, 255, 255));
    const cv::Rect box(60, 50, 660, 250);
    cv::rectangle(img, box, kInk, 1);
    const int peak = std::max(1, *std::max_element(count, count + kBins));
    for (int i = 0; i < kBins; ++i) {
        const int x0 = box.x + i * box.width / kBins, x1 = box.x + (i + 1) * box.width / kBins - 2;
        const int h = count[i] * box.height / peak;
        cv::rectangle(img, {x0, box.y + box.height - h}, {x1, box.y + box.height}, kBar, cv::FILLED);
        if (i % 4 == 0) text(img, std::to_string(i * 5), {x0, box.y + box.height + 16}, 0.4);
    }
    text(img, std::to_string(peak), {box.x - 40, box.y + 10}, 0.4);
    char head[160] = "time to goal: no goals";
    if (!t.empty()) {
        std::sort(t.begin(), t.end());
        double sum = 0;
        for (double v : t) sum += v;
        std::snprintf(head, sizeof head, "time to goal (s), %zu goals: mean %.1f, median %.1f, 90th percentile %.1f", t.size(),
                      sum / static_cast<double>(t.size()), t[t.size() / 2], t[std::min(t.size() - 1, t.size() * 9 / 10)]);
    }
    text(img, head, {20, 28}, 0.55);
    cv::imwrite(path, img);
}

void losses_png(const std::vector<TrialRow>& rows, const hal::sim::FieldConfig& f, const std::string& path) {
    cv::Mat img = draw_field(f);
    int lost = 0;
    for (const TrialRow& r : rows) {
        if (r.goal() || r.setup_error()) continue;
        ++lost;
        const cv::Scalar c = r.outcome == "stuck" ? cv::Scalar(0, 0, 220) : r.outcome == "timeout" ? cv::Scalar(0, 140, 255)
                                                                                                   : cv::Scalar(220, 60, 0);
        const cv::Point rp = to_px(f, r.end_robot_x_cm, r.end_robot_y_cm);
        cv::circle(img, rp, 6, c, cv::FILLED);
        cv::line(img, rp, to_px(f, r.end_ball_x_cm, r.end_ball_y_cm), c, 1);
        cv::circle(img, to_px(f, r.end_ball_x_cm, r.end_ball_y_cm), 3, cv::Scalar(0, 120, 255), cv::FILLED);
    }
    char head[160];
    std::snprintf(head, sizeof head, "where %d lost trials ended (robot: red stuck, orange timeout, blue ball out; line to the ball)",
                  lost);
    cv::putText(img, head, {20, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
    cv::imwrite(path, img);
}

}  // namespace

Rate wilson(int k, int n) {
    Rate r;
    r.n = n;
    r.k = k;
    if (n == 0) return r;
    const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2n = z * z / n;
    const double centre = (p + z2n / 2) / (1 + z2n), half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
    r.p = p;
    r.lo = std::max(0.0, centre - half);
    r.hi = std::min(1.0, centre + half);
    return r;
}

std::vector<Bin> rate_by(const std::vector<TrialRow>& rows, const std::string& column, int bins) {
    double lo = 1e300, hi = -1e300;
    for (const TrialRow& r : rows)
        if (!r.setup_error()) {
            lo = std::min(lo, column_value(r, column));
            hi = std::max(hi, column_value(r, column));
        }
    if (lo > hi) return {};
    if (lo == hi) bins = 1;
    std::vector<Bin> out(static_cast<std::size_t>(bins));
    std::vector<int> k(out.size()), n(out.size());
    for (int i = 0; i < bins; ++i) {
        out[static_cast<std::size_t>(i)].lo = lo + (hi - lo) * i / bins;
        out[static_cast<std::size_t>(i)].hi = lo + (hi - lo) * (i + 1) / bins;
    }
    for (const TrialRow& r : rows) {
        if (r.setup_error()) continue;
        const double v = column_value(r, column);
        const int b = hi > lo ? std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins)) : 0;
        ++n[static_cast<std::size_t>(b)];
        k[static_cast<std::size_t>(b)] += r.goal() ? 1 : 0;
    }
    for (std::size_t i = 0; i < out.size(); ++i) out[i].rate = wilson(k[i], n[i]);
    return out;
}

int plot_main(int argc, char** argv) {
    std::string out_dir = "out/plot";
    const char* config = nullptr;
    const option opts[] = {{"out", required_argument, nullptr, 'o'}, {"config", required_argument, nullptr, 'c'},
                           {"help", no_argument, nullptr, 'h'}, {nullptr, 0, nullptr, 0}};
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, nullptr)) != -1) {
        if (c == 'o') out_dir = optarg;
        else if (c == 'c') config = optarg;
        else {
            std::fprintf(c == 'h' ? stdout : stderr, "usage: experiments plot [--out DIR] [--config FILE] FILE...\n");
            return c == 'h' ? 0 : 2;
        }
    }
    if (optind >= argc) {
        std::fprintf(stderr, "usage: experiments plot [--out DIR] [--config FILE] FILE...\n");
        return 2;
    }
    std::vector<TrialRow> rows;
    std::string err;
    if (!merge_rows(std::vector<std::string>(argv + optind, argv + argc), rows, err)) {
        std::fprintf(stderr, "experiments plot: %s\n", err.c_str());
        return 2;
    }
    fw::Config cfg;  // the field's size: the defaults, or the given configuration's
    if (config && !fw::load_config(config, cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    make_dirs(out_dir);
    conditions_png(rows, out_dir + "/conditions.png");
    time_png(rows, out_dir + "/time_to_goal.png");
    losses_png(rows, cfg.sim.world.field, out_dir + "/losses.png");
    std::printf("plots: %s/conditions.png, %s/time_to_goal.png, %s/losses.png (%zu trials)\n", out_dir.c_str(),
                out_dir.c_str(), out_dir.c_str(), rows.size());
    return 0;
}

}  // namespace expt
