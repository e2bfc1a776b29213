// Builds the firmware from its config: picks the HAL implementations and wires the blackboard.
#include "firmware/firmware.hpp"

#include <new>

namespace fw {

bool Firmware::init(const Config& cfg, hal::Clock& schedule, hal::Clock& meter, std::string& error) {
    cfg_ = cfg;
    bb_.clock = &schedule;
    ex_ = new (ex_storage_) Executive<Blackboard>(kCycle, kCycleStages, cfg.loop.period_us, schedule,
                                                  meter, safe_state);
    if (!ex_->valid()) {
        error = "invalid cycle table or period";
        return false;
    }
    return true;
}

void Firmware::run(std::uint64_t cycles, const volatile std::sig_atomic_t* stop) { ex_->run(bb_, cycles, stop); }

void Firmware::stop() {
    if (ex_) ex_->enter_safe_state(bb_);
}

}  // namespace fw
