// Stale base reports (detector and the firmware's safe state), the real-time set-up's refusals
// and config paths relative to the config file's directory.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "firmware/config.hpp"
#include "firmware/config_paths.hpp"
#include "firmware/firmware.hpp"
#include "firmware/onboard.hpp"
#include "firmware/rt_setup.hpp"
#include "firmware/stale_base.hpp"
#include "hal/clock.hpp"
#include "hal/frame_source.hpp"
#include "hal/robot_base.hpp"

namespace {

using hal::BaseState;
using hal::Micros;

BaseState report(Micros t, double x, int wheels) {
    BaseState s;
    s.link_ok = true;
    s.t_us = t;
    s.x_mm = x;
    s.left_mm_s = s.right_mm_s = wheels;
    return s;
}

TEST(StaleBase, RepeatedReportTimeIsStaleAfterTheTimeoutAndFreshReportsEndIt) {
    fw::StaleBase d;
    d.set_timeout_us(500000);
    Micros now = 0;
    for (; now <= 500000; now += 50000) EXPECT_FALSE(d.update(report(1000, 0, 0), now)) << now;
    EXPECT_TRUE(d.update(report(1000, 0, 0), now));
    EXPECT_EQ(d.episodes(), 1u);
    EXPECT_FALSE(d.update(report(2000, 0, 0), now + 50000));  // a new report
    EXPECT_EQ(d.episodes(), 1u);
}

TEST(StaleBase, FrozenOdometryWhileTheWheelsTurnIsStale) {
    fw::StaleBase d;
    d.set_timeout_us(300000);
    Micros now = 0, t = 0;
    for (; now <= 300000; now += 50000, t += 100000) EXPECT_FALSE(d.update(report(t, 10, 200), now));
    EXPECT_TRUE(d.update(report(t, 10, 200), now));
    // Standing still with the wheels at rest (or jittering by a few mm/s) is not stale however
    // long it lasts.
    fw::StaleBase still;
    still.set_timeout_us(300000);
    for (now = 0, t = 0; now <= 3000000; now += 50000, t += 100000)
        EXPECT_FALSE(still.update(report(t, 10, (now / 50000) % 2 ? 3 : -2), now));
    // A link that is down is the driver's business.
    BaseState down = report(5, 10, 200);
    down.link_ok = false;
    EXPECT_FALSE(d.update(down, now + 10));
}

// A base that reports the same SIP forever while saying the link is up.
class FrozenBase final : public hal::RobotBase {
public:
    hal::BaseStatus command(const hal::BaseCommand& c, Micros) override {
        last = c;
        ++commands;
        return hal::BaseStatus::ok;
    }
    hal::BaseStatus poll(BaseState& out, Micros) override {
        out = report(12345, 100, 0);
        return hal::BaseStatus::ok;
    }
    void stop(Micros) override {
        last = {};
        ++stops;
    }
    hal::BaseCommand last;
    int commands = 0, stops = 0;
};

class GreyCamera final : public hal::FrameSource {
public:
    hal::CaptureStatus capture(hal::CameraFrame& out, Micros now) override {
        out.t_capture_us = now;
        out.image.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
        for (auto& p : out.image.px) p = {90, 90, 90};
        return hal::CaptureStatus::ok;
    }
};

TEST(StaleBase, FirmwareGoesToTheSafeStateAfterTheConfiguredTimeout) {
    static fw::Firmware firmware;
    static GreyCamera cam;
    FrozenBase base;
    hal::SimClock clk;
    fw::Config cfg;
    cfg.robot.stale_timeout_us = 1000000;
    std::string err;
    ASSERT_TRUE(firmware.init(cfg, clk, clk, cam, base, err)) << err;
    // 1 s at 17 Hz is 17 cycles: the first 17 command the base, then every cycle is refused.
    firmware.run(17, nullptr);
    EXPECT_EQ(firmware.blackboard().faults.base_stale, 0u);
    EXPECT_EQ(base.commands, 17);
    firmware.run(10, nullptr);
    EXPECT_EQ(firmware.blackboard().faults.base_stale, 10u);
    EXPECT_EQ(firmware.blackboard().stale_base.episodes(), 1u);
    EXPECT_EQ(base.commands, 17);
    EXPECT_EQ(base.stops, 10);
    EXPECT_EQ(firmware.executive().loop_stats().safe_states, 10u);
}

TEST(RtSetup, NothingAskedNothingSaid) {
    fw::RtConfig c;
    c.priority = 0;
    c.cpu = -1;
    c.lock_memory = false;
    char buf[512] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    const fw::RtStatus st = fw::realtime_setup(c, f);
    std::fclose(f);
    EXPECT_STREQ(buf, "");
    EXPECT_FALSE(st.fifo);
    char d[96];
    EXPECT_STREQ(fw::describe(st, d, sizeof d), "SCHED_OTHER, memory not locked, any CPU");
}

TEST(RtSetup, AnImpossibleCpuIsSaidOnceAndTheRunGoesOn) {
    fw::RtConfig c;
    c.priority = 0;
    c.lock_memory = false;
    c.cpu = 1023;  // no machine this runs on has it
    char buf[512] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    const fw::RtStatus st = fw::realtime_setup(c, f);
    std::fclose(f);
    const std::string out = buf;
    EXPECT_NE(out.find("[rt] cpu = 1023 not permitted"), std::string::npos) << out;
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
    EXPECT_EQ(st.cpu, -1);
}

TEST(RtSetup, KeysAreReadFromTheConfig) {
    fw::Config c;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("t.ini", "[rt]\npriority = 0\ncpu = 1\nlock_memory = false\nwatchdog_periods = 5\n"
                                     "[robot]\nstale_timeout_us = 700000\n", c, err)) << err;
    EXPECT_EQ(c.rt.priority, 0);
    EXPECT_EQ(c.rt.cpu, 1);
    EXPECT_FALSE(c.rt.lock_memory);
    EXPECT_EQ(c.rt.watchdog_periods, 5);
    EXPECT_EQ(c.robot.stale_timeout_us, 700000);
    EXPECT_FALSE(fw::load_config_text("t.ini", "[rt]\npriority = 100\n", c, err));
    EXPECT_EQ(err, "t.ini:2: [rt] priority = \"100\": out of range [0, 99]");
}

