// Real-time set-up: affinity first (so pages are touched on the CPU that runs the loop), then
// memory lock, then the scheduler, then the stack pre-fault.
#include "firmware/rt_setup.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace fw {

RtStatus realtime_setup(const RtConfig& cfg, std::FILE* log) {
    RtStatus st;
    if (cfg.cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cfg.cpu, &set);
        if (sched_setaffinity(0, sizeof set, &set) == 0)
            st.cpu = cfg.cpu;
        else
            std::fprintf(log, "soccer: [rt] cpu = %d not permitted (%s): running on any CPU\n", cfg.cpu,
                         std::strerror(errno));
    }
    if (cfg.lock_memory) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
            st.locked = true;
        else
            std::fprintf(log, "soccer: [rt] lock_memory: mlockall not permitted (%s): pages may fault in the loop\n",
                         std::strerror(errno));
    }
    if (cfg.priority > 0) {
        sched_param sp{};
        sp.sched_priority = cfg.priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
            st.fifo = true;
            st.priority = cfg.priority;
        } else {
            std::fprintf(log, "soccer: [rt] priority = %d: SCHED_FIFO not permitted (%s): running SCHED_OTHER\n",
                         cfg.priority, std::strerror(errno));
        }
    }
    volatile unsigned char stack[64 * 1024];
    for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
    return st;
}

const char* describe(const RtStatus& s, char* buf, std::size_t n) {
    char cpu[24];
    if (s.cpu >= 0)
        std::snprintf(cpu, sizeof cpu, "CPU %d", s.cpu);
    else
        std::snprintf(cpu, sizeof cpu, "any CPU");
    if (s.fifo)
        std::snprintf(buf, n, "SCHED_FIFO %d, memory %slocked, %s", s.priority, s.locked ? "" : "not ", cpu);
    else
        std::snprintf(buf, n, "SCHED_OTHER, memory %slocked, %s", s.locked ? "" : "not ", cpu);
    return buf;
}

}  // namespace fw
