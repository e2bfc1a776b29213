// Real-time set-up of the onboard process, once, before the first cycle (as cyclictest does):
// CPU affinity, mlockall, SCHED_FIFO at a configured priority, a touched stack. Whatever is not
// permitted is said once, plainly, and the run goes on without it.
#pragma once
#include <cstdint>
#include <cstdio>

namespace fw {

struct RtConfig {
    std::int32_t priority = 80;  // SCHED_FIFO priority 1..99; 0 = stay SCHED_OTHER
    std::int32_t cpu = -1;       // pin the process to this CPU; -1 = any
    bool lock_memory = true;     // mlockall(MCL_CURRENT | MCL_FUTURE)
    std::int32_t watchdog_periods = 3;  // software watchdog: stop the motors after this many
                                        // periods without a completed cycle; 0 = off
};

// What the set-up achieved (for the exit report and the timing report).
struct RtStatus {
    bool fifo = false;      // running SCHED_FIFO
    int priority = 0;
    bool locked = false;    // memory locked
    int cpu = -1;           // pinned CPU, -1 = not pinned
};

// Applies cfg; writes one line per refusal to log. Never fails the run.
RtStatus realtime_setup(const RtConfig& cfg, std::FILE* log);
// "SCHED_FIFO 80, memory locked, CPU 1" / "SCHED_OTHER, memory not locked, any CPU".
const char* describe(const RtStatus& s, char* buf, std::size_t n);

}  // namespace fw
