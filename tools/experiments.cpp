// The thesis's experiments (section 4.3, Table 4.3) re-run in the simulated field: the 20 thesis
// configurations (default; `make run`) or N random ones, in parallel processes, with a Table
// 4.3-style report, a trajectory PNG per trial, a summary PNG and one closing summary line.
#include <getopt.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "firmware/conditions.hpp"
#include "firmware/config.hpp"
#include "firmware/trial.hpp"
#include "firmware/version.hpp"
#include "hal/sim/cells.hpp"
#include "tools/expt/pictures.hpp"
#include "tools/expt/plot.hpp"
#include "tools/expt/pool.hpp"
#include "tools/expt/report.hpp"
#include "tools/expt/results.hpp"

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
    int shard_k = 0, shard_n = 1;  // --shard K/N: only the trials at 0-based positions i with i % N == K
    const char* results = nullptr;  // --results FILE: one row per trial
    expt::Format results_format = expt::Format::csv;
    const char* record = nullptr;  // flight-recorder log directory (with --only)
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
                 "                  winning behaviour and its command, the robot's pose\n"
                 "  --record DIR    with --only K: the flight recorder's log of that trial in DIR, the\n"
                 "                  ground truth in it each cycle (read it with logtool, docs/recorder.md)\n"
                 "  --shard K/N     run only trials 1+K, 1+K+N, 1+K+2N, ... (0 <= K < N), each exactly as in\n"
                 "                  the whole run; merge the shards' --results files with `experiments report`\n"
                 "  --results FILE  write one row per trial to FILE (CSV with a header row)\n"
                 "  --results-format csv|jsonl   jsonl: one JSON object per line\n"
                 "\n"
                 "       experiments report FILE...          the report and run: line of merged result files\n"
                 "       experiments plot [--out DIR] FILE...  PNG summaries of result files (docs/experiments.md)\n");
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
        t.record_dir = o.record;
        t.render_scale = o.render_scale;
        if ((o.only == 0 || o.only == i + 1) && i % o.shard_n == o.shard_k) v.push_back(t);
    }
    return v;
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

// What makes this run's rows comparable with another's: build, configuration text, sweep.
expt::SweepId sweep_id(const Options& o, const fw::Config& cfg) {
    expt::SweepId id;
    id.version = fw::firmware_version();
    char* text = nullptr;
    std::size_t len = 0;
    if (std::FILE* m = open_memstream(&text, &len)) {
        fw::print_config_reference(m, cfg);
        std::fclose(m);
        id.config_hash = expt::fnv1a_hex(std::string(text, len));
        std::free(text);
    }
    char s[512];
    const fw::ConditionRanges& c = o.cond;
    std::snprintf(s, sizeof s,
                  "%s seed=%llu gain=%.17g:%.17g noise=%.17g:%.17g latency_ms=%.17g:%.17g blur=%.17g slip=%.17g:%.17g "
                  "render_scale=%d",
                  o.random_n > 0 ? ("random=" + std::to_string(o.random_n)).c_str() : "thesis",
                  static_cast<unsigned long long>(o.seed), c.gain.lo, c.gain.hi, c.noise_dn.lo, c.noise_dn.hi,
                  c.latency_ms.lo, c.latency_ms.hi, c.blur_fraction, c.slip_sigma.lo, c.slip_sigma.hi, o.render_scale);
    id.sweep = s;
    char conditions[320];
    fw::describe_conditions(o.cond, cfg, conditions, sizeof conditions);
    id.conditions = conditions;
    id.trials = o.random_n > 0 ? o.random_n : hal::sim::kThesisTrialCount;
    return id;
}

// experiments report FILE...: the report of merged result files, as one run prints it.
int report_main(int argc, char** argv) {
    if (argc < 1 || std::strcmp(argv[0], "--help") == 0 || std::strcmp(argv[0], "-h") == 0) {
        std::fprintf(argc < 1 ? stderr : stdout, "usage: experiments report FILE...\n");
        return argc < 1 ? 2 : 0;
    }
    std::vector<std::string> paths(argv, argv + argc);
    std::vector<expt::TrialRow> rows;
    std::string err;
    if (!expt::merge_rows(paths, rows, err)) {
        std::fprintf(stderr, "experiments report: %s\n", err.c_str());
        return 2;
    }
    const int whole = rows.front().id.trials;
    if (static_cast<int>(rows.size()) != whole)
        std::fprintf(stderr, "experiments report: %zu of the sweep's %d trials present (a shard missing?)\n", rows.size(),
                     whole);
    expt::print_report(stdout, rows);
    expt::print_lost_conditions(stdout, rows);
    std::printf("merged %zu rows from %d file(s); sweep: %s; config %s; build %s\n", rows.size(), argc,
                rows.front().id.sweep.c_str(), rows.front().id.config_hash.c_str(), rows.front().id.version.c_str());
    expt::print_run_line(stdout, rows);
    return expt::totals(rows).errors ? 1 : 0;
}

