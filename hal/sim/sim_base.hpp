// Simulated Pioneer base over the World: P2OS-style setpoints in, SIP-style odometry and stall
// flags out at the report period, with the same latency, clamping and watchdog as the robot.
#pragma once
#include "hal/robot_base.hpp"
#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"

namespace hal::sim {

class SimBase final : public RobotBase {
public:
    SimBase(World& world, const BaseSimConfig& cfg);

    // Advances the world to now_us; the setpoint (clamped to the P2OS maxima) acts after the
    // world's command latency.
    BaseStatus command(const BaseCommand& cmd, Micros now_us) override;
    // Advances the world to now_us; reports the state of the newest report instant (a multiple
    // of report_period_us) at or before now_us.
    BaseStatus poll(BaseState& out, Micros now_us) override;
    // Zero setpoint, through the same link (so with the same latency).
    void stop(Micros now_us) override;

private:
    World& world_;
    BaseSimConfig cfg_;
};

}  // namespace hal::sim
