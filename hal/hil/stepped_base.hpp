// Robot base for the serial rehearsals and hardware in the loop: wraps the P2OS driver (any
// hal::RobotBase), steps an in-process emulator around every call, keeps the driver's call order
// (poll, then command) whatever order the caller uses, and remembers the newest BaseState.
#pragma once
#include <cstdint>

#include "hal/robot_base.hpp"

namespace hal::p2os {
class PioneerEmulator;
}

namespace hal::hil {

class SteppedBase final : public RobotBase {
public:
    // inner and emulator (may be null: real hardware) must outlive this object.
    SteppedBase(RobotBase& inner, hal::p2os::PioneerEmulator* emulator)
        : inner_(inner), emu_(emulator) {}

    // Steps the emulator, polls the inner base (its link state machine runs in poll), commands
    // it, then steps the emulator again so the robot side takes the command in the same cycle.
    BaseStatus command(const BaseCommand& cmd, Micros now_us) override;
    BaseStatus poll(BaseState& out, Micros now_us) override;
    void stop(Micros now_us) override;

    // Steps the emulator and polls the inner base without commanding it: for a camera that wants
    // the freshest odometry, and for the shutdown loop.
    BaseStatus refresh(Micros now_us);
    // Newest state any call above read (odometry keeps its last value while the link is down).
    const BaseState& latest() const { return state_; }
    BaseStatus last_status() const { return status_; }
    std::uint64_t polls() const { return polls_; }

private:
    void step_emulator(Micros now_us);

    RobotBase& inner_;
    hal::p2os::PioneerEmulator* emu_;
    BaseState state_;
    BaseStatus status_ = BaseStatus::link_down;
    std::uint64_t polls_ = 0;
};

}  // namespace hal::hil
