// HalSet and config for the serial modes: every bad combination of [robot] port, [camera] source
// and [loop] realtime is refused with a message naming the keys; bad keys give FILE:LINE.
#include <gtest/gtest.h>

#include <unistd.h>

#include <string>

#include "firmware/config.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/clock.hpp"

namespace {

std::string init_error(const fw::Config& cfg) {
    static fw::HalSet hs;  // static: the simulated field is big
    hal::MonotonicClock clk;
    std::string err;
    if (hs.init(cfg, clk.now_us(), err)) return "";
    return err.empty() ? "(refused without a message)" : err;
}

fw::Config serial(const char* port, fw::CameraSource src, bool realtime) {
    fw::Config c;
    c.robot.port = port;
    c.camera.source = src;
    c.loop.realtime = realtime;
    return c;
}

using fw::CameraSource;

TEST(HilSetup, RealBaseWithTheSimulatedRobotsCameraIsRefused) {
    // /dev/null is a character device that exists, so only the combination can be at fault.
    const std::string e = init_error(serial("/dev/null", CameraSource::sim, true));
    EXPECT_NE(e.find("[robot] port=/dev/null with [camera] source=sim"), std::string::npos) << e;
    EXPECT_NE(e.find("source=sim-odometry"), std::string::npos) << e;
}

TEST(HilSetup, OdometryCameraNeedsASerialBase) {
    const std::string e = init_error(serial("sim", CameraSource::sim_odometry, false));
    EXPECT_NE(e.find("[camera] source=sim-odometry needs a serial base"), std::string::npos) << e;
}

TEST(HilSetup, SerialBasesNeedTheRealClock) {
    for (const char* port : {"emulator", "/dev/null"}) {
        const CameraSource src = std::string(port) == "emulator" ? CameraSource::sim : CameraSource::sim_odometry;
        const std::string e = init_error(serial(port, src, false));
        EXPECT_NE(e.find(std::string("[robot] port=") + port + " needs the real clock"), std::string::npos) << e;
        EXPECT_NE(e.find("realtime=true"), std::string::npos) << e;
    }
}

TEST(HilSetup, AbsentDeviceAndNonDevicePathsAreNamed) {
    std::string e = init_error(serial("/dev/ttyNOPE9", CameraSource::sim_odometry, true));
    EXPECT_NE(e.find("[robot] port=/dev/ttyNOPE9: No such file or directory"), std::string::npos) << e;
    e = init_error(serial("/tmp", CameraSource::sim_odometry, true));
    EXPECT_NE(e.find("[robot] port=/tmp: not a character device"), std::string::npos) << e;
}

TEST(HilSetup, OdometryCameraStartPoseAndBallAreChecked) {
    fw::Config c = serial("emulator", CameraSource::sim_odometry, true);
    c.camera.ball_x_cm = 20;  // inside the robot at the default start pose
    std::string e = init_error(c);
    EXPECT_NE(e.find("[camera] source=sim-odometry: ball x=20 cm y=0 cm overlaps the robot"), std::string::npos) << e;
    c = serial("emulator", CameraSource::sim_odometry, true);
    c.camera.start_x_cm = 85;  // the body sticks out of the field
    e = init_error(c);
    EXPECT_NE(e.find("start pose x=85 cm"), std::string::npos) << e;
}

TEST(HilSetup, GoodCombinationsBuildASerialBase) {
    static fw::HalSet hs;
    hal::MonotonicClock clk;
    std::string err;
    ASSERT_TRUE(hs.init(serial("emulator", CameraSource::sim, true), clk.now_us(), err)) << err;
    ASSERT_NE(hs.p2os(), nullptr);
    ASSERT_NE(hs.emulator(), nullptr);
    EXPECT_NE(hs.world(), nullptr);                   // the emulated robot's field
    EXPECT_EQ(&hs.base(), hs.serial_base());
    EXPECT_EQ(&hs.camera(), hs.sim_camera());
    ASSERT_TRUE(hs.init(serial("emulator", CameraSource::sim_odometry, true), clk.now_us(), err)) << err;
    EXPECT_EQ(hs.world(), nullptr);                   // bare floor: the emulator's own model
    EXPECT_EQ(&hs.camera(), hs.odometry_camera());
    // Back to the simulated field on the same object: the serial parts are gone.
    ASSERT_TRUE(hs.init(fw::Config{}, clk.now_us(), err)) << err;
    EXPECT_EQ(hs.p2os(), nullptr);
    EXPECT_EQ(hs.emulator(), nullptr);
}

TEST(HilConfig, NewKeysAreReadAndCheckedWithFileAndLine) {
    fw::Config c;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("hil.ini",
                                     "[camera]\nsource = sim-odometry\nstart_x_cm = -40\nstart_y_cm = 10.5\n"
                                     "start_theta_deg = 90\nball_x_cm = -40\nball_y_cm = 50\n"
                                     "[robot]\nport = emulator\n",
                                     c, err))
        << err;
    EXPECT_EQ(c.camera.source, CameraSource::sim_odometry);
    EXPECT_DOUBLE_EQ(c.camera.start_x_cm, -40);
    EXPECT_DOUBLE_EQ(c.camera.start_y_cm, 10.5);
    EXPECT_DOUBLE_EQ(c.camera.start_theta_deg, 90);
    EXPECT_DOUBLE_EQ(c.camera.ball_y_cm, 50);
    EXPECT_TRUE(c.robot.emulated());
    fw::Config d;
    EXPECT_FALSE(fw::load_config_text("hil.ini", "[camera]\n\nsource = odometry\n", d, err));
    EXPECT_EQ(err, "hil.ini:3: [camera] source = \"odometry\": not one of sim|sim-odometry|v4l2|replay:PATH");
    fw::Config e;
    EXPECT_FALSE(fw::load_config_text("hil.ini", "[camera]\nstart_theta_deg = 200\n", e, err));
    EXPECT_EQ(err, "hil.ini:2: [camera] start_theta_deg = \"200\": out of range [-180, 180]");
}

}  // namespace
