// Replay: recorded frames give the firmware the same percepts as when they were recorded; the
// pacing onto the loop's clock; the PPM reader's errors; the config and HAL wiring.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/replay/ppm.hpp"
#include "hal/replay/replay_source.hpp"
#include "tools/replay/opencv_replay.hpp"

namespace {

std::string temp_dir(const char* tag) {
    char tmpl[128];
    std::snprintf(tmpl, sizeof tmpl, "/tmp/test_replay_%s_XXXXXX", tag);
    const char* d = mkdtemp(tmpl);
    return d ? d : "/tmp";
}

fw::Config sim_config() {
    fw::Config c;
    c.behaviors.avoid_model = "models/avoid-sim.j48";
    return c;
}

struct Recorded {
    std::vector<vision::Percept> percepts;
    std::vector<behaviors::MotionCommand> commands;
};

// Runs the firmware on the simulated field for n cycles, writing each cycle's frame into dir
// (as grab names them) and keeping its percept.
Recorded record_sim(const std::string& dir, int n, bool png) {
    static fw::HalSet hal;
    static fw::Firmware fwm;
    hal::SimClock clock;
    hal::MonotonicClock meter;
    const fw::Config cfg = sim_config();
    std::string err;
    EXPECT_TRUE(hal.init(cfg, clock.now_us(), err)) << err;
    EXPECT_TRUE(fwm.init(cfg, clock, meter, hal.camera(), hal.base(), err)) << err;
    Recorded r;
    for (int i = 0; i < n; ++i) {
        fwm.run_cycle();
        const hal::CameraFrame& f = fwm.blackboard().frame;
        char name[128];
        std::snprintf(name, sizeof name, "/frame_%06d_%012lldus.%s", i, static_cast<long long>(f.t_capture_us),
                      png ? "png" : "ppm");
        const std::string path = dir + name;
        EXPECT_TRUE(png ? tools::write_png(path, f.image, err) : hal::replay::write_ppm(path.c_str(), f.image, err))
            << err;
        r.percepts.push_back(fwm.blackboard().percept);
        r.commands.push_back(fwm.blackboard().command);
    }
    return r;
}

Recorded replay(const std::string& path, int n, const char* port = "none") {
    static fw::HalSet hal;
    static fw::Firmware fwm;
    hal::SimClock clock(5'000'000);  // another start time: ages must still agree
    hal::MonotonicClock meter;
    fw::Config cfg = sim_config();
    cfg.camera.source = fw::CameraSource::replay;
    cfg.camera.replay_path = path;
    cfg.robot.port = port;
    std::string err;
    Recorded r;
    if (!hal.init(cfg, clock.now_us(), err) || !fwm.init(cfg, clock, meter, hal.camera(), hal.base(), err)) {
        ADD_FAILURE() << err;
        return r;
    }
    for (int i = 0; i < n; ++i) {
        fwm.run_cycle();
        r.percepts.push_back(fwm.blackboard().percept);
        r.commands.push_back(fwm.blackboard().command);
    }
    return r;
}

void expect_same_object(const vision::ObjectObservation& a, const vision::ObjectObservation& b, int i, const char* what) {
    EXPECT_EQ(a.seen, b.seen) << what << " cycle " << i;
    EXPECT_EQ(a.area_px, b.area_px) << what << " cycle " << i;
    EXPECT_EQ(a.x0, b.x0) << what << " cycle " << i;
    EXPECT_EQ(a.y1, b.y1) << what << " cycle " << i;
    EXPECT_FLOAT_EQ(a.bearing_deg, b.bearing_deg) << what << " cycle " << i;
    EXPECT_FLOAT_EQ(a.distance_cm, b.distance_cm) << what << " cycle " << i;
}

void expect_same_percepts(const Recorded& rec, const Recorded& rep) {
    ASSERT_EQ(rec.percepts.size(), rep.percepts.size());
    int balls = 0, lines = 0;
    for (std::size_t i = 0; i < rec.percepts.size(); ++i) {
        const vision::Percept& a = rec.percepts[i];
        const vision::Percept& b = rep.percepts[i];
        const int k = static_cast<int>(i);
        expect_same_object(a.ball, b.ball, k, "ball");
        expect_same_object(a.goal, b.goal, k, "goal");
        EXPECT_EQ(a.line_seen, b.line_seen) << "cycle " << k;
        EXPECT_FLOAT_EQ(a.line_features.ic_row, b.line_features.ic_row) << "cycle " << k;
        EXPECT_FLOAT_EQ(a.line_features.compactness, b.line_features.compactness) << "cycle " << k;
        EXPECT_EQ(a.wall.n, b.wall.n) << "cycle " << k;
        // Capture times keep their spacing (the replay starts at another clock reading).
        EXPECT_EQ(a.t_us - rec.percepts[0].t_us, b.t_us - rep.percepts[0].t_us) << "cycle " << k;
        balls += a.ball.seen;
        lines += a.line_seen;
    }
    EXPECT_GT(balls, 10);  // the comparison saw objects, not empty frames
}

TEST(Replay, PpmDirectoryGivesTheRecordedPercepts) {
    const std::string dir = temp_dir("ppm");
    const Recorded rec = record_sim(dir, 80, false);
    const Recorded rep = replay(dir, 80);
    expect_same_percepts(rec, rep);
}

TEST(Replay, PngDirectoryInADevelopmentBuild) {
    const std::string dir = temp_dir("png");
    const Recorded rec = record_sim(dir, 30, true);
    {
        // Without the OpenCV decoders (the onboard build) PNG frames are refused by name.
        fw::HalSet hal;
        fw::Config cfg = sim_config();
        cfg.camera.source = fw::CameraSource::replay;
        cfg.camera.replay_path = dir;
        cfg.robot.port = "none";
        std::string err;
        if (!hal::replay::find_decoder("png")) {
            EXPECT_FALSE(hal.init(cfg, 0, err));
            EXPECT_NE(err.find("PNG needs a development build"), std::string::npos) << err;
        }
    }
    tools::register_opencv_replay();
    expect_same_percepts(rec, replay(dir, 30));
}

TEST(Replay, WithTheSimulatedBaseTheCommandsMatchToo) {
    // port=sim: the simulated robot's odometry reaches the behaviours as when recorded, and the
    // commands agree as long as the replayed robot's base moves as the recorded one did.
    const std::string dir = temp_dir("simbase");
    const Recorded rec = record_sim(dir, 40, false);
    const Recorded rep = replay(dir, 40, "sim");
    expect_same_percepts(rec, rep);
    int same = 0;
    for (std::size_t i = 0; i < rec.commands.size(); ++i)
        same += rec.commands[i].active == rep.commands[i].active;
    EXPECT_GE(same, 35);
}

// A recording in memory with cycle times: frame i at cycle time t0 + i * step.
class FakeReader final : public hal::replay::FrameReader {
public:
    FakeReader(int n, hal::Micros step, bool cycle_times) : n_(n), step_(step), cycle_times_(cycle_times) {}
    bool next(hal::replay::ReplayFrame& out) override {
        if (i_ >= n_) return false;
        out.index = i_;
        out.t_cycle_us = cycle_times_ ? 1'000'000 + i_ * step_ : -1;
        out.t_capture_us = 1'000'000 + i_ * step_ - 30'000;
        out.image.set_size(160, 120);
        out.image.at(0, 0) = vision::Rgb8{static_cast<std::uint8_t>(i_), 0, 0};
        ++i_;
        return true;
    }
    const char* error() const override { return ""; }
    std::string describe() const override { return "fake"; }

private:
    int n_, i_ = 0;
    hal::Micros step_;
    bool cycle_times_;
};

TEST(ReplaySource, PacesByCycleTimesKeepingAges) {
    // Recorded every 2nd cycle at 17 Hz: each frame is held for two cycles (same sequence).
    hal::replay::ReplaySource src(std::make_unique<FakeReader>(4, 2 * 58824, true), 58824);
    volatile std::sig_atomic_t end = 0;
    src.set_end_flag(&end);
    hal::CameraFrame f;
    const hal::Micros t0 = 7'000'000;
    std::vector<int> shown;
    std::vector<std::uint32_t> seq;
    for (int c = 0; c < 8; ++c) {
        ASSERT_EQ(src.capture(f, t0 + c * 58824), hal::CaptureStatus::ok) << c;
        shown.push_back(f.image.at(0, 0).r);
        seq.push_back(f.sequence);
        EXPECT_EQ(t0 + c * 58824 - f.t_capture_us, 30'000 + (c % 2) * 58824) << c;  // the recorded age
    }
    EXPECT_EQ(shown, (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3}));
    EXPECT_EQ(seq[0], seq[1]);
    EXPECT_NE(seq[1], seq[2]);
    EXPECT_EQ(src.counters().repeated, 4u);
    EXPECT_EQ(end, 0);
    EXPECT_EQ(src.capture(f, t0 + 8 * 58824), hal::CaptureStatus::device_lost);
    EXPECT_TRUE(src.finished());
    EXPECT_EQ(end, 1);
}

TEST(ReplaySource, FasterRecordingSkipsToTheNewestDue) {
    // A 30 fps video at a 17 Hz loop: the newest frame due is shown, the others counted skipped.
    hal::replay::ReplaySource src(std::make_unique<FakeReader>(30, 33333, true), 58824);
    hal::CameraFrame f;
    int last = -1;
    for (int c = 0; c < 16; ++c) {
        ASSERT_EQ(src.capture(f, c * 58824), hal::CaptureStatus::ok);
        const int shown = f.image.at(0, 0).r;
        EXPECT_EQ(shown, static_cast<int>(c * 58824 / 33333)) << c;
        EXPECT_GT(shown, last);
        last = shown;
    }
    EXPECT_GT(src.counters().skipped, 5u);
}

TEST(ReplaySource, WithoutCycleTimesOneFrameACycle) {
    hal::replay::ReplaySource src(std::make_unique<FakeReader>(5, 33333, false), 58824);
    hal::CameraFrame f;
    for (int c = 0; c < 5; ++c) {
        ASSERT_EQ(src.capture(f, 100 + c * 58824), hal::CaptureStatus::ok);
        EXPECT_EQ(f.image.at(0, 0).r, c);
        EXPECT_EQ(f.t_capture_us, 100 + c * 33333);  // capture spacing kept, the first fresh
    }
    EXPECT_EQ(src.capture(f, 100 + 5 * 58824), hal::CaptureStatus::device_lost);
}

void write_file(const std::string& path, const std::string& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_TRUE(f);
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
}

TEST(Ppm, ErrorsNameTheFileAndByte) {
    const std::string dir = temp_dir("bad");
    vision::CaptureImage im;
    std::string err;
    write_file(dir + "/a.ppm", "P5\n160 120\n255\n");
    EXPECT_FALSE(hal::replay::read_ppm((dir + "/a.ppm").c_str(), im, err));
    EXPECT_NE(err.find("a.ppm: byte 0: not a binary PPM"), std::string::npos) << err;
    write_file(dir + "/b.ppm", "P6\n161 120\n255\n");
    EXPECT_FALSE(hal::replay::read_ppm((dir + "/b.ppm").c_str(), im, err));
    EXPECT_NE(err.find("integer multiple"), std::string::npos) << err;
    write_file(dir + "/c.ppm", "P6\n# comment\n160 120\n255\n" + std::string(100, 'x'));
    EXPECT_FALSE(hal::replay::read_ppm((dir + "/c.ppm").c_str(), im, err));
    EXPECT_NE(err.find("ends inside the raster"), std::string::npos) << err;
    write_file(dir + "/d.ppm", "P6\n160 120\n65535\n");
    EXPECT_FALSE(hal::replay::read_ppm((dir + "/d.ppm").c_str(), im, err));
    EXPECT_NE(err.find("byte 17: maxval"), std::string::npos) << err;
}

TEST(Ppm, DoubleSizeIsBoxFilteredAndRoundTrips) {
    const std::string dir = temp_dir("box");
    std::string px;
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
            px += static_cast<char>(x % 2 ? 100 : 50);  // 2x2 blocks average to 75
            px += static_cast<char>(y % 2 ? 10 : 20);   // ... 15
            px += static_cast<char>(200);
        }
    write_file(dir + "/big.ppm", "P6 320 240 255\n" + px);
    vision::CaptureImage im;
    std::string err;
    ASSERT_TRUE(hal::replay::read_ppm((dir + "/big.ppm").c_str(), im, err)) << err;
    EXPECT_EQ(im.width, 160);
    EXPECT_EQ(im.at(7, 9).r, 75);
    EXPECT_EQ(im.at(7, 9).g, 15);
    EXPECT_EQ(im.at(7, 9).b, 200);
    ASSERT_TRUE(hal::replay::write_ppm((dir + "/small.ppm").c_str(), im, err)) << err;
    vision::CaptureImage back;
    ASSERT_TRUE(hal::replay::read_ppm((dir + "/small.ppm").c_str(), back, err)) << err;
    EXPECT_EQ(back.at(159, 119).b, 200);
}

