// Stale base reports: the link says it is up but what it reports has stopped advancing, either
// the report time repeats (the same SIP handed out again and again) or the odometry stands still
// while the wheels are reported turning. Either, for longer than a timeout, is a fault of the
// base (the safe state), counted; fresh reports end it by themselves.
#pragma once
#include <cstdint>

#include "hal/robot_base.hpp"

namespace fw {

class StaleBase {
public:
    void set_timeout_us(hal::Micros t) { timeout_us_ = t; }
    void reset() { *this = StaleBase{timeout_us_}; }
    // Looks at the state actuate just polled; true while it is stale (past the timeout).
    bool update(const hal::BaseState& s, hal::Micros now_us);
    std::uint64_t episodes() const { return episodes_; }  // times it became stale
    bool stale() const { return stale_; }

    StaleBase() = default;

private:
    explicit StaleBase(hal::Micros timeout) : timeout_us_(timeout) {}

    hal::Micros timeout_us_ = 1000000;
    bool have_ = false;
    hal::Micros report_t_us_ = 0;     // newest report time seen
    hal::Micros report_since_us_ = 0; // when that report time first appeared
    double x_mm_ = 0, y_mm_ = 0, th_ = 0;
    hal::Micros pose_since_us_ = 0;   // when the odometry last changed (or the wheels stopped)
    bool stale_ = false;
    std::uint64_t episodes_ = 0;
};

}  // namespace fw
