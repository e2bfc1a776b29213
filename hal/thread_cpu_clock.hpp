// A measuring clock that counts only this thread's CPU time (CLOCK_THREAD_CPUTIME_ID): a stage
// timed with it costs what it computes, not the time another process held the CPU. For timing
// reports on the simulated clock on a shared machine; never a schedule clock (it cannot sleep).
#pragma once
#include <ctime>

#include "hal/clock.hpp"

namespace hal {

class ThreadCpuClock final : public Clock {
public:
    Micros now_us() override {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return static_cast<Micros>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
    }
    void sleep_until_us(Micros) override {}  // CPU time cannot be slept to
};

}  // namespace hal
