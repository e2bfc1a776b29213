// Real-time set-up, watchdog and timing recorder wiring, and their exit report.
#include "firmware/onboard.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>

namespace fw {
namespace {
double wall_now_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
const char* camera_name(CameraSource s) {
    switch (s) {
        case CameraSource::sim: return "sim";
        case CameraSource::sim_odometry: return "sim-odometry";
        case CameraSource::v4l2: return "v4l2";
        case CameraSource::replay: return "replay";
    }
    return "?";
}
}  // namespace

bool check_onboard_options(const OnboardOptions& opt, std::string& error) {
    if (!opt.load.empty() && !LoadGenerator::valid_kind(opt.load)) {
        error = "--load \"" + opt.load + "\": not one of cpu, io, mem";
        return false;
    }
    if (opt.timing_report) {  // a long run must not find out at its end that it cannot write
        std::FILE* f = std::fopen(opt.timing_report, "w");
        if (!f) {
            error = std::string(opt.timing_report) + ": cannot write: " + std::strerror(errno);
            return false;
        }
        std::fclose(f);
    }
    return true;
}

hal::Clock& timing_meter(const Config& cfg, const OnboardOptions& opt, hal::Clock& wall, hal::Clock& thread_cpu) {
    return opt.timing_report && !cfg.loop.realtime ? thread_cpu : wall;
}

bool check_capture_budget(const Config& cfg, std::string& error) {
    std::uint32_t budget = 0;
    for (const Stage<Blackboard>& s : kCycle)
        if (std::strcmp(s.name, "capture") == 0) budget = s.budget_us;
    const std::int64_t worst_us = static_cast<std::int64_t>(cfg.camera.poll_timeout_ms) * 1000 + 1000;
    if (cfg.camera.source != CameraSource::v4l2 || worst_us <= budget) return true;
    error = "[camera] poll_timeout_ms = " + std::to_string(cfg.camera.poll_timeout_ms) +
            ": waiting that long for a frame (plus ~1 ms to convert it) exceeds the capture stage's budget of " +
            std::to_string(budget) + " us; at most " + std::to_string((budget - 1000) / 1000) +
            " (a late frame is a timeout, the next cycle takes the newest)";
    return false;
}

bool Onboard::start(const Config& cfg, const OnboardOptions& opt, HalSet& hal, Firmware& firmware, std::FILE* log,
                    std::string& error) {
    hal_ = &hal;
    cfg_ = &cfg;
    opt_ = opt;
    if (!opt.load.empty()) {
        if (!load_.start(opt.load, error)) return false;
        load_command_ = load_.command();
    }
    realtime_ = cfg.loop.realtime;
    if (realtime_) {
        rt_ = realtime_setup(cfg.rt, log);
        if (cfg.rt.watchdog_periods > 0) {
            if (!watchdog_.start(cfg.loop.period_us, cfg.rt.watchdog_periods, error)) {
                load_.stop();
                return false;
            }
            watchdog_on_ = true;
        }
    }
    if (opt.timing_report) {
        timing_ = std::make_unique<TimingRecorder>();
        timing_->attach(firmware.executive());
        timing_on_ = true;
    }
    if (watchdog_on_ || timing_on_) firmware.set_cycle_hook(&Onboard::after_cycle, this);
    if (watchdog_on_) after_cycle(this);
    wall_start_s_ = wall_now_s();
    return true;
}

void Onboard::after_cycle(void* self) {
    Onboard& o = *static_cast<Onboard*>(self);
    if (o.watchdog_on_) {
        const hal::p2os::P2osDriver* d = o.hal_ ? o.hal_->p2os() : nullptr;
        o.watchdog_.kick(d ? d->link_fd() : -1);
    }
    if (o.timing_on_) o.timing_->sample();
}

void Onboard::finish() {
    watchdog_.stop();
    load_.stop();
    wall_s_ = wall_now_s() - wall_start_s_;
}

bool Onboard::report(std::FILE* out, const Firmware& firmware, std::string& error) const {
    char buf[96];
    if (realtime_) std::fprintf(out, "rt: %s\n", describe(rt_, buf, sizeof buf));
    if (watchdog_on_) {
        const WatchdogCounts c = watchdog_.counts();
        std::fprintf(out, "watchdog: trips %llu, stops written %llu, write failures %llu, without a link %llu\n",
                     static_cast<unsigned long long>(c.trips), static_cast<unsigned long long>(c.stop_writes),
                     static_cast<unsigned long long>(c.write_failures), static_cast<unsigned long long>(c.no_link));
    }
    const Blackboard& bb = firmware.blackboard();
    if (bb.faults.base_stale > 0)
        std::fprintf(out, "base: stale reports %llu episodes, %llu cycles refused\n",
                     static_cast<unsigned long long>(bb.stale_base.episodes()),
                     static_cast<unsigned long long>(bb.faults.base_stale));
    if (!timing_on_) return true;
    TimingMeta m;
    m.clock = realtime_ ? "real" : "simulated (back to back; stage times are the loop thread's CPU time)";
    m.load = opt_.load.empty() ? "none" : opt_.load;
    m.load_command = load_command_;
    m.camera = camera_name(cfg_->camera.source);
    m.robot = cfg_->robot.port;
    m.rt = realtime_ ? describe(rt_, buf, sizeof buf) : "simulated clock (no real-time set-up)";
    read_cpu_info(m.cpu_model, m.cpus);
    m.wall_s = wall_s_;
    m.command = opt_.command;
    timing_->print_table(out, m);
    if (!timing_->write_json(opt_.timing_report, m, error)) return false;
    std::fprintf(out, "timing report: %s (draw it: tools/timing_plot %s OUT.png)\n", opt_.timing_report,
                 opt_.timing_report);
    return true;
}

}  // namespace fw
