// What the onboard binary adds around the loop: on the real clock the real-time set-up ([rt])
// and the software watchdog re-armed after every cycle with the robot link's descriptor; on any
// clock the timing recorder (--timing-report) and its load generator (--load); and the exit
// report's lines for all of them (and for stale base reports).
#pragma once
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/load.hpp"
#include "firmware/rt_setup.hpp"
#include "firmware/timing_report.hpp"
#include "firmware/watchdog.hpp"

namespace fw {

struct OnboardOptions {
    const char* timing_report = nullptr;  // JSON path; null: no report
    std::string load;                     // "", "cpu", "io", "mem"
    std::string command;                  // the command line, for the report
};

// The clock that measures stage durations: wall time (what deadlines see), except for a timing
// report on the simulated clock, which counts the loop thread's CPU time so that a shared
// machine's other processes do not show up as stage cost.
hal::Clock& timing_meter(const Config& cfg, const OnboardOptions& opt, hal::Clock& wall, hal::Clock& thread_cpu);

// Capture may not block the loop past its budget on any source: the grabber's longest wait for a
// frame ([camera] poll_timeout_ms) plus 1 ms for the copy and conversion must fit the capture
// stage's budget (firmware/cycle.hpp); a source that stalls is then a timeout, not a stalled
// executive. false with a message naming the key. (The simulated sources compute, never wait.)
bool check_capture_budget(const Config& cfg, std::string& error);
// --load is a known kind and the --timing-report file can be written (checked before any device
// opens). false with a message.
bool check_onboard_options(const OnboardOptions& opt, std::string& error);

class Onboard {
public:
    // Load generator first (it must not inherit real-time scheduling), then on the real clock the
    // real-time set-up (messages to log) and the watchdog ([rt] watchdog_periods > 0); the
    // recorder attached; one hook into firmware's run() for both. hal and firmware must outlive
    // this object. false: error says why (no stress-ng, no timer); nothing is left running.
    bool start(const Config& cfg, const OnboardOptions& opt, HalSet& hal, Firmware& firmware, std::FILE* log,
               std::string& error);
    // After the last cycle: disarms the watchdog, stops the load, notes the wall time.
    void finish();
    // "rt:", "watchdog:" and stale-report lines; with --timing-report the table, and the JSON
    // written (false with a message when it cannot be).
    bool report(std::FILE* out, const Firmware& firmware, std::string& error) const;
    const Watchdog& watchdog() const { return watchdog_; }
    const RtStatus& rt() const { return rt_; }
    const TimingRecorder* timing() const { return timing_.get(); }

private:
    static void after_cycle(void* self);

    HalSet* hal_ = nullptr;
    const Config* cfg_ = nullptr;
    OnboardOptions opt_;
    Watchdog watchdog_;
    LoadGenerator load_;
    std::string load_command_;
    // ~330 KB of histograms: made at start-up only for --timing-report, not in every binary's .bss.
    std::unique_ptr<TimingRecorder> timing_;
    RtStatus rt_;
    bool realtime_ = false, watchdog_on_ = false, timing_on_ = false;
    double wall_start_s_ = 0, wall_s_ = 0;
};

}  // namespace fw
