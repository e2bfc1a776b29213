// Config tests: defaults, every key kind, and each kind of bad input giving its FILE:LINE error.
#include <gtest/gtest.h>

#include <cstdio>

#include "firmware/config.hpp"

namespace {

struct Result {
    bool ok;
    std::string error;
    fw::Config cfg;
};

Result load(const std::string& text) {
    Result r;
    r.ok = fw::load_config_text("test.ini", text, r.cfg, r.error);
    return r;
}

TEST(Config, DefaultsAre17HzSimulatedWorld) {
    fw::Config c;
    EXPECT_EQ(c.loop.period_us, 58824);
    EXPECT_FALSE(c.loop.realtime);
    EXPECT_EQ(c.camera.source, fw::CameraSource::sim);
    EXPECT_TRUE(c.robot.simulated());
    EXPECT_EQ(c.robot.baud, 9600);
}

TEST(Config, ReadsEveryKindOfValue) {
    const Result r = load(
        "; comment\n"
        "[loop]\n"
        "period_us = 50000\n"
        "realtime = yes   ; inline comment\n"
        "[camera]\n"
        "source = sim\n"
        "tilt_deg = -20.5\n"
        "[robot]\n"
        "port = /dev/ttyUSB0\n"
        "baud = 38400\n");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.loop.period_us, 50000);
    EXPECT_TRUE(r.cfg.loop.realtime);
    EXPECT_EQ(r.cfg.camera.source, fw::CameraSource::sim);
    EXPECT_FLOAT_EQ(r.cfg.camera.model.tilt_deg, -20.5f);
    EXPECT_EQ(r.cfg.robot.port, "/dev/ttyUSB0");
    EXPECT_FALSE(r.cfg.robot.simulated());
    EXPECT_EQ(r.cfg.robot.baud, 38400);
}

struct BadCase {
    const char* text;
    const char* error;
};

class ConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigBad, NamesFileLineAndProblem) {
    const Result r = load(GetParam().text);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error, GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(
    EachKind, ConfigBad,
    ::testing::Values(
        BadCase{"[loop]\nperiod_us = 50000\n[nonsense]\nx = 1\n", "test.ini:4: unknown section [nonsense]"},
        BadCase{"[loop]\nperiod = 5\n", "test.ini:2: unknown key \"period\" in section [loop]"},
        BadCase{"x = 1\n", "test.ini:1: key \"x\" outside any section"},
        BadCase{"[loop]\nperiod_us = fast\n", "test.ini:2: [loop] period_us = \"fast\": not an integer"},
        BadCase{"[loop]\nperiod_us = 12x\n", "test.ini:2: [loop] period_us = \"12x\": not an integer"},
        BadCase{"[loop]\nperiod_us = 5\n", "test.ini:2: [loop] period_us = \"5\": out of range [1000, 1000000]"},
        BadCase{"[camera]\ntilt_deg = down\n", "test.ini:2: [camera] tilt_deg = \"down\": not a number"},
        BadCase{"[camera]\ntilt_deg = -95\n", "test.ini:2: [camera] tilt_deg = \"-95\": out of range [-90, 45]"},
        BadCase{"[loop]\nrealtime = maybe\n",
                "test.ini:2: [loop] realtime = \"maybe\": not a boolean (true/false, 1/0, yes/no, on/off)"},
        BadCase{"[camera]\nsource = usb\n", "test.ini:2: [camera] source = \"usb\": not one of sim|sim-odometry|v4l2|replay:PATH"},
        BadCase{"[robot]\nbaud = 14400\n",
                "test.ini:2: [robot] baud = \"14400\": not a supported baud rate (9600, 19200, 38400, 57600, 115200)"},
        BadCase{"[loop]\ncycles = 1\ncycles = 2\n", "test.ini:3: [loop] cycles given twice"},
        BadCase{"[loop]\n\nthis line has no equals sign\n",
                "test.ini:3: syntax error (expected [section], key = value or ; comment)"},
        BadCase{"[loop\n", "test.ini:1: syntax error (expected [section], key = value or ; comment)"},
        BadCase{"[robot]\nport =\n", "test.ini:2: [robot] port = \"\": empty"},
        BadCase{"[vision]\nball_lo = 1 2 3\n", "test.ini:2: [vision] ball_lo = \"1 2 3\": expected six levels 0..255: R G B H U V"},
        BadCase{"[vision]\nclassifier = linear\nclassifier = bruce\n", "test.ini:3: [vision] classifier given twice"},
        BadCase{"[vision]\nbogus = 1\n", "test.ini:2: [vision] bogus = \"1\": unknown [vision] key"},
        BadCase{"[sim]\ngain = 0\n", "test.ini:2: [sim] gain = \"0\": out of range [0.05, 20]"}));

TEST(Config, VisionSectionIsReadByTheVisionLayer) {
    const Result r = load("[vision]\nball_lo = 150 20 0 0 60 150\nball_hi = 255 160 90 25 120 230\nclassifier = linear\n");
    ASSERT_TRUE(r.ok) << r.error;
    const auto& t = r.cfg.vision.thresholds.cls[vision::kBallIndex];
    EXPECT_TRUE(t.enabled);
    EXPECT_EQ(t.lo[0], 150);
    EXPECT_EQ(t.hi[0], 255);
    EXPECT_EQ(t.lo[5], 150);
    EXPECT_EQ(t.hi[5], 230);
    EXPECT_EQ(r.cfg.vision.classifier, vision::ClassifierKind::linear);
}

TEST(Config, FirstErrorWinsEvenWhenASyntaxErrorComesFirst) {
    const Result r = load("[loop]\nno equals here\nperiod_us = x\n");
    EXPECT_EQ(r.error, "test.ini:2: syntax error (expected [section], key = value or ; comment)");
    const Result r2 = load("[loop]\nperiod_us = x\nno equals here\n");
    EXPECT_EQ(r2.error, "test.ini:2: [loop] period_us = \"x\": not an integer");
}

TEST(Config, MissingFileIsNamed) {
    fw::Config c;
    std::string err;
    EXPECT_FALSE(fw::load_config("/nonexistent/soccer.ini", c, err));
    EXPECT_EQ(err.rfind("/nonexistent/soccer.ini: cannot open", 0), 0u) << err;
}

TEST(Config, ShippedConfigLoads) {
    fw::Config c;
    std::string err;
    EXPECT_TRUE(fw::load_config("config/soccer.ini", c, err)) << err;
}

TEST(Config, ReferenceOutputReadsBack) {
    // The printed reference is itself a valid config giving the same values.
    fw::Config c;
    c.loop.period_us = 40000;
    c.vision.thresholds.cls[vision::kGoalIndex].lo[4] = 77;
    c.sim.camera.gain = 1.25;
    static char buf[65536] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    fw::print_config_reference(f, c);
    std::fclose(f);
    const Result r = load(buf);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.cfg.loop.period_us, 40000);
    EXPECT_EQ(r.cfg.vision.thresholds.cls[vision::kGoalIndex].lo[4], 77);
    EXPECT_DOUBLE_EQ(r.cfg.sim.camera.gain, 1.25);
    EXPECT_EQ(r.cfg.behaviors.avoid_model, c.behaviors.avoid_model);
}

}  // namespace
