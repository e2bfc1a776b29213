// The recorder in the firmware: what the log holds is what the blackboard held each cycle, the
// file header carries the config (it loads back), the model's hash and the cycle table; fault
// cycles are recorded; the status line's divider is [loop] telemetry_every; off by default.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/log/format.hpp"
#include "hal/log/reader.hpp"
#include "hal/log/sha256.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

using namespace hal::log;

struct Expected {
    std::uint64_t cycle;
    behaviors::MotionCommand command;
    float ball_bearing, goal_distance;
    double x_mm, theta_rad;
    std::uint32_t frame_crc;
    hal::Micros capture_us;
};

fw::Config recording_config(const std::string& dir, int frame_every) {
    fw::Config cfg;
    cfg.behaviors.avoid_model = "models/avoid-sim.j48";
    cfg.recorder.enabled = true;
    cfg.recorder.dir = dir;
    cfg.recorder.frame_every = frame_every;
    return cfg;
}

struct Rig {
    fw::HalSet hal_set;
    fw::Firmware firmware;
};
Rig& rig() {
    static Rig r;  // big: static
    return r;
}

TEST(FirmwareLog, RecordsWhatTheBlackboardHeldEachCycle) {
    logtest::ScratchDir dir;
    const fw::Config cfg = recording_config(dir.path(), 5);
    hal::SimClock clock;
    std::string err;
    Rig& r = rig();
    ASSERT_TRUE(r.hal_set.init(cfg, clock.now_us(), err)) << err;
    ASSERT_TRUE(r.firmware.init(cfg, clock, clock, r.hal_set.camera(), r.hal_set.base(), err)) << err;
    ASSERT_TRUE(r.firmware.recorder().active());
    std::vector<Expected> want;
    for (int i = 0; i < 300; ++i) {
        r.firmware.run_cycle();
        const fw::Blackboard& bb = r.firmware.blackboard();
        const vision::CaptureImage& im = bb.frame.image;
        want.push_back({static_cast<std::uint64_t>(i), bb.command, bb.percept.ball.bearing_deg, bb.percept.goal.distance_cm,
                        bb.base_state.x_mm, bb.base_state.theta_rad,
                        crc32c(0, im.px, static_cast<std::size_t>(im.width) * im.height * 3), bb.frame.t_capture_us});
    }
    r.firmware.stop();
    const auto files = dir.files();
    ASSERT_EQ(files.size(), 1u);

    Reader rd;
    ASSERT_TRUE(rd.open(files[0].c_str()));
    ASSERT_EQ(rd.next(), ReadStatus::ok);
    FileHeader fh{};
    const char* text = nullptr;
    std::uint32_t n = 0;
    ASSERT_TRUE(parse_file_header(rd, fh, &text, &n));
    EXPECT_EQ(fh.period_us, 58824u);
    EXPECT_EQ(fh.frame_every, 5u);
    EXPECT_EQ(fh.simulated, 1u);
    EXPECT_NE(std::string(fh.firmware_version).find("soccer"), std::string::npos);
    std::uint8_t sha[32];
    ASSERT_TRUE(sha256_file("models/avoid-sim.j48", sha));
    EXPECT_EQ(std::memcmp(sha, fh.model_sha256, 32), 0);
    ASSERT_EQ(fh.stage_count, fw::kCycleStages);
    for (std::size_t i = 0; i < fw::kCycleStages; ++i) {
        EXPECT_STREQ(fh.stages[i].name, fw::kCycle[i].name);
        EXPECT_EQ(fh.stages[i].budget_us, fw::kCycle[i].budget_us);
    }
    // The configuration text loads back into the same configuration.
    fw::Config back;
    ASSERT_TRUE(fw::load_config_text("header", std::string(text, n), back, err)) << err;
    EXPECT_TRUE(back.recorder.enabled);
    EXPECT_EQ(back.recorder.dir, dir.path());
    EXPECT_EQ(back.behaviors.avoid_model, cfg.behaviors.avoid_model);
    EXPECT_EQ(back.behaviors.params.approaching_ball.approach_slow_cm, cfg.behaviors.params.approaching_ball.approach_slow_cm);

    std::size_t cycles = 0, frames = 0;
    ReadStatus s;
    while ((s = rd.next()) == ReadStatus::ok) {
        if (rd.type() == RecordType::cycle) {
            CycleRecord c{};
            ASSERT_TRUE(rd.get(c));
            ASSERT_LT(cycles, want.size());
            const Expected& e = want[cycles++];
            EXPECT_EQ(c.cycle, e.cycle);
            EXPECT_EQ(c.command.trans_mm_s, e.command.trans_mm_s);
            EXPECT_EQ(c.command.rot_deg_s, e.command.rot_deg_s);
            EXPECT_EQ(c.command.active, static_cast<std::uint8_t>(e.command.active));
            EXPECT_EQ(c.arbiter.winner, static_cast<std::uint8_t>(e.command.active));
            EXPECT_EQ(c.ball.bearing_deg, e.ball_bearing);
            EXPECT_EQ(c.goal.distance_cm, e.goal_distance);
            EXPECT_EQ(c.base.x_mm, e.x_mm);
            EXPECT_EQ(c.base.theta_rad, e.theta_rad);
            EXPECT_EQ(c.capture_us, e.capture_us);
            EXPECT_EQ(c.deadline_us, static_cast<hal::Micros>(e.cycle) * 58824);
            EXPECT_EQ(c.stage_ran & 0x1F, 0x1F);  // the five stages before telemetry ran
            for (int i = 0; i < 5; ++i) EXPECT_NE(c.stage_us[i], kNotRun);
            EXPECT_EQ(c.dropped_records, 0u);
            EXPECT_EQ((c.flags & kCycFrame) != 0, e.cycle % 5 == 0);
        } else if (rd.type() == RecordType::frame) {
            FrameRecord f{};
            const std::uint8_t* rgb = nullptr;
            ASSERT_TRUE(parse_frame(rd, f, &rgb));
            ASSERT_LT(f.cycle, want.size());
            EXPECT_EQ(f.cycle % 5, 0u);
            EXPECT_EQ(f.width, 160);
            EXPECT_EQ(f.height, 120);
            EXPECT_EQ(crc32c(0, rgb, 160 * 120 * 3), want[f.cycle].frame_crc) << f.cycle;
            EXPECT_EQ(f.capture_us, want[f.cycle].capture_us);
            ++frames;
        } else {
            EXPECT_EQ(rd.type(), RecordType::end);
        }
    }
    EXPECT_EQ(s, ReadStatus::end);
    EXPECT_EQ(cycles, 300u);
    EXPECT_EQ(frames, 60u);
}

