// Replay of a flight-recorder log: the frames a run recorded (hal/log/format.hpp records, written
// here as the recorder lays them out) give the same percepts when replayed, paced by their cycles'
// scheduled starts; frames every 2nd cycle are held for two; a torn last record ends the replay.
// Compiled when the recorder's hal/log is in the tree.
#if __has_include("hal/log/reader.hpp")
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/log/format.hpp"

namespace {

struct LogWriter {
    std::FILE* f;
    template <class T>
    void record(hal::log::RecordType t, const T& a, const void* b = nullptr, std::size_t nb = 0) {
        hal::log::RecordHeader h{};
        h.magic = hal::log::kRecordMagic;
        h.version = hal::log::kFormatVersion;
        h.type = static_cast<std::uint16_t>(t);
        h.length = static_cast<std::uint32_t>(sizeof(T) + nb);
        h.crc = hal::log::record_crc(h, &a, sizeof(T), b, nb);
        std::fwrite(&h, sizeof h, 1, f);
        std::fwrite(&a, sizeof(T), 1, f);
        if (nb) std::fwrite(b, 1, nb, f);
    }
};

struct LoggedRun {
    std::vector<vision::Percept> percepts;
};

// The firmware on the simulated field for n cycles, logged as the recorder would (a cycle record
// every cycle, a frame record every `every` cycles).
LoggedRun record(const std::string& path, int n, int every) {
    static fw::HalSet hal;
    static fw::Firmware fwm;
    hal::SimClock clock;
    hal::MonotonicClock meter;
    fw::Config cfg;
    cfg.behaviors.avoid_model = "models/avoid-sim.j48";
    std::string err;
    EXPECT_TRUE(hal.init(cfg, 0, err) && fwm.init(cfg, clock, meter, hal.camera(), hal.base(), err)) << err;
    LogWriter w{std::fopen(path.c_str(), "wb")};
    hal::log::FileHeader fh{};
    std::memcpy(fh.magic, hal::log::kFileMagic, sizeof fh.magic);
    fh.format_version = hal::log::kFormatVersion;
    fh.period_us = static_cast<std::uint32_t>(cfg.loop.period_us);
    fh.frame_every = static_cast<std::uint32_t>(every);
    fh.simulated = 1;
    w.record(hal::log::RecordType::file_header, fh);
    LoggedRun r;
    for (int i = 0; i < n; ++i) {
        fwm.run_cycle();
        const hal::Micros start = clock.now_us();  // the simulated clock rests at the cycle's start
        const fw::Blackboard& bb = fwm.blackboard();
        hal::log::CycleRecord c{};
        c.cycle = static_cast<std::uint64_t>(i);
        c.deadline_us = c.wake_us = start;
        c.capture_us = bb.frame.t_capture_us;
        w.record(hal::log::RecordType::cycle, c);
        if (i % every == 0) {
            hal::log::FrameRecord fr{};
            fr.cycle = static_cast<std::uint64_t>(i);
            fr.capture_us = bb.frame.t_capture_us;
            fr.width = 160;
            fr.height = 120;
            fr.pixel_format = hal::log::kPixelRgb8;
            std::vector<std::uint8_t> px(160 * 120 * 3);
            for (int y = 0; y < 120; ++y) std::memcpy(px.data() + y * 480, bb.frame.image.row(y), 480);
            w.record(hal::log::RecordType::frame, fr, px.data(), px.size());
        }
        r.percepts.push_back(bb.percept);
    }
    std::fclose(w.f);
    return r;
}

LoggedRun replay(const std::string& path, int n, std::string* describe = nullptr) {
    static fw::HalSet hal;
    static fw::Firmware fwm;
    hal::SimClock clock(3'000'000);
    hal::MonotonicClock meter;
    fw::Config cfg;
    cfg.behaviors.avoid_model = "models/avoid-sim.j48";
    cfg.camera.source = fw::CameraSource::replay;
    cfg.camera.replay_path = path;
    cfg.robot.port = "none";
    std::string err;
    LoggedRun r;
    if (!hal.init(cfg, clock.now_us(), err) || !fwm.init(cfg, clock, meter, hal.camera(), hal.base(), err)) {
        ADD_FAILURE() << err;
        return r;
    }
    for (int i = 0; i < n && !hal.replay()->finished(); ++i) {
        fwm.run_cycle();
        if (!hal.replay()->finished()) r.percepts.push_back(fwm.blackboard().percept);
    }
    if (describe) *describe = hal.replay()->reader().describe();
    return r;
}

TEST(LogReplay, EveryCycleFramesGiveTheRecordedPercepts) {
    const std::string path = "/tmp/test_log_replay_" + std::to_string(getpid()) + ".log";
    const LoggedRun rec = record(path, 60, 1);
    const LoggedRun rep = replay(path, 100);
    ASSERT_EQ(rep.percepts.size(), rec.percepts.size());
    int balls = 0;
    for (std::size_t i = 0; i < rec.percepts.size(); ++i) {
        const vision::Percept& a = rec.percepts[i];
        const vision::Percept& b = rep.percepts[i];
        EXPECT_EQ(a.ball.seen, b.ball.seen) << i;
        EXPECT_FLOAT_EQ(a.ball.bearing_deg, b.ball.bearing_deg) << i;
        EXPECT_FLOAT_EQ(a.ball.distance_cm, b.ball.distance_cm) << i;
        EXPECT_EQ(a.goal.area_px, b.goal.area_px) << i;
        EXPECT_EQ(a.line_seen, b.line_seen) << i;
        EXPECT_FLOAT_EQ(a.line_features.ic_row, b.line_features.ic_row) << i;
        // The cycle's start anchors the replay: ages are as recorded, not only spacings.
        EXPECT_EQ(a.t_us, b.t_us - 3'000'000) << i;
        balls += a.ball.seen;
    }
    EXPECT_GT(balls, 10);
    unlink(path.c_str());
}

TEST(LogReplay, EveryOtherCycleFramesAreHeldAndATornTailEnds) {
    const std::string path = "/tmp/test_log_replay2_" + std::to_string(getpid()) + ".log";
    const LoggedRun rec = record(path, 40, 2);
    // Tear the last record (a frame of cycle 38 then the cycle record of 39): cut 100 bytes.
    {
        std::FILE* f = std::fopen(path.c_str(), "rb");
        std::fseek(f, 0, SEEK_END);
        const long size = std::ftell(f);
        std::fclose(f);
        ASSERT_EQ(truncate(path.c_str(), size - 100), 0);
    }
    std::string what;
    const LoggedRun rep = replay(path, 100, &what);
    EXPECT_NE(what.find("a frame every 2 cycles"), std::string::npos) << what;
    ASSERT_GE(rep.percepts.size(), 36u);
    ASSERT_LE(rep.percepts.size(), 40u);
    for (std::size_t i = 0; i + 1 < rep.percepts.size(); i += 2) {
        EXPECT_FLOAT_EQ(rep.percepts[i].ball.bearing_deg, rec.percepts[i].ball.bearing_deg) << i;
        EXPECT_EQ(rep.percepts[i + 1].t_us, rep.percepts[i].t_us) << i;  // held: the same frame
    }
    unlink(path.c_str());
}

}  // namespace
#endif
