// [robot] port=none: no base at all (a replay on the bench, a camera test). Commands are kept
// and counted, never sent; the state reports no link and no odometry, so the behaviours run
// without odometry as they do before a real base connects.
#pragma once
#include <cstdint>

#include "hal/robot_base.hpp"

namespace hal {

class NullBase final : public RobotBase {
public:
    BaseStatus command(const BaseCommand& cmd, Micros now_us) override;
    BaseStatus poll(BaseState& out, Micros now_us) override;
    void stop(Micros now_us) override;

    const BaseCommand& last() const { return last_; }  // the newest command "sent"
    Micros last_us() const { return last_us_; }
    std::uint64_t commands() const { return commands_; }
    std::uint64_t moving() const { return moving_; }   // commands that were not zero
    std::uint64_t stops() const { return stops_; }

private:
    BaseCommand last_;
    Micros last_us_ = 0;
    std::uint64_t commands_ = 0, moving_ = 0, stops_ = 0;
};

}  // namespace hal
