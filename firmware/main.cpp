// The onboard binary: reads the config, builds the HAL and the blackboard once, then runs the
// cyclic executive until the cycle count is reached or SIGINT/SIGTERM, and prints the stats.
#include <getopt.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware/config.hpp"
#include "firmware/config_paths.hpp"
#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/live_view.hpp"
#include "firmware/onboard.hpp"
#include "firmware/signals.hpp"
#include "hal/clock.hpp"
#include "hal/thread_cpu_clock.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;  // the stop signal's number (firmware/signals.hpp)

void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: soccer [--config FILE [--defaults]] [--cycles N] [--realtime] [--stats] [--status] [--print-config]\n"
                 "  --config FILE   INI configuration (default: built-in defaults)\n"
                 "  --defaults      accept a config file without any key (run on the built-in defaults)\n"
                 "  --cycles N      stop after N cycles (0 = until SIGINT/SIGTERM; simulated: one minute)\n"
                 "  --realtime      real monotonic clock instead of the simulated one\n"
                 "  --stats         print the cycle table before running\n"
                 "  --print-config  print every key with its value and range, then exit\n"
                 "  --status        status lines on stderr every [loop] telemetry_every cycles (17: once a second)\n"
                 "  --timing-report FILE.json  per-stage and loop timing (min/p50/p99/p99.9/max, wake-up\n"
                 "                  latency) as a table at exit and as JSON (tools/timing_plot draws it)\n"
                 "  --fast          simulated clock, cycles back to back (overrides realtime)\n"
                 "  --load cpu|io|mem  run stress-ng beside the firmware (the report says so)\n");
}

// A decimal count in [0, max]: digits only (no sign, spaces or hex), no overflow.
bool parse_count(const char* s, std::int64_t max, std::int64_t& out) {
    if (!*s) return false;
    std::int64_t v = 0;
    for (const char* c = s; *c; ++c) {
        if (*c < '0' || *c > '9') return false;
        const int d = *c - '0';
        if (v > (max - d) / 10) return false;
        v = v * 10 + d;
    }
    out = v;
    return true;
}
constexpr std::int64_t kMaxCycles = 1000000000000LL;  // as [loop] cycles

constexpr int kGoOn = -1;  // parse_options / apply_config: no exit yet, go on

struct Options {
    const char* config_path = nullptr;
    std::int64_t cycles = -1;
    bool realtime = false, show_table = false, print_config = false, print_status = false;
    bool allow_empty = false;  // --defaults
    bool fast = false;
    fw::OnboardOptions onboard;  // --timing-report, --load (firmware/onboard.hpp)
};

// The command line into `o`: kGoOn, or the exit code (0 after --help, 2 for a bad option).
int parse_options(int argc, char** argv, Options& o) {
    const option long_opts[] = {{"config", required_argument, nullptr, 'c'},
                                {"cycles", required_argument, nullptr, 'n'},
                                {"realtime", no_argument, nullptr, 'r'},
                                {"stats", no_argument, nullptr, 's'},
                                {"print-config", no_argument, nullptr, 'p'},
                                {"status", no_argument, nullptr, 'v'},
                                {"help", no_argument, nullptr, 'h'},
                                {"defaults", no_argument, nullptr, 'd'},
                                {"timing-report", required_argument, nullptr, 'T'},
                                {"fast", no_argument, nullptr, 'F'},
                                {"load", required_argument, nullptr, 'L'},
                                {nullptr, 0, nullptr, 0}};
    for (int i = 0; i < argc; ++i) o.onboard.command += std::string(i ? " " : "") + argv[i];
    int opt;
    while ((opt = getopt_long(argc, argv, "c:n:rspvh", long_opts, nullptr)) != -1) {
        switch (opt) {
            case 'c': o.config_path = optarg; break;
            case 'n':
                if (!parse_count(optarg, kMaxCycles, o.cycles)) {
                    std::fprintf(stderr, "soccer: --cycles \"%s\": not an integer in [0, %lld]\n", optarg,
                                 static_cast<long long>(kMaxCycles));
                    return 2;
                }
                break;
            case 'r': o.realtime = true; break;
            case 's': o.show_table = true; break;
            case 'p': o.print_config = true; break;
            case 'v': o.print_status = true; break;
            case 'h': usage(stdout); return 0;
            case 'd': o.allow_empty = true; break;
            case 'T': o.onboard.timing_report = optarg; break;
            case 'F': o.fast = true; break;
            case 'L': o.onboard.load = optarg; break;
            default: usage(stderr); return 2;
        }
    }
    if (optind < argc) {
        std::fprintf(stderr, "soccer: unexpected argument \"%s\"\n", argv[optind]);
        usage(stderr);
        return 2;
    }
    return kGoOn;
}