TEST(CaptureBudget, AGrabberWaitLongerThanTheCaptureBudgetIsRefused) {
    fw::Config c;
    c.camera.source = fw::CameraSource::v4l2;
    std::string err;
    c.camera.poll_timeout_ms = 4;
    EXPECT_TRUE(fw::check_capture_budget(c, err)) << err;
    c.camera.poll_timeout_ms = 10;  // the key allows it, the 5000 us budget does not
    EXPECT_FALSE(fw::check_capture_budget(c, err));
    EXPECT_EQ(err.rfind("[camera] poll_timeout_ms = 10: ", 0), 0u) << err;
    EXPECT_NE(err.find("budget of 5000 us; at most 4"), std::string::npos) << err;
    c.camera.source = fw::CameraSource::sim;  // the simulated camera never waits
    EXPECT_TRUE(fw::check_capture_budget(c, err));
}

std::string write_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
    return path;
}

TEST(ConfigPaths, RelativePathsInAFileAreFromItsDirectory) {
    const std::string dir = testing::TempDir() + "cfgpaths";
    ASSERT_EQ(system(("mkdir -p " + dir + "/etc").c_str()), 0);
    fw::Config c;
    std::string err;
    ASSERT_TRUE(fw::load_config(write_file(dir + "/etc/a.ini", "[behaviors]\navoid_model = ../models/t.j48\n").c_str(), c, err)) << err;
    EXPECT_EQ(c.behaviors.avoid_model, dir + "/etc/../models/t.j48");
    fw::Config abs;
    ASSERT_TRUE(fw::load_config(write_file(dir + "/etc/b.ini", "[behaviors]\navoid_model = /opt/x.j48\n").c_str(), abs, err));
    EXPECT_EQ(abs.behaviors.avoid_model, "/opt/x.j48");
    // Not given in the file: the default, as it was (relative to the current directory).
    fw::Config def;
    const std::string before = def.behaviors.avoid_model;
    ASSERT_TRUE(fw::load_config(write_file(dir + "/etc/c.ini", "[loop]\ncycles = 3\n").c_str(), def, err));
    EXPECT_EQ(def.behaviors.avoid_model, before);
    EXPECT_EQ(fw::directory_of("soccer.ini"), ".");
    EXPECT_EQ(fw::directory_of("/soccer.ini"), "/");
    EXPECT_EQ(fw::directory_of("a/b/soccer.ini"), "a/b");
}

TEST(ConfigPaths, TheShippedConfigFindsItsModelFromAnotherDirectory) {
    char cwd[4096];
    ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
    const std::string ini = std::string(cwd) + "/config/soccer.ini";
    ASSERT_EQ(chdir("/"), 0);
    fw::Config c;
    std::string err;
    const bool ok = fw::load_config(ini.c_str(), c, err);
    std::FILE* model = std::fopen(c.behaviors.avoid_model.c_str(), "r");
    EXPECT_EQ(chdir(cwd), 0);
    ASSERT_TRUE(ok) << err;
    ASSERT_NE(model, nullptr) << c.behaviors.avoid_model;
    std::fclose(model);
}

}  // namespace
