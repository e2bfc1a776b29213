// Builds the HAL the config asks for, once, before the first cycle: the simulated field (world,
// camera, base) by default, or the Pioneer's P2OS serial link.
#pragma once
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "hal/frame_source.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/robot_base.hpp"
#include "hal/sim/sim_base.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"

namespace fw {

class HalSet {
public:
    // false with a message when the config asks for something this build cannot give.
    bool init(const Config& cfg, hal::Micros now_us, std::string& error);
    hal::FrameSource& camera() { return *camera_; }
    hal::RobotBase& base() { return *base_; }
    hal::sim::World* world() { return world_.get(); }           // null with a real robot
    hal::sim::SimCamera* sim_camera() { return sim_camera_.get(); }
    hal::p2os::P2osDriver* p2os() { return p2os_.get(); }
    // Orderly exit: the P2OS driver's ENABLE 0 then CLOSE (polled up to timeout).
    void shutdown(hal::Clock& clock, hal::Micros timeout_us);

private:
    // Built at start-up (init-time allocation); nothing here allocates once cycles run.
    std::unique_ptr<hal::sim::World> world_;
    std::unique_ptr<hal::sim::SimCamera> sim_camera_;
    std::unique_ptr<hal::sim::SimBase> sim_base_;
    std::unique_ptr<hal::p2os::P2osDriver> p2os_;
    hal::FrameSource* camera_ = nullptr;
    hal::RobotBase* base_ = nullptr;
};

}  // namespace fw