// The config file (or the defaults) with the command line's overrides: kGoOn, or the exit code
// (0 after --print-config, 2 for a bad file).
int apply_config(const Options& o, fw::Config& cfg) {
    if (o.config_path) {
        std::string err;
        if (!fw::load_config(o.config_path, cfg, err, o.allow_empty)) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return 2;
        }
    }
    if (!o.config_path) fw::absolute_paths(cfg);  // no file: paths are from the current directory
    if (o.print_config) {
        fw::print_config_reference(stdout, cfg);
        return 0;
    }
    if (o.cycles >= 0) cfg.loop.cycles = o.cycles;
    if (o.realtime) cfg.loop.realtime = true;
    if (o.fast) cfg.loop.realtime = false;
    // A simulated run needs an end: one simulated minute unless told otherwise.
    if (!cfg.loop.realtime && cfg.loop.cycles == 0) cfg.loop.cycles = (60000000 + cfg.loop.period_us / 2) / cfg.loop.period_us;
    return kGoOn;
}

void print_cycle_table() {
    std::printf("%-10s %9s %6s %-9s %-24s %s\n", "STAGE", "BUDGET_US", "EVERY", "REQUIRED", "INPUTS", "OUTPUTS");
    for (std::size_t i = 0; i < fw::kCycleStages; ++i) {
        const auto& s = fw::kCycle[i];
        std::printf("%-10s %9u %6u %-9s %-24s %s\n", s.name, s.budget_us, s.rate_divider,
                    s.required ? "yes" : "no", s.inputs, s.outputs);
    }
}

void print_recorder(fw::Firmware& firmware, const hal::log::RecorderCounts& rc) {
    std::printf("recorder: %llu records, %llu dropped (%llu bytes), %u files, %llu bytes written, ring high water %zu%s%s\n",
                static_cast<unsigned long long>(rc.records), static_cast<unsigned long long>(rc.dropped_records),
                static_cast<unsigned long long>(rc.dropped_bytes), rc.files,
                static_cast<unsigned long long>(firmware.recorder().counts().bytes_written), rc.ring_high_water,
                firmware.recorder().error()[0] ? "; " : "", firmware.recorder().error());
}

// The exit lines of the frame source and the base that this run used (one line each).
void print_device_counters(fw::HalSet& hal_set, const fw::Config& cfg) {
    if (const hal::v4l2::V4l2Camera* cam = hal_set.v4l2_camera()) {
        char buf[512];
        std::printf("v4l2: %s\n", cam->format_counters(buf, sizeof buf));
    }
    if (const hal::replay::ReplaySource* rp = hal_set.replay()) {
        const hal::replay::ReplayCounters& c = rp->counters();
        std::printf("replay: %s, delivered %llu, repeated %llu, skipped %llu, read errors %llu%s%s\n",
                    rp->reader().describe().c_str(), static_cast<unsigned long long>(c.delivered),
                    static_cast<unsigned long long>(c.repeated), static_cast<unsigned long long>(c.skipped),
                    static_cast<unsigned long long>(c.read_errors), rp->reader().error()[0] ? ": " : "",
                    rp->reader().error());
    }
    if (const hal::NullBase* nb = hal_set.null_base())
        std::printf("base: none, commands %llu kept (not sent), %llu of them moving, last v=%d mm/s w=%d deg/s\n",
                    static_cast<unsigned long long>(nb->commands()), static_cast<unsigned long long>(nb->moving()),
                    nb->last().trans_mm_s, nb->last().rot_deg_s);
    if (const hal::p2os::P2osDriver* d = hal_set.p2os()) {
        const hal::p2os::DriverCounters& c = d->counters();
        std::printf("p2os: %s at %d baud, connects %llu, link losses %llu (timeout %llu, port lost %llu, resync %llu), "
                    "sips %llu, bad checksums %llu, max bytes per cycle %llu (budget %lld), exit %s\n",
                    hal_set.emulator() ? "emulator" : cfg.robot.port.c_str(), d->baud(),
                    static_cast<unsigned long long>(c.connects), static_cast<unsigned long long>(c.link_loss_total()),
                    static_cast<unsigned long long>(c.link_losses), static_cast<unsigned long long>(c.port_losses),
                    static_cast<unsigned long long>(c.resyncs),
                    static_cast<unsigned long long>(c.sips),
                    static_cast<unsigned long long>(d->rx_counters().bad_checksum),
                    static_cast<unsigned long long>(c.max_tx_bytes_per_call),
                    static_cast<long long>(d->cycle_budget_bytes()),
                    d->done() ? "ENABLE 0 + CLOSE sent" : hal::p2os::link_state_name(d->state()));
    }
}

