// What the onboard binary adds around the loop: on the real clock the real-time set-up ([rt])
// and the software watchdog re-armed after every cycle with the robot link's descriptor; on any
// clock the timing recorder (--timing-report) and its load generator (--load); and the exit
// report's lines for all of them (and for stale base reports).
#pragma once
#include <cstdio>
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
    const TimingRecorder& timing() const { return timing_; }

private:
    static void after_cycle(void* self);

    HalSet* hal_ = nullptr;
    const Config* cfg_ = nullptr;
    OnboardOptions opt_;
    Watchdog watchdog_;
    LoadGenerator load_;
    std::string load_command_;
    TimingRecorder timing_;
    RtStatus rt_;
    bool realtime_ = false, watchdog_on_ = false, timing_on_ = false;
    double wall_start_s_ = 0, wall_s_ = 0;
};

}  // namespace fw
