// Builds the firmware from its config: vision pipeline, avoid tree, controller, executive.
#include "firmware/firmware.hpp"

#include <new>

#include "behaviors/line_schema.hpp"

namespace fw {

bool Firmware::init(const Config& cfg, hal::Clock& schedule, hal::Clock& meter, hal::FrameSource& camera,
                    hal::RobotBase& base, std::string& error) {
    return prepare(cfg, error) && attach(schedule, meter, camera, base, error);
}

bool Firmware::prepare(const Config& cfg, std::string& error) {
    prepared_ = false;
    cfg_ = cfg;
    cfg_.apply_camera_model();
    const char* verr = nullptr;
    if (!bb_.vision.init(cfg_.vision, &verr)) {
        error = std::string("vision: ") + (verr ? verr : "cannot initialise");
        return false;
    }
    if (!bb_.avoid_tree.load(cfg_.behaviors.avoid_model.c_str(), behaviors::line_feature_schema(), error))
        return false;
    if (!bb_.controller.init(cfg_.behaviors.params, bb_.avoid_tree, error)) {
        error = "behaviors: " + error;
        return false;
    }
    prepared_ = true;
    return true;
}

bool Firmware::attach(hal::Clock& schedule, hal::Clock& meter, hal::FrameSource& camera, hal::RobotBase& base,
                      std::string& error) {
    if (!prepared_) {
        error = "internal: attach() before a successful prepare()";
        return false;
    }
    bb_.clock = &schedule;
    bb_.camera = &camera;
    bb_.base = &base;
    bb_.percept = vision::Percept{};
    bb_.command = behaviors::MotionCommand{};
    bb_.base_state = hal::BaseState{};  // a re-init must not see the last run's odometry
    bb_.faults = FaultCounts{};
    bb_.telemetry = Telemetry{};
    bb_.telemetry.every = cfg_.loop.telemetry_every;
    bb_.capture_status = hal::CaptureStatus::ok;
    bb_.base_status = hal::BaseStatus::ok;
    bb_.recorder = nullptr;
    bb_.stale_base.set_timeout_us(cfg_.robot.stale_timeout_us);
    bb_.stale_base.reset();
    recorder_.close();  // a re-init ends the last run's log

    if (ex_) ex_->~Executive<Blackboard>();
    ex_ = new (ex_storage_) Executive<Blackboard>(kCycle, kCycleStages, cfg_.loop.period_us, schedule, meter,
                                                  safe_state);
    if (!ex_->valid()) {
        error = "invalid cycle table or period";
        return false;
    }
    bb_.executive = ex_;
    if (cfg_.recorder.enabled) {
        if (!recorder_.init(cfg_, *ex_, kCycle, kCycleStages, schedule, meter, error)) return false;
        bb_.recorder = &recorder_;
    }
    return true;
}

void Firmware::run(std::uint64_t cycles, const volatile std::sig_atomic_t* stop) {
    if (!hook_) {
        ex_->run(bb_, cycles, stop);
        return;
    }
    for (std::uint64_t i = 0; cycles == 0 || i < cycles; ++i) {
        if (stop && *stop) break;
        ex_->run_cycle(bb_);
        hook_(hook_arg_);
    }
}

void Firmware::stop() {
    if (ex_)
        ex_->enter_safe_state(bb_);
    else
        safe_state(bb_);
    recorder_.close();
}

}  // namespace fw