int run_main(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "report") == 0) return report_main(argc - 2, argv + 2);
    if (argc > 1 && std::strcmp(argv[1], "plot") == 0) return expt::plot_main(argc - 1, argv + 1);
    return run_main(argc, argv);
}

namespace {

// One option of the run (not -h) into o; false after printing why it is refused (its value, or
// the usage for an unknown option).
bool apply_option(int c, Options& o) {
    char* end = nullptr;
    switch (c) {
        case 't': o.random_n = 0; break;
        case 'r':
            o.random_n = static_cast<int>(std::strtol(optarg, &end, 10));
            if (*end || o.random_n < 1) { std::fprintf(stderr, "experiments: --random \"%s\": need N >= 1\n", optarg); return false; }
            break;
        case 's':
            o.seed = std::strtoull(optarg, &end, 10);
            if (*end) { std::fprintf(stderr, "experiments: --seed \"%s\": not an integer\n", optarg); return false; }
            break;
        case 'g':
            if (!parse_range(optarg, o.cond.gain.lo, o.cond.gain.hi)) { std::fprintf(stderr, "experiments: --gain \"%s\": need LO:HI > 0\n", optarg); return false; }
            break;
        case 'n':
            if (!fw::parse_condition_range(optarg, 0, o.cond.noise_dn)) { std::fprintf(stderr, "experiments: --noise \"%s\": need LO:HI >= 0\n", optarg); return false; }
            break;
        case 'l':
            if (!fw::parse_condition_range(optarg, 0, o.cond.latency_ms)) { std::fprintf(stderr, "experiments: --latency-ms \"%s\": need LO:HI >= 0\n", optarg); return false; }
            break;
        case 'B':
            o.cond.blur_fraction = optarg ? std::strtod(optarg, &end) : 1.0;
            if ((optarg && *end) || o.cond.blur_fraction < 0 || o.cond.blur_fraction > 1) { std::fprintf(stderr, "experiments: --blur=\"%s\": need 0 <= P <= 1\n", optarg); return false; }
            break;
        case 'S':
            if (!fw::parse_condition_range(optarg, 0, o.cond.slip_sigma) || o.cond.slip_sigma.hi > 1) { std::fprintf(stderr, "experiments: --slip \"%s\": need 0 <= LO:HI <= 1\n", optarg); return false; }
            break;
        case 'j':
            o.jobs = static_cast<int>(std::strtol(optarg, &end, 10));
            if (*end || o.jobs < 1 || o.jobs > 64) { std::fprintf(stderr, "experiments: -j \"%s\": need 1..64\n", optarg); return false; }
            break;
        case 'c': o.config = optarg; break;
        case 'o': o.out_dir = optarg; break;
        case 'P': o.pictures = false; break;
        case 'Q': o.progress = false; break;
        case 'O':
            o.only = static_cast<int>(std::strtol(optarg, &end, 10));
            if (*end || o.only < 1) { std::fprintf(stderr, "experiments: --only \"%s\": need K >= 1\n", optarg); return false; }
            break;
        case 'T': o.trace = true; break;
        case 'W': o.touches = true; break;
        case 'D': o.record = optarg; break;
        case 'R':
            o.render_scale = static_cast<int>(std::strtol(optarg, &end, 10));
            if (*end || (o.render_scale != 1 && o.render_scale != 2)) { std::fprintf(stderr, "experiments: --render-scale \"%s\": need 1 or 2\n", optarg); return false; }
            break;
        case 'K':
            if (std::sscanf(optarg, "%d/%d", &o.shard_k, &o.shard_n) != 2 || o.shard_n < 1 || o.shard_k < 0 ||
                o.shard_k >= o.shard_n || std::strchr(optarg, '/') != std::strrchr(optarg, '/') ||
                std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) != optarg) {
                std::fprintf(stderr, "experiments: --shard \"%s\": need K/N with 0 <= K < N\n", optarg);
                return false;
            }
            break;
        case 'F': o.results = optarg; break;
        case 'X':
            if (!expt::parse_format(optarg, o.results_format)) {
                std::fprintf(stderr, "experiments: --results-format \"%s\": need csv or jsonl\n", optarg);
                return false;
            }
            break;
        default: usage(stderr); return false;  // an unknown option or a missing value
    }
    return true;
}

