// Static memory in the serial modes: once HalSet and the firmware are built, cycles through the
// real driver, the in-process emulator, the sim or odometry camera and the virtual ball allocate
// nothing (operator new and malloc counted, tests/alloc), handshake included.
#include <gtest/gtest.h>

#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/clock.hpp"
#include "tests/alloc/alloc_counter.hpp"

namespace {

void cycles_allocate_nothing(fw::CameraSource src) {
    static fw::HalSet hs;
    static fw::Firmware firmware;
    hal::MonotonicClock clk;
    fw::Config cfg;
    cfg.loop.realtime = true;
    cfg.robot.port = "emulator";
    cfg.camera.source = src;
    std::string err;
    ASSERT_TRUE(hs.init(cfg, clk.now_us(), err)) << err;
    ASSERT_TRUE(firmware.init(cfg, clk, clk, hs.camera(), hs.base(), err)) << err;
    long allocations = 0;
    {
        alloc_counter::Scope scope;
        firmware.run(30, nullptr);  // 1.8 s: handshake, running, the behaviours driving
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(hs.p2os()->state(), hal::p2os::LinkState::running);
    EXPECT_GT(hs.emulator()->counters().cmd_count[11], 0u);  // VEL: the robot was driven
    firmware.stop();
    hs.shutdown(clk, 500'000);
}

TEST(HilNoAlloc, CounterCountsInThisBinary) {
    // Without this, a zero below could mean the counter is not linked in.
    alloc_counter::Scope scope;
    std::string* s = new std::string(100, 'x');
    const long n = scope.count();
    delete s;
    EXPECT_GE(n, 2);
}

TEST(HilNoAlloc, EmulatorWithTheSimulatedFieldsCamera) { cycles_allocate_nothing(fw::CameraSource::sim); }

TEST(HilNoAlloc, EmulatorWithTheOdometryCamera) { cycles_allocate_nothing(fw::CameraSource::sim_odometry); }

}  // namespace