TEST(ReplayConfig, SourceReplayPathAndPortNone) {
    fw::Config c;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("t.ini", "[camera]\nsource = replay:/data/run 1\n[robot]\nport = none\n", c, err)) << err;
    EXPECT_EQ(c.camera.source, fw::CameraSource::replay);
    EXPECT_EQ(c.camera.replay_path, "/data/run 1");
    EXPECT_TRUE(c.robot.absent());
    fw::Config d;
    EXPECT_FALSE(fw::load_config_text("t.ini", "[camera]\nsource = replay:\n", d, err));
    EXPECT_NE(err.find("t.ini:2:"), std::string::npos) << err;
    EXPECT_FALSE(fw::load_config_text("t.ini", "[camera]\nsource = replay\n", d, err));
    EXPECT_FALSE(fw::load_config_text("t.ini", "[camera]\nsource = sim\nsource = replay:/x\n", d, err));
    EXPECT_NE(err.find("twice"), std::string::npos) << err;
}

TEST(ReplayConfig, PrintedConfigReadsBackWithThePath) {
    fw::Config c;
    c.camera.source = fw::CameraSource::replay;
    c.camera.replay_path = "/data/run 7";
    c.robot.port = "none";
    static char buf[65536] = {};
    std::FILE* f = fmemopen(buf, sizeof buf, "w");
    fw::print_config_reference(f, c);
    std::fclose(f);
    fw::Config back;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("printed.ini", buf, back, err)) << err;
    EXPECT_EQ(back.camera.source, fw::CameraSource::replay);
    EXPECT_EQ(back.camera.replay_path, "/data/run 7");
    EXPECT_EQ(back.robot.port, "none");
}

TEST(ReplayConfig, RefusedCombinationsSayWhy) {
    fw::HalSet hal;
    std::string err;
    fw::Config c = sim_config();
    c.robot.port = "none";  // no base with the simulated camera
    EXPECT_FALSE(hal.init(c, 0, err));
    EXPECT_NE(err.find("port=none"), std::string::npos) << err;
    c.camera.source = fw::CameraSource::replay;
    c.camera.replay_path = "/nonexistent/frames";
    EXPECT_FALSE(hal.init(c, 0, err));
    EXPECT_NE(err.find("/nonexistent/frames: no such file"), std::string::npos) << err;
    c.robot.port = "/dev/ttyS0";  // a real robot on recorded frames
    c.camera.replay_path = "/tmp";
    EXPECT_FALSE(hal.init(c, 0, err));
    EXPECT_NE(err.find("not this robot's view"), std::string::npos) << err;
}

}  // namespace