// The command line into o: -1 to go on, else the exit code (0 after --help, 2 for a bad option).
int parse_args(int argc, char** argv, Options& o) {
    const option opts[] = {{"thesis", no_argument, nullptr, 't'},      {"random", required_argument, nullptr, 'r'},
                           {"seed", required_argument, nullptr, 's'},  {"gain", required_argument, nullptr, 'g'},
                           {"noise", required_argument, nullptr, 'n'}, {"latency-ms", required_argument, nullptr, 'l'},
                           {"blur", optional_argument, nullptr, 'B'},  {"slip", required_argument, nullptr, 'S'},
                           {"jobs", required_argument, nullptr, 'j'},  {"config", required_argument, nullptr, 'c'},
                           {"out", required_argument, nullptr, 'o'},   {"no-pictures", no_argument, nullptr, 'P'},
                           {"no-progress", no_argument, nullptr, 'Q'},
                           {"only", required_argument, nullptr, 'O'},  {"render-scale", required_argument, nullptr, 'R'},  {"trace", no_argument, nullptr, 'T'}, {"touches", no_argument, nullptr, 'W'}, {"record", required_argument, nullptr, 'D'}, {"help", no_argument, nullptr, 'h'},
                           {"shard", required_argument, nullptr, 'K'}, {"results", required_argument, nullptr, 'F'},
                           {"results-format", required_argument, nullptr, 'X'},
                           {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "j:h", opts, nullptr)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return 0;
        }
        if (!apply_option(c, o)) return 2;
    }
    if (o.record && o.only == 0) {
        std::fprintf(stderr, "experiments: --record needs --only K (one trial's log)\n");
        return 2;
    }
    return -1;
}

// The configuration the run plays with: read, and a simulated robot.
bool load_sim_config(const Options& o, fw::Config& cfg) {
    std::string err;
    if (!fw::load_config(o.config, cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return false;
    }
    if (!cfg.robot.simulated()) {
        std::fprintf(stderr, "experiments: %s: [robot] port must be sim\n", o.config);
        return false;
    }
    return true;
}

// --results FILE: the header and one row per trial; false (and why) when it cannot be written.
bool write_results(std::FILE* f, const Options& o, const std::vector<expt::TrialRow>& rows) {
    expt::write_header(f, o.results_format);
    for (const expt::TrialRow& r : rows) expt::write_row(f, o.results_format, r);
    if (std::fclose(f) != 0) {
        std::fprintf(stderr, "experiments: --results %s: %s\n", o.results, std::strerror(errno));
        return false;
    }
    return true;
}

// --touches: every lost avoiding situation, where and doing what.
void print_touches(const std::vector<fw::TrialResult>& results) {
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

// The lines after the report: pictures, results, wall clock and the realtime factor, run:.
void print_closing(const Options& o, const std::vector<fw::TrialResult>& results,
                   const std::vector<expt::TrialRow>& rows, double wall_s, int jobs) {
    const expt::Totals tt = expt::totals(rows);
    if (o.pictures) std::printf("pictures: %s/trial_NNN.png, %s/summary.png\n", o.out_dir.c_str(), o.out_dir.c_str());
    if (o.pictures) expt::summary_png(results, o.out_dir + "/summary.png");
    if (o.results) std::printf("results: %s (%zu rows)\n", o.results, rows.size());
    std::printf("simulated %.1f s in %.2f s wall clock with %d processes\n", tt.total_s, wall_s, jobs);
    std::printf("bench: run.realtime_factor %.1f x\n", wall_s > 0 ? tt.total_s / wall_s : 0.0);
    expt::print_run_line(stdout, rows);
}

int run_main(int argc, char** argv) {
    Options o;
    const int parsed = parse_args(argc, argv, o);
    if (parsed >= 0) return parsed;
    fw::Config cfg;
    if (!load_sim_config(o, cfg)) return 2;
    if (o.pictures) expt::make_dirs(o.out_dir);
    if (o.only && o.shard_n > 1) {
        std::fprintf(stderr, "experiments: --only and --shard do not go together\n");
        return 2;
    }
    std::FILE* results_file = nullptr;
    if (o.results) {
        results_file = std::fopen(o.results, "w");
        if (!results_file) {
            std::fprintf(stderr, "experiments: --results %s: %s\n", o.results, std::strerror(errno));
            return 2;
        }
    }
    const std::vector<fw::TrialSpec> specs = make_specs(o);
    const int n = static_cast<int>(specs.size());
    const int jobs = std::max(1, std::min(o.jobs, n));
    std::vector<fw::TrialResult> results;
    const auto t0 = std::chrono::steady_clock::now();
    const hal::sim::FieldConfig field = cfg.sim.world.field;
    const auto pictures = [&](const fw::TrialResult& r) {
        if (!o.pictures || r.outcome == fw::Outcome::setup_error) return;
        char name[64];
        std::snprintf(name, sizeof name, "/trial_%03d.png", r.spec.index);
        expt::trajectory_png(r, field, o.out_dir + name);
    };
    std::string err_pool;
    if (!expt::run_pool(cfg, specs, jobs, o.progress, pictures, results, err_pool)) {
        std::fprintf(stderr, "experiments: %s\n", err_pool.c_str());
        return 1;
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const expt::SweepId id = sweep_id(o, cfg);
    std::vector<expt::TrialRow> rows;
    for (const fw::TrialResult& r : results) rows.push_back(expt::row_from_result(r, cfg, id));
    if (results_file && !write_results(results_file, o, rows)) return 1;
    // Table 4.3, redone.
    expt::print_report(stdout, rows);
    if (o.touches) print_touches(results);
    expt::print_lost_conditions(stdout, rows);
    print_closing(o, results, rows, wall_s, jobs);
    return expt::totals(rows).errors ? 1 : 0;
}

}  // namespace
