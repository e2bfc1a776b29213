// Crash safety, as the operator meets it: the onboard binary recording, killed with SIGKILL at a
// random moment, many times. Every file it left reads back with every record intact except, at
// most, a torn last one, which the reader detects and skips; the cycles are in order.
#include <gtest/gtest.h>

#include "tests/repo_path.hpp"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <dirent.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "hal/log/format.hpp"
#include "tests/recorder/log_test_util.hpp"

namespace {

using namespace hal::log;

// build/<arch>/tests/test_recorder -> build/<arch>/bin/soccer
std::string soccer_path() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return "soccer";
    std::string p(buf, static_cast<std::size_t>(n));
    p = p.substr(0, p.rfind('/'));
    p = p.substr(0, p.rfind('/'));
    return p + "/bin/soccer";
}

// Starts soccer on cfg (stdout and stderr to /dev/null); returns its pid.
pid_t start(const std::string& cfg) {
    const std::string bin = soccer_path();
    const pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen("/dev/null", "w", stderr);
        execl(bin.c_str(), bin.c_str(), "--config", cfg.c_str(), "--cycles", "0", "--realtime", nullptr);
        _exit(127);
    }
    return pid;
}

TEST(CrashSafety, KillDashNineAtRandomPointsLeavesEveryWrittenRecordReadable) {
    ASSERT_EQ(access(soccer_path().c_str(), X_OK), 0) << soccer_path() << " not built";
    constexpr int kKills = 24;
    std::mt19937 rng(20261219);
    int torn_tails = 0, kills = 0, with_cycles = 0, rotated = 0;
    std::uint64_t records = 0;
    const auto t_start = std::chrono::steady_clock::now();
    for (int k = 0; k < kKills; ++k) {
        // Bounded: the whole test stays within about ten seconds on a busy machine.
        if (std::chrono::steady_clock::now() - t_start > std::chrono::seconds(20)) break;
        logtest::ScratchDir dir;
        const std::string cfg = dir.path() + "/rec.ini";
        {
            // 100 Hz and a frame every cycle, drained 24 KiB a cycle: the disk always lags, so
            // the kill lands between the writes of a record as often as not; files rotate every
            // 256 KiB, so it also lands around a rotation. (--realtime may get
            // SCHED_FIFO as root: the loop sleeps most of each 10 ms period, even under ASan.)
            std::ofstream f(cfg);
            f << "[loop]\nperiod_us = 10000\n[behaviors]\navoid_model = " << repo_path("models/avoid-sim.j48") << "\n"
              << "[sim]\nrender_scale = 2\n"
              << "[recorder]\nenabled = true\ndir = " << dir.path() << "/log\nframe_every = 1\n"
              << "drain_bytes = 24576\nfile_bytes = 262144\n";
        }
        const pid_t pid = start(cfg);
        ASSERT_GT(pid, 0);
        // Start-up (model, vision tables) takes a while: the random point is counted from the
        // moment the log directory appears, so it falls anywhere from the first header on.
        const std::string logdir = dir.path() + "/log";
        for (int w = 0; w < 400 && access(logdir.c_str(), F_OK) != 0; ++w)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 400000)(rng)));
        ASSERT_EQ(kill(pid, SIGKILL), 0);
        int st = 0;
        ASSERT_EQ(waitpid(pid, &st, 0), pid);
        ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << "soccer exited by itself, status " << st;
        ++kills;

        std::vector<std::string> files;
        {
            DIR* d = opendir(logdir.c_str());
            ASSERT_NE(d, nullptr) << "no log directory after " << k << " kills";
            while (dirent* e = readdir(d))
                if (e->d_name[0] != '.') files.push_back(logdir + "/" + e->d_name);
            closedir(d);
            std::sort(files.begin(), files.end());
        }
        ASSERT_FALSE(files.empty());
        if (files.size() > 1) ++rotated;
        std::uint64_t last_cycle = 0;
        bool any_cycle = false;
        for (std::size_t i = 0; i < files.size(); ++i) {
            const logtest::ReadBack b = logtest::read_all(files[i]);
            ASSERT_TRUE(b.opened);
            const bool last_file = i + 1 == files.size();
            // Only the file being written when the kill came may end torn, and only at its end.
            if (!last_file) {
                EXPECT_TRUE(b.damage.empty()) << files[i];
            }
            ASSERT_LE(b.damage.size(), 1u) << files[i];
            if (!b.damage.empty()) {
                EXPECT_EQ(b.damage_kind[0], ReadStatus::torn) << files[i] << " at " << b.damage[0];
                const std::uint64_t end_of_intact =
                    b.records.empty() ? 0 : b.records.back().offset + sizeof(RecordHeader) + b.records.back().payload.size();
                EXPECT_EQ(b.damage[0], end_of_intact) << files[i];
                ++torn_tails;
            }
            if (!b.records.empty()) {
                EXPECT_EQ(b.records.front().type, RecordType::file_header) << files[i];
            }
            for (const logtest::Rec& r : b.records) {
                ++records;
                if (r.type != RecordType::cycle) continue;
                CycleRecord c{};
                std::memcpy(&c, r.payload.data(), sizeof c);
                if (any_cycle) {
                    EXPECT_GT(c.cycle, last_cycle) << files[i];
                }
                last_cycle = c.cycle;
                any_cycle = true;
            }
        }
        if (any_cycle) ++with_cycles;
        // The scratch directory's own cleanup does not descend: remove the log files here.
        for (const std::string& f : files) unlink(f.c_str());
        rmdir((dir.path() + "/log").c_str());
        unlink(cfg.c_str());
    }
    EXPECT_GE(kills, 10);
    EXPECT_GE(with_cycles, kills / 2);  // a kill in the first header leaves no cycle: fine, but not mostly
    // The disk lags on purpose: most kills leave a record half written, and each was caught.
    EXPECT_GE(torn_tails, 1);
    std::printf("crash safety: %d kills (%d after cycles were recorded, %d after a rotation), %d torn tails detected "
                "and skipped, %llu intact records read\n",
                kills, with_cycles, rotated, torn_tails, static_cast<unsigned long long>(records));
}

}  // namespace
