// Builds the HAL the config asks for, once, before the first cycle: the simulated field (world,
// camera, base) by default; the real P2OS serial driver against an in-process emulator on a pty
// ([robot] port=emulator, a rehearsal); or the Pioneer's serial device with the field rendered
// from its odometry ([camera] source=sim-odometry, hardware in the loop on a bare floor).
#pragma once
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "hal/frame_source.hpp"
#include "hal/hil/odometry_camera.hpp"
#include "hal/hil/stepped_base.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/null_base.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/replay/replay_source.hpp"
#include "hal/robot_base.hpp"
#include "hal/sim/sim_base.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "hal/v4l2/camera.hpp"

namespace fw {

// What works together ([robot] port x [camera] source); anything else is refused by init():
//   sim        x sim            the simulated field (any clock)
//   emulator   x sim            real driver on a pty, emulator moving the simulated robot, camera
//                               rendering the same world (real clock only)
//   emulator   x sim-odometry   real driver, emulator with its bare-floor kinematic model, camera
//                               from odometry + virtual ball: the HIL set-up rehearsed (real clock)
//   /dev/...   x sim-odometry   real Pioneer on a bare floor (real clock)
//   /dev/...   x v4l2           real Pioneer, real camera through the frame grabber: the robot
//   sim | none x replay:PATH    recorded frames; the simulated base, or none (commands kept, not
//                               sent; firmware/hal_replay.cpp)
// Refused: v4l2 with a simulated or emulated base (the camera would not see that robot's field),
// a real base with source=sim (the simulated robot's view is not the real robot's),
// port=sim with sim-odometry, a serial base on the simulated clock, a device path that is absent.
class HalSet {
public:
    // false with a message when the config asks for something this build cannot give. May be
    // called again: everything from the previous init is torn down first.
    bool init(const Config& cfg, hal::Micros now_us, std::string& error);
    hal::FrameSource& camera() { return *camera_; }
    hal::RobotBase& base() { return *base_; }
    hal::sim::World* world() { return world_.get(); }           // null without a simulated field
    hal::sim::SimCamera* sim_camera() { return sim_camera_.get(); }
    hal::p2os::P2osDriver* p2os() { return p2os_.get(); }
    hal::p2os::PioneerEmulator* emulator() { return emu_.get(); }  // port=emulator only
    hal::hil::SteppedBase* serial_base() { return stepped_.get(); }
    hal::hil::OdometryCamera* odometry_camera() { return odo_camera_.get(); }
    hal::v4l2::V4l2Camera* v4l2_camera() { return v4l2_.get(); }
    hal::replay::ReplaySource* replay() { return replay_.get(); }  // source=replay only
    hal::NullBase* null_base() { return null_base_.get(); }         // port=none only
    hal::Micros started_us() const { return started_us_; }  // now_us given to the last init()
    // Orderly exit: the P2OS driver's ENABLE 0 then CLOSE (polled, the emulator stepped, up to
    // timeout on clock).
    void shutdown(hal::Clock& clock, hal::Micros timeout_us);
    // Tears everything down (the driver's destructor still sends zero, ENABLE 0 and CLOSE).
    void clear();
    ~HalSet() { clear(); }

private:
    bool init_serial(const Config& cfg, hal::Micros now_us, std::string& error);
    bool init_replay(const Config& cfg, hal::Micros now_us, std::string& error);  // hal_replay.cpp

    // Built at start-up (init-time allocation); nothing here allocates once cycles run.
    // Declaration order is teardown order reversed: the driver goes before the emulator it talks to.
    std::unique_ptr<hal::sim::World> world_;
    std::unique_ptr<hal::p2os::PioneerEmulator> emu_;
    std::unique_ptr<hal::p2os::P2osDriver> p2os_;
    std::unique_ptr<hal::hil::SteppedBase> stepped_;
    std::unique_ptr<hal::sim::SimCamera> sim_camera_;
    std::unique_ptr<hal::sim::SimBase> sim_base_;
    std::unique_ptr<hal::hil::OdometryCamera> odo_camera_;
    std::unique_ptr<hal::v4l2::V4l2Camera> v4l2_;
    std::unique_ptr<hal::replay::ReplaySource> replay_;
    std::unique_ptr<hal::NullBase> null_base_;
    hal::FrameSource* camera_ = nullptr;
    hal::RobotBase* base_ = nullptr;
    hal::Micros started_us_ = 0;
};

}  // namespace fw
