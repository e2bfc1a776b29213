// [camera] source=v4l2 as the firmware builds it: which combinations are refused, an absent
// grabber retried with the motors at zero, a device that can never work stopping start-up.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <string>

#include "firmware/hal_setup.hpp"

namespace {

struct Pty {
    int master = -1, slave = -1;
    char name[128] = {};
    Pty() { openpty(&master, &slave, name, nullptr, nullptr); }
    ~Pty() {
        if (slave >= 0) close(slave);
        if (master >= 0) close(master);
    }
};

fw::Config grabber_config(const std::string& port, const std::string& device) {
    fw::Config c;
    c.camera.source = fw::CameraSource::v4l2;
    c.camera.device = device;
    c.robot.port = port;
    c.loop.realtime = true;
    return c;
}

TEST(V4l2Wiring, RefusedWithASimulatedOrEmulatedBase) {
    for (const char* port : {"sim", "emulator"}) {
        fw::HalSet hal;
        std::string err;
        EXPECT_FALSE(hal.init(grabber_config(port, "/dev/video0"), 0, err)) << port;
        EXPECT_NE(err.find("[camera] source=v4l2 with [robot] port="), std::string::npos) << err;
    }
}

TEST(V4l2Wiring, AbsentGrabberIsRetriedAndCaptureReportsItLost) {
    Pty pty;  // stands in for the robot's serial port (nothing answers: the link stays down)
    ASSERT_GE(pty.master, 0);
    fw::HalSet hal;
    std::string err;
    ASSERT_TRUE(hal.init(grabber_config(pty.name, "/nonexistent/video9"), 1000, err)) << err;
    ASSERT_NE(hal.v4l2_camera(), nullptr);
    hal::CameraFrame frame;
    EXPECT_EQ(hal.camera().capture(frame, 2000), hal::CaptureStatus::device_lost);
}

TEST(V4l2Wiring, DeviceThatCanNeverWorkStopsStartUp) {
    Pty pty;
    ASSERT_GE(pty.master, 0);
    fw::HalSet hal;
    std::string err;
    EXPECT_FALSE(hal.init(grabber_config(pty.name, "/etc/passwd"), 1000, err));
    EXPECT_NE(err.find("[camera] source=v4l2: "), std::string::npos) << err;
    EXPECT_NE(err.find("/etc/passwd"), std::string::npos) << err;
}

}  // namespace
