// The one injectable time source: integer microseconds, a monotonic real clock and a simulated one.
#pragma once
#include <cstdint>

namespace hal {

using Micros = std::int64_t;  // every time in the firmware is integer microseconds

class Clock {
public:
    virtual ~Clock() = default;
    virtual Micros now_us() = 0;
    // Sleeps until the absolute time t (returns at once when t is past).
    virtual void sleep_until_us(Micros t) = 0;
};

// CLOCK_MONOTONIC, absolute-deadline sleeps with clock_nanosleep(TIMER_ABSTIME).
class MonotonicClock final : public Clock {
public:
    Micros now_us() override;
    void sleep_until_us(Micros t) override;
};

// Simulated time: sleeping jumps straight to the deadline, so a simulated run goes as fast as
// the CPU allows and is deterministic. Tests advance it to model stage costs.
class SimClock final : public Clock {
public:
    explicit SimClock(Micros start = 0) : t_(start) {}
    Micros now_us() override { return t_; }
    void sleep_until_us(Micros t) override {
        if (t > t_) t_ = t;
    }
    void advance_us(Micros dt) { t_ += dt; }
    void set_us(Micros t) { t_ = t; }

private:
    Micros t_;
};

}  // namespace hal
