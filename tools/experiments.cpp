// The thesis's experiments (section 4.3, Table 4.3) re-run in the simulated field: the 20 thesis
// configurations (default; `make run`) or N random ones, in parallel processes, with a Table
// 4.3-style report, a trajectory PNG per trial, a summary PNG and one closing summary line.
#include <getopt.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "firmware/conditions.hpp"
#include "firmware/config.hpp"
#include "firmware/trial.hpp"
#include "hal/sim/cells.hpp"

namespace {

using behaviors::Behaviour;
constexpr int kB = static_cast<int>(Behaviour::count);

struct Options {
    const char* config = "config/soccer.ini";
    int random_n = 0;
    std::uint64_t seed = 1;
    fw::ConditionRanges cond;  // per-trial camera and base conditions (firmware/conditions.hpp)
    int jobs = 2;
    std::string out_dir = "out/run";
    bool pictures = true;
    bool progress = true;
    int render_scale = 0;  // 0: the config's (1: a ray per capture pixel)
    int only = 0;        // run just this trial of the set (1-based)
    bool trace = false;
    bool touches = false;  // list every lost avoiding situation (where and doing what)
};

void usage(std::FILE* f) {
    std::fprintf(f,
                 "usage: experiments [--thesis | --random N] [--seed S] [--gain LO:HI] [--noise LO:HI]\n"
                 "                   [--latency-ms LO:HI] [--blur[=P]] [--slip LO:HI] [-j JOBS] [--config FILE] [--out DIR] [--no-pictures]\n"
                 "                   [--no-progress] [--only K] [--trace] [--touches] [--render-scale S]\n"
                 "  --thesis        the thesis's 20 configurations (default)\n"
                 "  --random N      N random (ball cell, robot cell, orientation) configurations\n"
                 "  --gain LO:HI    lighting gain drawn uniformly per trial (default 1:1)\n"
                 "  --noise LO:HI   sensor read noise sigma in 8-bit units, drawn per trial (default: the config's)\n"
                 "  --latency-ms LO:HI  frame latency, drawn per trial (default: the config's)\n"
                 "  --blur[=P]      motion blur in the simulated camera, on in a share P of the trials (default 1)\n"
                 "  --slip LO:HI    wheel slip fraction sigma, drawn per trial (default: the config's)\n"
                 "                  (conditions are drawn from each trial's own seed: they depend only on\n"
                 "                  the trial's index and --seed)\n"
                 "  -j JOBS         parallel processes (default 2)\n"
                 "  --render-scale S  1: a ray per capture pixel (default); 2: a ray per 2x2 block, ~4x cheaper\n"
                 "  --only K        run only trial K of the set (same seed as in the whole set)\n"
                 "  --trace         one line per cycle on stderr: truth, percept, command (use with --only)\n"
                 "  --touches       list every avoiding situation lost: time, the part that touched, the\n"
                 "                  winning behaviour and its command, the robot's pose\n");
}

// splitmix64: a small, well-mixed deterministic source for the random configurations.
std::uint64_t mix(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
double uniform(std::uint64_t& s) { return static_cast<double>(mix(s) >> 11) * (1.0 / 9007199254740992.0); }

std::vector<fw::TrialSpec> make_specs(const Options& o) {
    std::vector<fw::TrialSpec> v;
    std::uint64_t s = o.seed;
    const int n = o.random_n > 0 ? o.random_n : hal::sim::kThesisTrialCount;
    for (int i = 0; i < n; ++i) {
        fw::TrialSpec t;
        t.index = i + 1;
        if (o.random_n > 0) {
            t.triplet.ball_cell = 1 + static_cast<int>(mix(s) % 24);
            t.triplet.robot_cell = 1 + static_cast<int>(mix(s) % 9);
            t.triplet.orientation = 1 + static_cast<int>(mix(s) % 4);
        } else {
            t.triplet = hal::sim::kThesisTrials[i];
        }
        t.seed = o.seed * 1000003ull + static_cast<std::uint64_t>(i) + 1;
        (void)uniform(s);  // the gain was drawn here once: kept, so the configurations stay the same
        fw::draw_conditions(o.cond, t);
        t.trace = o.trace;
        t.render_scale = o.render_scale;
        if (o.only == 0 || o.only == i + 1) v.push_back(t);
    }
    return v;
}

const cv::Scalar kColour[kB] = {
    {128, 128, 128},  // none
    {200, 120, 40},   // finding ball: blue-ish
    {40, 160, 40},    // approaching ball: green
    {200, 40, 200},   // finding goal: magenta
    {220, 200, 0},    // approaching goal: cyan
    {0, 0, 230},      // shooting: red
    {0, 200, 255},    // avoiding: yellow
};
const char* kShort[kB] = {"none", "find ball", "appr ball", "find goal", "appr goal", "shooting", "avoiding"};

constexpr int kScale = 4, kMargin = 40;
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

bool parse_range(const char* s, double& lo, double& hi) {
    char* end = nullptr;
    lo = std::strtod(s, &end);
    if (end == s) return false;
    if (*end == '\0') {
        hi = lo;
        return lo > 0;
    }
    if (*end != ':') return false;
    const char* b = end + 1;
    hi = std::strtod(b, &end);
    return end != b && *end == '\0' && lo > 0 && hi >= lo;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const option opts[] = {{"thesis", no_argument, nullptr, 't'},      {"random", required_argument, nullptr, 'r'},
                           {"seed", required_argument, nullptr, 's'},  {"gain", required_argument, nullptr, 'g'},
                           {"noise", required_argument, nullptr, 'n'}, {"latency-ms", required_argument, nullptr, 'l'},
                           {"blur", optional_argument, nullptr, 'B'},  {"slip", required_argument, nullptr, 'S'},
                           {"jobs", required_argument, nullptr, 'j'},  {"config", required_argument, nullptr, 'c'},
                           {"out", required_argument, nullptr, 'o'},   {"no-pictures", no_argument, nullptr, 'P'},
                           {"no-progress", no_argument, nullptr, 'Q'},
                           {"only", required_argument, nullptr, 'O'},  {"render-scale", required_argument, nullptr, 'R'},  {"trace", no_argument, nullptr, 'T'}, {"touches", no_argument, nullptr, 'W'}, {"help", no_argument, nullptr, 'h'},
                           {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "j:h", opts, nullptr)) != -1) {
        char* end = nullptr;
        switch (c) {
            case 't': o.random_n = 0; break;
            case 'r':
                o.random_n = static_cast<int>(std::strtol(optarg, &end, 10));
                if (*end || o.random_n < 1) { std::fprintf(stderr, "experiments: --random \"%s\": need N >= 1\n", optarg); return 2; }
                break;
            case 's':
                o.seed = std::strtoull(optarg, &end, 10);
                if (*end) { std::fprintf(stderr, "experiments: --seed \"%s\": not an integer\n", optarg); return 2; }
                break;
            case 'g':
                if (!parse_range(optarg, o.cond.gain.lo, o.cond.gain.hi)) { std::fprintf(stderr, "experiments: --gain \"%s\": need LO:HI > 0\n", optarg); return 2; }
                break;
            case 'n':
                if (!fw::parse_condition_range(optarg, 0, o.cond.noise_dn)) { std::fprintf(stderr, "experiments: --noise \"%s\": need LO:HI >= 0\n", optarg); return 2; }
                break;
            case 'l':
                if (!fw::parse_condition_range(optarg, 0, o.cond.latency_ms)) { std::fprintf(stderr, "experiments: --latency-ms \"%s\": need LO:HI >= 0\n", optarg); return 2; }
                break;
            case 'B':
                o.cond.blur_fraction = optarg ? std::strtod(optarg, &end) : 1.0;
                if ((optarg && *end) || o.cond.blur_fraction < 0 || o.cond.blur_fraction > 1) { std::fprintf(stderr, "experiments: --blur=\"%s\": need 0 <= P <= 1\n", optarg); return 2; }
                break;
            case 'S':
                if (!fw::parse_condition_range(optarg, 0, o.cond.slip_sigma) || o.cond.slip_sigma.hi > 1) { std::fprintf(stderr, "experiments: --slip \"%s\": need 0 <= LO:HI <= 1\n", optarg); return 2; }
                break;
            case 'j':
                o.jobs = static_cast<int>(std::strtol(optarg, &end, 10));
                if (*end || o.jobs < 1 || o.jobs > 64) { std::fprintf(stderr, "experiments: -j \"%s\": need 1..64\n", optarg); return 2; }
                break;
            case 'c': o.config = optarg; break;
            case 'o': o.out_dir = optarg; break;
            case 'P': o.pictures = false; break;
            case 'Q': o.progress = false; break;
            case 'O':
                o.only = static_cast<int>(std::strtol(optarg, &end, 10));
                if (*end || o.only < 1) { std::fprintf(stderr, "experiments: --only \"%s\": need K >= 1\n", optarg); return 2; }
                break;
            case 'T': o.trace = true; break;
            case 'W': o.touches = true; break;
            case 'R':
                o.render_scale = static_cast<int>(std::strtol(optarg, &end, 10));
                if (*end || (o.render_scale != 1 && o.render_scale != 2)) { std::fprintf(stderr, "experiments: --render-scale \"%s\": need 1 or 2\n", optarg); return 2; }
                break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    fw::Config cfg;
    std::string err;
    if (!fw::load_config(o.config, cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (!cfg.robot.simulated()) {
        std::fprintf(stderr, "experiments: %s: [robot] port must be sim\n", o.config);
        return 2;
    }
    if (o.pictures) {
        std::string acc;
        for (std::size_t i = 0; i <= o.out_dir.size(); ++i)
            if (i == o.out_dir.size() || o.out_dir[i] == '/') {
                acc = o.out_dir.substr(0, i);
                if (!acc.empty()) mkdir(acc.c_str(), 0755);
            }
    }
    const std::vector<fw::TrialSpec> specs = make_specs(o);
    const int n = static_cast<int>(specs.size());
    const int jobs = std::min(o.jobs, n);
    std::vector<fw::TrialResult> results(static_cast<std::size_t>(n));
    const auto t0 = std::chrono::steady_clock::now();

    // Workers take the next trial from a shared counter (so a long trial does not hold the others
    // up); each result goes back whole over the worker's pipe.
    int* next_trial = static_cast<int*>(mmap(nullptr, sizeof(int), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    if (next_trial == MAP_FAILED) { std::perror("experiments: mmap"); return 1; }
    *next_trial = 0;
    std::vector<int> fds;
    std::vector<pid_t> pids;
    for (int w = 0; w < jobs; ++w) {
        int p[2];
        if (pipe(p) != 0) { std::perror("experiments: pipe"); return 1; }
        const pid_t pid = fork();
        if (pid < 0) { std::perror("experiments: fork"); return 1; }
        if (pid == 0) {
            close(p[0]);
            auto r = std::make_unique<fw::TrialResult>();
            for (int i = __atomic_fetch_add(next_trial, 1, __ATOMIC_RELAXED); i < n;
                 i = __atomic_fetch_add(next_trial, 1, __ATOMIC_RELAXED)) {
                fw::run_trial(cfg, specs[static_cast<std::size_t>(i)], *r);
                if (o.pictures && r->outcome != fw::Outcome::setup_error) {
                    char name[64];
                    std::snprintf(name, sizeof name, "/trial_%03d.png", r->spec.index);
                    trajectory_png(*r, cfg.sim.world.field, o.out_dir + name);
                }
                const char* b = reinterpret_cast<const char*>(r.get());
                std::size_t left = sizeof(fw::TrialResult);
                while (left) {
                    const ssize_t k = write(p[1], b, left);
                    if (k <= 0) _exit(1);
                    b += k;
                    left -= static_cast<std::size_t>(k);
                }
            }
            close(p[1]);
            _exit(0);
        }
        close(p[1]);
        fds.push_back(p[0]);
        pids.push_back(pid);
    }
    // Read whichever worker has output (poll), so a worker is never held up by a slower one.
    struct Inbox {
        std::unique_ptr<fw::TrialResult> r = std::make_unique<fw::TrialResult>();
        std::size_t got = 0;  // bytes of the current result read so far
        bool open = true;     // the worker has not closed its pipe yet
    };
    std::vector<Inbox> inbox(static_cast<std::size_t>(jobs));
    int done = 0;
    while (done < n) {
        std::vector<pollfd> pfds;
        bool any_open = false;
        for (const Inbox& in : inbox) any_open = any_open || in.open;
        if (!any_open) { std::fprintf(stderr, "experiments: workers ended with %d of %d trials\n", done, n); return 1; }
        std::vector<int> who;
        for (int w = 0; w < jobs; ++w)
            if (inbox[static_cast<std::size_t>(w)].open) {
                pfds.push_back(pollfd{fds[static_cast<std::size_t>(w)], POLLIN, 0});
                who.push_back(w);
            }
        if (poll(pfds.data(), pfds.size(), -1) < 0) {
            if (errno == EINTR) continue;
            std::perror("experiments: poll");
            return 1;
        }
        for (std::size_t k = 0; k < pfds.size(); ++k) {
            if (!(pfds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const int w = who[k];
            Inbox& in = inbox[static_cast<std::size_t>(w)];
            char* b = reinterpret_cast<char*>(in.r.get());
            const ssize_t got = read(pfds[k].fd, b + in.got, sizeof(fw::TrialResult) - in.got);
            if (got == 0 && in.got == 0) {  // finished: no more trials for it
                in.open = false;
                continue;
            }
            if (got <= 0) { std::fprintf(stderr, "experiments: worker %d died\n", w); return 1; }
            in.got += static_cast<std::size_t>(got);
            if (in.got < sizeof(fw::TrialResult)) continue;
            // The result's slot: its spec's place in this run (with --only that is not index - 1).
            int slot = -1;
            for (int i = 0; i < n && slot < 0; ++i)
                if (specs[static_cast<std::size_t>(i)].index == in.r->spec.index) slot = i;
            if (slot < 0) { std::fprintf(stderr, "experiments: worker %d sent trial %d\n", w, in.r->spec.index); return 1; }
            results[static_cast<std::size_t>(slot)] = *in.r;
            in.got = 0;
            ++done;
            if (o.progress) {
                const int width = 40, fill = done * width / n;
                std::fprintf(stderr, "\r[%.*s%*s] %d/%d", fill, "########################################", width - fill, "", done, n);
            }
        }
    }
    if (o.progress) std::fprintf(stderr, "\n");
    for (pid_t pid : pids) waitpid(pid, nullptr, 0);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    char conditions[320];
    fw::describe_conditions(o.cond, cfg, conditions, sizeof conditions);
    std::printf("%s\n", conditions);
    // Table 4.3, redone.
    std::printf("%-5s %-11s %9s %9s %9s %9s %8s %8s %8s  %s\n", "trial", "config", "find_ball", "appr_ball", "find_goal",
                "appr_goal", "shooting", "avoiding", "duration", "outcome");
    double tot[kB] = {}, total_s = 0, goal_s = 0;
    int goals = 0, situations = 0, avoided = 0, corners = 0, regains = 0, errors = 0;
    std::uint64_t tree_manoeuvres = 0, stall_manoeuvres = 0;
    int never_turned = 0;
    int ball_situations = 0, ball_avoided = 0, placed = 0;  // lost trials in which the robot never turned 10 degrees
    for (const fw::TrialResult& r : results) {
        if (r.outcome == fw::Outcome::setup_error) {
            std::printf("%-5d setup error: %s\n", r.spec.index, r.error);
            ++errors;
            continue;
        }
        char conf[32];
        std::snprintf(conf, sizeof conf, "(%d,%d,%d)", r.spec.triplet.ball_cell, r.spec.triplet.robot_cell,
                      r.spec.triplet.orientation);
        std::printf("%-5d %-11s", r.spec.index, conf);
        for (int b = 1; b < kB; ++b) {
            if (r.behaviour_s[b] > 0)
                std::printf(" %9.1f", r.behaviour_s[b]);
            else
                std::printf(" %9s", "-");
            tot[b] += r.behaviour_s[b];
        }
        std::printf(" %8.1f  %s\n", r.duration_s, fw::outcome_name(r.outcome));
        total_s += r.duration_s;
        if (r.outcome != fw::Outcome::goal && r.max_turn_deg < 10) ++never_turned;
        if (r.outcome == fw::Outcome::goal) {
            ++goals;
            goal_s += r.duration_s;
        }
        situations += r.avoid_situations;
        tree_manoeuvres += r.avoid_triggers;
        stall_manoeuvres += r.stall_escapes;
        avoided += r.avoided;
        ball_situations += r.ball_situations;
        ball_avoided += r.ball_avoided;
        placed += r.placed_against_wall ? 1 : 0;
        if (r.corner) {
            ++corners;
            if (r.regained) ++regains;
        }
    }
    std::printf("%-17s", "totals");
    for (int b = 1; b < kB; ++b) std::printf(" %9.1f", tot[b]);
    std::printf(" %8.1f\n", total_s);
    std::printf("%-17s", "share");
    for (int b = 1; b < kB; ++b) std::printf(" %8.1f%%", total_s > 0 ? 100.0 * tot[b] / total_s : 0.0);
    std::printf("\n\n");
    const int ran = n - errors;
    const double rate = ran ? 100.0 * goals / ran : 0.0;
    const double mean_goal = goals ? goal_s / goals : 0.0;
    std::printf("goals %d of %d (%.1f%%), mean %.2f s per goal; thesis: 18 of 20 (90%%), 35.11 s per goal\n", goals, ran,
                rate, mean_goal);
    std::printf("avoiding situations %d, avoided %d; thesis: 10 of 12 (front within 10 cm of a wall, the ball not at the fork)\n",
                situations, avoided);
    std::printf("  with the ball at the fork (a ball at a wall) %d, left without touching %d; trials placed against a wall %d\n",
                ball_situations, ball_avoided, placed);
    std::printf("corner trials %d, ball regained %d; thesis: 4 of 5\n", corners, regains);
    std::printf("lost trials in which the robot never turned 10 deg from its start heading: %d\n", never_turned);
    std::printf("avoid manoeuvres: %llu started by the tree, %llu by the stall rules\n",
                static_cast<unsigned long long>(tree_manoeuvres), static_cast<unsigned long long>(stall_manoeuvres));
    if (o.touches) {
        static const char* kPart[4] = {"left bumper", "right bumper", "left tip", "right tip"};
        std::printf("\ntouches (lost avoiding situations): trial config t_s opened_s part kind winner trans rot escape robot(x y deg) ball(x y) map-clearance walls(seen+inferred) via\n");
        int dropped = 0;
        for (const fw::TrialResult& r : results) {
            dropped += r.touches_dropped;
            for (int i = 0; i < r.touch_n; ++i) {
                const fw::Touch& k = r.touches[i];
                std::printf("touch %4d (%d,%d,%d) %6.1f %6.1f %-12s %-4s %-16s %5d %4d %d  %6.1f %6.1f %6.1f  %6.1f %6.1f  %6.1f %d+%d %d\n",
                            r.spec.index, r.spec.triplet.ball_cell, r.spec.triplet.robot_cell, r.spec.triplet.orientation,
                            static_cast<double>(k.t_s), static_cast<double>(k.opened_s), kPart[k.part & 3],
                            k.kind ? "ball" : "wall", behaviors::behaviour_name(k.active), k.trans_mm_s, k.rot_deg_s,
                            k.escape ? 1 : 0, static_cast<double>(k.robot_x_cm), static_cast<double>(k.robot_y_cm),
                            static_cast<double>(k.robot_theta_rad) * 180 / M_PI, static_cast<double>(k.ball_x_cm),
                            static_cast<double>(k.ball_y_cm),
                            static_cast<double>(k.map_clear_cm < 1e8f ? k.map_clear_cm : -99.0f), k.walls, k.inferred, k.via);
            }
        }
        if (dropped) std::printf("touches beyond the per-trial capacity (%d), not listed: %d\n", fw::TrialResult::kMaxTouches, dropped);
    }
    fw::print_lost_conditions(stdout, results.data(), n, cfg);
    if (o.pictures) std::printf("pictures: %s/trial_NNN.png, %s/summary.png\n", o.out_dir.c_str(), o.out_dir.c_str());
    if (o.pictures) summary_png(results, o.out_dir + "/summary.png");
    std::printf("simulated %.1f s in %.2f s wall clock with %d processes\n", total_s, wall_s, jobs);
    std::printf("bench: run.realtime_factor %.1f x\n", wall_s > 0 ? total_s / wall_s : 0.0);
    std::printf("run: %d trials, %d goals (%.0f%%), mean %.1f s per goal, avoid %d/%d, corner %d/%d\n", ran, goals, rate,
                mean_goal, avoided, situations, regains, corners);
    return errors ? 1 : 0;
}
