// Real-time clock backend: CLOCK_MONOTONIC with absolute sleeps (no drift, retried on EINTR).
#include "hal/clock.hpp"

#include <cerrno>
#include <ctime>

namespace hal {

Micros MonotonicClock::now_us() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<Micros>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void MonotonicClock::sleep_until_us(Micros t) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t / 1000000);
    ts.tv_nsec = static_cast<long>((t % 1000000) * 1000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace hal
