// The firmware assembled: config -> vision, behaviours, the avoid model -> blackboard ->
// executive over a frame source and a robot base. Everything is built in init(); after it
// returns, running cycles allocates nothing.
#pragma once
#include <csignal>
#include <string>

#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/executive.hpp"
#include "firmware/recorder.hpp"

namespace fw {

class Firmware {
public:
    // schedule decides when cycles start; meter measures stage times (the same clock for real
    // runs; the real clock under a simulated schedule). camera and base must outlive the
    // firmware. Returns false with "FILE:LINE: message" or a plain message on error. May be
    // called again to start afresh (a new trial).
    bool init(const Config& cfg, hal::Clock& schedule, hal::Clock& meter, hal::FrameSource& camera,
              hal::RobotBase& base, std::string& error);
    // init() in its two halves, for start-up: prepare() reads and checks every file the config
    // names (the avoid model) and builds vision and the controller, touching no device, so the
    // onboard binary can stop on a bad file before any HAL device is opened; attach() then wires
    // the clocks and the HAL and builds the executive (after a successful prepare() only).
    bool prepare(const Config& cfg, std::string& error);
    bool attach(hal::Clock& schedule, hal::Clock& meter, hal::FrameSource& camera, hal::RobotBase& base,
                std::string& error);
    void run(std::uint64_t cycles, const volatile std::sig_atomic_t* stop);
    void run_cycle() { ex_->run_cycle(bb_); }
    // Called by run() after every completed cycle (the software watchdog's re-arm, a timing
    // report's sampler); null: none. Must not allocate.
    void set_cycle_hook(void (*hook)(void*), void* arg) {
        hook_ = hook;
        hook_arg_ = arg;
    }
    // Motors to zero and the flight recorder closed (drained, end record); called on exit.
    void stop();

    Executive<Blackboard>& executive() { return *ex_; }
    const Executive<Blackboard>& executive() const { return *ex_; }
    Blackboard& blackboard() { return bb_; }
    const Blackboard& blackboard() const { return bb_; }
    const Config& config() const { return cfg_; }
    FlightRecorder& recorder() { return recorder_; }  // active() only with [recorder] enabled

private:
    Config cfg_;
    Blackboard bb_;
    alignas(Executive<Blackboard>) unsigned char ex_storage_[sizeof(Executive<Blackboard>)];
    Executive<Blackboard>* ex_ = nullptr;
    bool prepared_ = false;
    FlightRecorder recorder_;
    void (*hook_)(void*) = nullptr;
    void* hook_arg_ = nullptr;
};

}  // namespace fw