// The exit lines of a simulated robot and ball (odometry camera, simulated field).
void print_world_state(fw::HalSet& hal_set) {
    if (const hal::hil::OdometryCamera* oc = hal_set.odometry_camera()) {
        const hal::hil::VirtualBallState& b = oc->ball();
        std::printf("sim-odometry: robot at x=%.1f y=%.1f cm theta=%.1f deg in the field; virtual ball at "
                    "x=%.1f y=%.1f cm, held %s, shots %u, goals %u\n",
                    oc->pose().x_cm, oc->pose().y_cm, oc->pose().theta_rad * 180.0 / M_PI, b.x_cm, b.y_cm,
                    b.held ? "yes" : "no", b.releases, b.goals);
    }
    if (hal::sim::World* w = hal_set.world()) {
        const hal::sim::TrueState& t = w->truth();
        const hal::Micros t0 = hal_set.started_us();  // the world starts at the clock's reading
        std::printf("simulated field: %.1f s, goals %u (first at %.1f s), ball held %s, robot %s\n",
                    static_cast<double>(t.t_us - t0) * 1e-6, t.goals,
                    t.first_goal_us >= 0 ? static_cast<double>(t.first_goal_us - t0) * 1e-6 : -1.0,
                    t.ball_held ? "yes" : "no", t.stuck ? "stuck" : "free");
    }
}

// Builds the HAL and the firmware once, runs the cycles and prints the exit lines: the exit code.
int run(const Options& o, const fw::Config& cfg) {
    hal::MonotonicClock real_clock;
    hal::SimClock sim_clock;
    hal::ThreadCpuClock cpu_clock;  // the meter of a timing report on the simulated clock
    hal::Clock& schedule = cfg.loop.realtime ? static_cast<hal::Clock&>(real_clock) : sim_clock;

    std::string budget_err;
    if (!fw::check_capture_budget(cfg, budget_err) || !fw::check_onboard_options(o.onboard, budget_err)) {
        std::fprintf(stderr, "soccer: %s\n", budget_err.c_str());
        return 2;
    }
    static fw::HalSet hal_set;     // static: built once, never rebuilt while cycles run
    static fw::Firmware firmware;
    std::string err;
    static fw::LiveServer live;    // [viewer] socket: opened before any device is touched
    if (cfg.viewer.socket != "off" && !live.open(cfg.viewer.socket.c_str(), err)) {
        std::fprintf(stderr, "soccer: %s\n", err.c_str());
        return 2;
    }
    // Every file (config above, the avoid model here) is read and checked before any device
    // (serial port, camera) is opened: a bad file never reaches the robot.
    if (!firmware.prepare(cfg, err) || !hal_set.init(cfg, schedule.now_us(), err) ||
        !firmware.attach(schedule, fw::timing_meter(cfg, o.onboard, real_clock, cpu_clock), hal_set.camera(),
                         hal_set.base(), err)) {
        std::fprintf(stderr, "soccer: %s\n", err.c_str());
        return 2;
    }
    firmware.blackboard().telemetry.print = o.print_status;
    if (hal::replay::ReplaySource* rp = hal_set.replay()) rp->set_end_flag(&g_stop);  // ends with the recording
    if (live.is_open()) {
        live.attach(firmware.executive());
        firmware.blackboard().live = &live;
    }
    if (o.show_table) print_cycle_table();

    fw::install_stop_signals(&g_stop);
    static fw::Onboard onboard;  // real-time set-up and the software watchdog (real clock only)
    if (!onboard.start(cfg, o.onboard, hal_set, firmware, stderr, err)) {
        std::fprintf(stderr, "soccer: %s\n", err.c_str());
        return 2;
    }
    std::printf("soccer: %s clock, period %lld us, %lld cycles\n", cfg.loop.realtime ? "real" : "simulated",
                static_cast<long long>(cfg.loop.period_us), static_cast<long long>(cfg.loop.cycles));
    if (firmware.recorder().active()) std::printf("soccer: recording to %s\n", firmware.recorder().path());
    firmware.run(static_cast<std::uint64_t>(cfg.loop.cycles), &g_stop);
    onboard.finish();
    const hal::log::RecorderCounts rc = firmware.recorder().counts();
    const bool recorded = firmware.recorder().active();
    firmware.stop();
    if (g_stop) std::printf("soccer: %s: safe state, stopping\n", fw::stop_signal_name(g_stop));
    hal_set.shutdown(schedule, 500000);
    fw::print_stats(firmware.executive(), stdout);
    if (recorded) print_recorder(firmware, rc);
    if (!onboard.report(stdout, firmware, err)) {
        std::fprintf(stderr, "soccer: %s\n", err.c_str());
        return 2;
    }
    print_device_counters(hal_set, cfg);
    print_world_state(hal_set);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    static char stderr_buf[4096];  // status lines: line-buffered, and no allocation at the first one
    std::setvbuf(stderr, stderr_buf, _IOLBF, sizeof stderr_buf);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // start-up and exit lines reach a pipe / the journal as they happen
    Options opt;
    int rc = parse_options(argc, argv, opt);
    if (rc != kGoOn) return rc;
    fw::Config cfg;
    rc = apply_config(opt, cfg);
    if (rc != kGoOn) return rc;
    return run(opt, cfg);
}
