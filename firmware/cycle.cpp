// The firmware's stages: thin adapters from the blackboard to the vision, behaviour and HAL code.
#include "firmware/cycle.hpp"

#include <cstdio>

namespace fw {

StageResult stage_telemetry(Blackboard& bb) {
    bb.telemetry.t_us = bb.clock->now_us();
    ++bb.telemetry.lines;
    if (bb.telemetry.print)
        std::printf("t=%.3f s\n", static_cast<double>(bb.telemetry.t_us) * 1e-6);
    return StageResult::ok;
}

void safe_state(Blackboard&) {}

}  // namespace fw
