// The firmware's blackboard (every struct the stages pass, owned here, allocated once) and the
// cycle table: stage, budget, rate, inputs, outputs.
#pragma once
#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/executive.hpp"

namespace fw {

struct Telemetry {
    Micros t_us = 0;
    std::uint64_t lines = 0;
    bool print = false;  // print a status line each time the stage runs
};

struct Blackboard {
    hal::Clock* clock = nullptr;  // the schedule clock: stages stamp their outputs with it
    Telemetry telemetry;
};

StageResult stage_telemetry(Blackboard& bb);
void safe_state(Blackboard& bb);

// The cycle, in order. Budgets add up to well under the 58,824 us period (see docs/architecture.md).
inline constexpr Stage<Blackboard> kCycle[] = {
    // name        function          budget_us  every  required  inputs                outputs
    {"telemetry", stage_telemetry, 500, 17, false, "stats", "log line"},
};
inline constexpr std::size_t kCycleStages = sizeof(kCycle) / sizeof(kCycle[0]);

}  // namespace fw
