// The firmware assembled: config -> HAL instances -> blackboard -> executive. Everything is built
// in init(); after it returns, running cycles allocates nothing.
#pragma once
#include <csignal>
#include <string>

#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"

namespace fw {

class Firmware {
public:
    // schedule decides when cycles start; meter measures stage times (the same clock for real
    // runs; the real clock under a simulated schedule). Returns false with a message on error.
    bool init(const Config& cfg, hal::Clock& schedule, hal::Clock& meter, std::string& error);
    void run(std::uint64_t cycles, const volatile std::sig_atomic_t* stop);
    // Motors to zero; called on exit and by the executive on any required-stage fault.
    void stop();

    Executive<Blackboard>& executive() { return *ex_; }
    Blackboard& blackboard() { return bb_; }

private:
    Config cfg_;
    Blackboard bb_;
    alignas(Executive<Blackboard>) unsigned char ex_storage_[sizeof(Executive<Blackboard>)];
    Executive<Blackboard>* ex_ = nullptr;
};

}  // namespace fw
