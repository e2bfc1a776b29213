// logtool and experiments --record as a user runs them: a recorded run read back by info, csv,
// frames and plot; a damaged file named with its byte offset while the records around it are
// still read; a torn tail reported but not an error.
#include <gtest/gtest.h>

#include "tests/process.hpp"
#include "tests/repo_path.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "hal/log/format.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

using namespace hal::log;

using Exec = ProcessResult;
Exec run(const std::string& cmd) { return run_process(cmd); }

int lines_of(const std::string& path) {
    std::ifstream in(path);
    std::string l;
    int n = 0;
    while (std::getline(in, l)) ++n;
    return n;
}

// One recorded run of the onboard binary, shared by the tests below.
class Logtool : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new logtest::ScratchDir();
        const std::string cfg = dir_->path() + "/rec.ini";
        std::ofstream(cfg) << "[behaviors]\navoid_model = " << repo_path("models/avoid-sim.j48") << "\n[recorder]\nenabled = true\ndir = "
                           << dir_->path() << "/log\nframe_every = 20\n";
        const Exec r = run(bin_dir() + "/soccer --config " + cfg + " --cycles 200");
        ASSERT_EQ(r.status, 0) << r.out;
        const auto files = logtest::ScratchDir::list(dir_->path() + "/log");
        ASSERT_EQ(files.size(), 1u);
        log_ = files[0];
    }
    static void TearDownTestSuite() {
        for (const char* sub : {"/log", "/frames"}) {
            for (const std::string& f : logtest::ScratchDir::list(dir_->path() + sub)) unlink(f.c_str());
            rmdir((dir_->path() + sub).c_str());
        }
        delete dir_;
    }
    static logtest::ScratchDir* dir_;
    static std::string log_;
};
logtest::ScratchDir* Logtool::dir_ = nullptr;
std::string Logtool::log_;