// A camera that times out on every 7th capture.
class FlakyCamera final : public hal::FrameSource {
public:
    explicit FlakyCamera(hal::FrameSource& inner) : inner_(inner) {}
    hal::CaptureStatus capture(hal::CameraFrame& out, hal::Micros now_us) override {
        if (++n_ % 7 == 0) return hal::CaptureStatus::timeout;
        return inner_.capture(out, now_us);
    }

private:
    hal::FrameSource& inner_;
    int n_ = 0;
};

TEST(FirmwareLog, FaultCyclesAreRecordedWithTheSafeState) {
    logtest::ScratchDir dir;
    const fw::Config cfg = recording_config(dir.path(), 0);
    hal::SimClock clock;
    std::string err;
    Rig& r = rig();
    ASSERT_TRUE(r.hal_set.init(cfg, clock.now_us(), err)) << err;
    static FlakyCamera* camera = nullptr;
    delete camera;
    camera = new FlakyCamera(r.hal_set.camera());
    ASSERT_TRUE(r.firmware.init(cfg, clock, clock, *camera, r.hal_set.base(), err)) << err;
    r.firmware.run(70, nullptr);
    r.firmware.stop();
    const logtest::ReadBack b = logtest::read_all(dir.files().at(0));
    std::size_t cycles = 0, faults = 0;
    for (const logtest::Rec& rec : b.records) {
        if (rec.type != RecordType::cycle) continue;
        CycleRecord c{};
        std::memcpy(&c, rec.payload.data(), sizeof c);
        EXPECT_EQ(c.cycle, cycles);
        ++cycles;
        const bool fault = c.cycle % 7 == 6;  // the 7th, 14th... capture
        EXPECT_EQ(c.capture_status != 0, fault) << c.cycle;
        EXPECT_EQ((c.flags & kCycSafeState) != 0, fault) << c.cycle;
        EXPECT_EQ((c.stage_fault & 1u) != 0, fault);
        if (fault) {
            ++faults;
            EXPECT_EQ(c.stage_ran & 0x1E, 0u);  // classify .. actuate skipped
            EXPECT_EQ(c.stage_us[1], kNotRun);
            EXPECT_EQ(c.capture_faults, faults);
            EXPECT_EQ(c.safe_states, faults);
        }
    }
    EXPECT_EQ(cycles, 70u);  // every cycle, the faulty ones too
    EXPECT_EQ(faults, 10u);
}

