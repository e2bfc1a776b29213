// The software watchdog of the onboard loop (the flight computer's failsafe): a POSIX timer on
// CLOCK_MONOTONIC that every completed cycle re-arms to N periods ahead. When it expires the loop
// is stuck (a stage blocked in a driver, a page fault storm, a priority inversion): its signal
// handler writes a stop that was encoded at start-up (P2OS VEL 0 + RVEL 0) straight to the robot
// link with write(2), and again every period while the stall lasts. Nothing else happens in the
// handler (async-signal-safe: one write, counter stores); the loop resumes by itself when the
// stall ends and its next command replaces the stop.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/clock.hpp"

namespace fw {

struct WatchdogCounts {
    std::uint64_t trips = 0;         // stalls detected (expiries after a completed cycle)
    std::uint64_t stop_writes = 0;   // stops written whole to the link
    std::uint64_t write_failures = 0;  // write(2) failed or was short (the link was down, full)
    std::uint64_t no_link = 0;       // expiries with no link to write to (simulated base)
    std::int64_t last_trip_us = -1;  // CLOCK_MONOTONIC time of the last trip's first expiry
};

class Watchdog {
public:
    static constexpr std::size_t kMaxStopBytes = 32;

    // Creates the timer (signal SIGRTMIN + 3, SA_RESTART) and encodes the stop. One watchdog per
    // process. false with a message when the timer cannot be created.
    bool start(hal::Micros period_us, int periods, std::string& error);
    // A cycle completed: the next expiry is `periods` periods from now. link_fd: where the stop
    // goes (-1: nowhere, e.g. the link is down or the base is simulated).
    void kick(int link_fd);
    // Disarms and deletes the timer (the handler stays installed but has nothing to do).
    void stop();
    bool running() const { return running_; }

    WatchdogCounts counts() const;
    // The stop as written (for tests: VEL 0 then RVEL 0).
    static std::size_t stop_bytes(std::uint8_t* out, std::size_t cap);

    ~Watchdog() { stop(); }

private:
    bool running_ = false;
    hal::Micros period_us_ = 0;
    int periods_ = 0;
};

}  // namespace fw