TEST_F(Logtool, InfoNamesTheHeaderAndTheCounts) {
    const Exec r = run(bin_dir() + "/logtool info " + log_);
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("records: 200 cycle, 10 frame, 0 truth"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("avoid model " + repo_path("models/avoid-sim.j48") + ", sha256 "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("telemetry 500 us"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("closed cleanly"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("damage: 0 (0 CRC errors)"), std::string::npos) << r.out;
    const Exec c = run(bin_dir() + "/logtool info --config " + log_);
    EXPECT_NE(c.out.find("[recorder]\nenabled = true"), std::string::npos) << c.out;
}

TEST_F(Logtool, CsvHasNamedColumnsAndARowACycle) {
    const std::string csv = dir_->path() + "/a.csv";
    const Exec r = run(bin_dir() + "/logtool csv " + log_ + " --out " + csv);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(lines_of(csv), 201);
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    for (const char* col : {"cycle,", ",stage_capture_us,", ",ball_bearing_deg,", ",winner,", ",cmd_trans_mm_s,",
                            ",odo_x_mm,", ",left_stall,", ",link_ok,", ",safe_state,", ",dropped_records,"})
        EXPECT_NE(header.find(col), std::string::npos) << col;
    unlink(csv.c_str());
}

TEST_F(Logtool, FramesAndPlotWritePictures) {
    const std::string frames = dir_->path() + "/frames";
    const Exec r = run(bin_dir() + "/logtool frames " + log_ + " --out " + frames + " --every 2");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("5 frames"), std::string::npos) << r.out;
    const cv::Mat f = cv::imread(frames + "/frame-000000.png");
    ASSERT_FALSE(f.empty());
    EXPECT_EQ(f.cols, 2 * 160 * 3 + 8);
    const std::string png = dir_->path() + "/plot.png";
    const Exec p = run(bin_dir() + "/logtool plot " + log_ + " --out " + png);
    ASSERT_EQ(p.status, 0) << p.out;
    const cv::Mat img = cv::imread(png);
    EXPECT_EQ(img.cols, 1300);
    EXPECT_EQ(img.rows, 1400);
    unlink(png.c_str());
}

TEST_F(Logtool, ADamagedRecordIsNamedByItsByteAndTheOthersAreStillRead) {
    const logtest::ReadBack whole = logtest::read_all(log_);
    ASSERT_GT(whole.records.size(), 100u);
    const logtest::Rec& victim = whole.records[50];  // some record in the middle
    std::ifstream in(log_, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes[victim.offset + sizeof(RecordHeader) + 20] ^= 0x10;
    const std::string bad = dir_->path() + "/damaged.log";
    ASSERT_TRUE(logtest::write_file(bad, bytes));
    const Exec r = run(bin_dir() + "/logtool info " + bad);
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("byte " + std::to_string(victim.offset) + " of " + std::to_string(bytes.size()) + ": CRC mismatch"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("50 records before it read"), std::string::npos) << r.out;
    const std::string csv = dir_->path() + "/d.csv";
    const Exec c = run(bin_dir() + "/logtool csv " + bad + " --out " + csv);
    EXPECT_EQ(c.status, 1);
    const int cycles_lost = victim.type == RecordType::cycle ? 1 : 0;
    EXPECT_EQ(lines_of(csv), 201 - cycles_lost);  // the rest, after it too
    unlink(csv.c_str());
    unlink(bad.c_str());
}

TEST_F(Logtool, ATornTailIsReportedButReadsWhole) {
    std::ifstream in(log_, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.resize(bytes.size() - 30);  // into the end record
    const std::string cut = dir_->path() + "/cut.log";
    ASSERT_TRUE(logtest::write_file(cut, bytes));
    const Exec r = run(bin_dir() + "/logtool info " + cut);
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("torn record"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("no end record"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("records: 200 cycle"), std::string::npos) << r.out;
    unlink(cut.c_str());
}

TEST_F(Logtool, BadUsageAndMissingFilesExitTwo) {
    EXPECT_EQ(run(bin_dir() + "/logtool").status, 2);
    EXPECT_EQ(run(bin_dir() + "/logtool nope " + log_).status, 2);
    EXPECT_EQ(run(bin_dir() + "/logtool plot " + log_).status, 2);  // no --out
    const Exec r = run(bin_dir() + "/logtool info /no/such.log");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("/no/such.log"), std::string::npos);
}

TEST(ExperimentsRecord, OneTrialsLogCarriesTheGroundTruth) {
    logtest::ScratchDir dir;
    const std::string logdir = dir.path() + "/trial";
    const Exec r = run(bin_dir() + "/experiments --thesis --config config/soccer.ini --only 3 --render-scale 2 --no-pictures "
                      "--no-progress --record " + logdir);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto files = logtest::ScratchDir::list(logdir);
    ASSERT_EQ(files.size(), 1u);
    const logtest::ReadBack b = logtest::read_all(files[0]);
    EXPECT_TRUE(b.damage.empty());
    std::size_t cycles = 0, truth = 0;
    for (const logtest::Rec& rec : b.records) {
        if (rec.type == RecordType::cycle) ++cycles;
        if (rec.type == RecordType::truth) {
            TruthRecord t{};
            std::memcpy(&t, rec.payload.data(), sizeof t);
            EXPECT_EQ(t.cycle, truth);
            EXPECT_TRUE(t.ball_in_play);
            ++truth;
        }
    }
    EXPECT_GT(cycles, 10u);
    EXPECT_EQ(truth, cycles);
    const std::string csv = dir.path() + "/t.csv";
    ASSERT_EQ(run(bin_dir() + "/logtool csv " + logdir + " --out " + csv).status, 0);
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    EXPECT_NE(header.find(",truth_robot_x_cm,"), std::string::npos);
    unlink(csv.c_str());
    for (const std::string& f : files) unlink(f.c_str());
    rmdir(logdir.c_str());
    EXPECT_EQ(run(bin_dir() + "/experiments --record " + logdir).status, 2);  // needs --only
}

}  // namespace
