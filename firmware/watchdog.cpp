// Software watchdog: timer_create(CLOCK_MONOTONIC, SIGEV_SIGNAL) re-armed every cycle; the
// handler only reads lock-free atomics, calls write(2) and bumps counters.
#include "firmware/watchdog.hpp"

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "hal/p2os/codec.hpp"

namespace fw {
namespace {

std::uint8_t g_stop[Watchdog::kMaxStopBytes];
std::size_t g_stop_len = 0;
std::atomic<int> g_fd{-1};
std::atomic<bool> g_tripped{false};  // this stall already counted
// When the current arming expires (CLOCK_MONOTONIC us): an expiry signal still pending from
// before the last kick arrives early and is ignored, so a cycle that just completed is not
// followed by a stray stop.
std::atomic<std::int64_t> g_expires_us{0};
std::atomic<std::uint64_t> g_trips{0}, g_writes{0}, g_write_failures{0}, g_no_link{0};
std::atomic<std::int64_t> g_last_trip_us{-1};
timer_t g_timer{};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<std::uint64_t>::is_always_lock_free &&
                  std::atomic<std::int64_t>::is_always_lock_free,
              "the handler needs lock-free atomics");

int watchdog_signal() { return SIGRTMIN + 3; }

std::int64_t monotonic_us() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void on_expiry(int, siginfo_t*, void*) {
    const int saved = errno;
    const std::int64_t now = monotonic_us();
    if (now < g_expires_us.load(std::memory_order_relaxed)) {
        errno = saved;
        return;
    }
    if (!g_tripped.exchange(true, std::memory_order_relaxed)) {
        g_trips.fetch_add(1, std::memory_order_relaxed);
        g_last_trip_us.store(now, std::memory_order_relaxed);
    }
    const int fd = g_fd.load(std::memory_order_relaxed);
    if (fd < 0) {
        g_no_link.fetch_add(1, std::memory_order_relaxed);
    } else {
        const ssize_t n = ::write(fd, g_stop, g_stop_len);
        if (n == static_cast<ssize_t>(g_stop_len))
            g_writes.fetch_add(1, std::memory_order_relaxed);
        else
            g_write_failures.fetch_add(1, std::memory_order_relaxed);
    }
    errno = saved;
}

timespec to_timespec(hal::Micros us) {
    timespec ts;
    ts.tv_sec = static_cast<time_t>(us / 1000000);
    ts.tv_nsec = static_cast<long>((us % 1000000) * 1000);
    return ts;
}

}  // namespace

std::size_t Watchdog::stop_bytes(std::uint8_t* out, std::size_t cap) {
    const std::size_t a = hal::p2os::encode_int(out, cap, hal::p2os::kVel, 0);
    if (a == 0) return 0;
    const std::size_t b = hal::p2os::encode_int(out + a, cap - a, hal::p2os::kRVel, 0);
    return b ? a + b : 0;
}

bool Watchdog::start(hal::Micros period_us, int periods, std::string& error) {
    stop();
    if (period_us <= 0 || periods <= 0) {
        error = "watchdog: period and periods must be positive";
        return false;
    }
    g_stop_len = stop_bytes(g_stop, sizeof g_stop);
    g_trips = 0;
    g_writes = 0;
    g_write_failures = 0;
    g_no_link = 0;
    g_last_trip_us = -1;
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = on_expiry;
    sa.sa_flags = SA_SIGINFO | SA_RESTART;
    sigemptyset(&sa.sa_mask);
    if (sigaction(watchdog_signal(), &sa, nullptr) != 0) {
        error = std::string("watchdog: sigaction: ") + std::strerror(errno);
        return false;
    }
    sigevent sev;
    std::memset(&sev, 0, sizeof sev);
    sev.sigev_notify = SIGEV_SIGNAL;
    sev.sigev_signo = watchdog_signal();
    if (timer_create(CLOCK_MONOTONIC, &sev, &g_timer) != 0) {
        error = std::string("watchdog: timer_create: ") + std::strerror(errno);
        return false;
    }
    period_us_ = period_us;
    periods_ = periods;
    running_ = true;
    kick(-1);
    return true;
}

void Watchdog::kick(int link_fd) {
    if (!running_) return;
    g_fd.store(link_fd, std::memory_order_relaxed);
    g_expires_us.store(monotonic_us() + period_us_ * periods_ - 1000, std::memory_order_relaxed);
    g_tripped.store(false, std::memory_order_relaxed);
    itimerspec its;
    its.it_value = to_timespec(period_us_ * periods_);
    its.it_interval = to_timespec(period_us_);  // while stalled: the stop again every period
    timer_settime(g_timer, 0, &its, nullptr);
}

void Watchdog::stop() {
    if (!running_) return;
    running_ = false;
    g_fd.store(-1, std::memory_order_relaxed);
    timer_delete(g_timer);
}

WatchdogCounts Watchdog::counts() const {
    WatchdogCounts c;
    c.trips = g_trips.load();
    c.stop_writes = g_writes.load();
    c.write_failures = g_write_failures.load();
    c.no_link = g_no_link.load();
    c.last_trip_us = g_last_trip_us.load();
    return c;
}

}  // namespace fw