TEST(FirmwareLog, StatusLineEveryTelemetryEveryCyclesOnStderr) {
    fw::Config cfg;
    cfg.behaviors.avoid_model = "models/avoid-sim.j48";
    cfg.loop.telemetry_every = 5;
    hal::SimClock clock;
    std::string err;
    Rig& r = rig();
    ASSERT_TRUE(r.hal_set.init(cfg, clock.now_us(), err)) << err;
    ASSERT_TRUE(r.firmware.init(cfg, clock, clock, r.hal_set.camera(), r.hal_set.base(), err)) << err;
    r.firmware.blackboard().telemetry.print = true;
    logtest::ScratchDir dir;
    const std::string path = dir.path() + "/stderr.txt";
    std::fflush(stderr);
    const int saved = dup(2);
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    dup2(fileno(f), 2);
    r.firmware.run(50, nullptr);
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    std::fclose(f);
    std::FILE* in = std::fopen(path.c_str(), "r");
    ASSERT_NE(in, nullptr);
    int lines = 0;
    char buf[512];
    while (std::fgets(buf, sizeof buf, in))
        if (std::strncmp(buf, "t=", 2) == 0) ++lines;
    std::fclose(in);
    EXPECT_EQ(lines, 10);
    EXPECT_EQ(r.firmware.blackboard().telemetry.lines, 10u);
    // The telemetry stage itself ran every cycle (it drains the recorder).
    EXPECT_EQ(r.firmware.executive().stage_stats(fw::kCycleStages - 1).time.n, 50u);
    r.firmware.stop();
}

TEST(FirmwareLog, OffByDefaultAndInTheShippedConfig) {
    fw::Config cfg;
    EXPECT_FALSE(cfg.recorder.enabled);
    fw::Config shipped;
    std::string err;
    ASSERT_TRUE(fw::load_config("config/soccer.ini", shipped, err)) << err;
    EXPECT_FALSE(shipped.recorder.enabled);
    hal::SimClock clock;
    Rig& r = rig();
    cfg.behaviors.avoid_model = "models/avoid-sim.j48";
    ASSERT_TRUE(r.hal_set.init(cfg, clock.now_us(), err)) << err;
    ASSERT_TRUE(r.firmware.init(cfg, clock, clock, r.hal_set.camera(), r.hal_set.base(), err)) << err;
    EXPECT_FALSE(r.firmware.recorder().active());
    EXPECT_EQ(r.firmware.blackboard().recorder, nullptr);
}

TEST(FirmwareLog, RecorderKeysAreCheckedByTheConfigReader) {
    fw::Config cfg;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("t.ini",
                                     "[recorder]\nenabled = true\ndir = /tmp/x\nfile_bytes = 1000000\n"
                                     "ring_bytes = 100000\nframe_every = 3\ndrain_bytes = 8192\nflush_every = 2\nflush_bytes = 1024\n",
                                     cfg, err))
        << err;
    EXPECT_TRUE(cfg.recorder.enabled);
    EXPECT_EQ(cfg.recorder.dir, "/tmp/x");
    EXPECT_EQ(cfg.recorder.file_bytes, 1000000);
    EXPECT_EQ(cfg.recorder.ring_bytes, 100000);
    EXPECT_EQ(cfg.recorder.frame_every, 3);
    EXPECT_EQ(cfg.recorder.drain_bytes, 8192);
    EXPECT_EQ(cfg.recorder.flush_every, 2);
    EXPECT_EQ(cfg.recorder.flush_bytes, 1024);
    fw::Config c2;
    EXPECT_FALSE(fw::load_config_text("t.ini", "[recorder]\nring_bytes = 99999999\n", c2, err));
    EXPECT_NE(err.find("t.ini:2: [recorder] ring_bytes"), std::string::npos) << err;
}

TEST(FirmwareLog, AnUnwritableDirectoryFailsInitWithItsName) {
    fw::Config cfg = recording_config("/proc/no-such-dir/log", 0);
    hal::SimClock clock;
    std::string err;
    Rig& r = rig();
    ASSERT_TRUE(r.hal_set.init(cfg, clock.now_us(), err)) << err;
    EXPECT_FALSE(r.firmware.init(cfg, clock, clock, r.hal_set.camera(), r.hal_set.base(), err));
    EXPECT_NE(err.find("/proc/no-such-dir/log"), std::string::npos) << err;
}

}  // namespace
