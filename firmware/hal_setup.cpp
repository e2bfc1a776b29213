// HAL selection from the config: [robot] port=sim (default) or a serial device; [camera] source.
#include "firmware/hal_setup.hpp"

#include <stdexcept>

namespace fw {

bool HalSet::init(const Config& cfg_in, hal::Micros now_us, std::string& error) {
    Config cfg = cfg_in;
    cfg.apply_camera_model();
    char buf[256];
    if (const char* e = hal::sim::check_config(cfg.sim, buf, sizeof buf)) {
        error = std::string("[sim]: ") + e;
        return false;
    }
    if (cfg.robot.simulated()) {
        try {
            world_ = std::make_unique<hal::sim::World>(cfg.sim.world);
            world_->reset(cfg.sim.world.seed, now_us);
            sim_camera_ = std::make_unique<hal::sim::SimCamera>(*world_, cfg.sim.camera);
            sim_base_ = std::make_unique<hal::sim::SimBase>(*world_, cfg.sim.base);
        } catch (const std::exception& ex) {
            error = std::string("simulated field: ") + ex.what();
            return false;
        }
        camera_ = sim_camera_.get();
        base_ = sim_base_.get();
        return true;
    }
    // A real Pioneer needs a camera that follows it, and this build's only camera source is the
    // simulated field's, which shows where the simulated robot is: refuse rather than drive a
    // real robot on pictures of another one.
    error = "[robot] port=" + cfg.robot.port +
            ": no camera source for a real base in this build (source=sim renders the simulated "
            "robot's view); use port=sim, or rehearse the serial link with tools/pioneer_emu";
    return false;
}

void HalSet::shutdown(hal::Clock& clock, hal::Micros timeout_us) {
    if (!p2os_) return;
    const hal::Micros t0 = clock.now_us();
    p2os_->begin_shutdown(t0);
    hal::BaseState st;
    while (!p2os_->done() && clock.now_us() - t0 < timeout_us) {
        p2os_->poll(st, clock.now_us());
        clock.sleep_until_us(clock.now_us() + 10000);
    }
}

}  // namespace fw
