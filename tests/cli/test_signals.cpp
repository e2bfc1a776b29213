// Every stop signal against the emulated Pioneer on a real pty, as an operator meets them: the
// soccer binary is started on the "device" (the emulator's pty, HIL set-up), connects, drives;
// SIGINT, SIGTERM, SIGHUP or SIGQUIT must leave it commanding zero, then ENABLE 0 then CLOSE at
// the robot, the stats printed and exit 0. SIGPIPE (stdout gone) must not kill it. ~2 s each.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "hal/clock.hpp"
#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"

namespace {

using hal::Micros;

std::string exe_dir_soccer() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/')) + "/bin/soccer";
}

struct SignalRun {
    int status = -1;
    std::string out;
    bool connected = false;
    hal::p2os::PioneerEmulator emu;
    std::uint8_t hist[hal::p2os::PioneerEmulator::kHistory];
    std::size_t hist_n = 0;
};

// Starts soccer on the emulator's pty (HIL set-up), steps the emulator meanwhile, sends sig once
// the robot is enabled and moving, and keeps stepping until soccer exits (or 10 s). With
// close_stdout the parent closes the read end at once: every write to stdout is a SIGPIPE.
void run_and_signal(SignalRun& r, int sig, bool close_stdout) {
    ASSERT_TRUE(r.emu.open_pty(nullptr)) << r.emu.error();
    char ini[] = "/tmp/soccer-sig-XXXXXX";
    const int fd = mkstemp(ini);
    ASSERT_GE(fd, 0);
    close(fd);
    std::ofstream(ini) << "[loop]\nrealtime = true\n[robot]\nport = " << r.emu.slave_path()
                       << "\n[camera]\nsource = sim-odometry\n[rt]\npriority = 0\nlock_memory = false\n";
    int pipefd[2];
    ASSERT_EQ(pipe(pipefd), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        dup2(pipefd[1], 1);
        dup2(pipefd[1], 2);
        close(pipefd[0]);
        const std::string exe = exe_dir_soccer();
        execl(exe.c_str(), exe.c_str(), "--config", ini, "--cycles", "0", "--status", static_cast<char*>(nullptr));
        _exit(127);
    }
    close(pipefd[1]);
    if (close_stdout) close(pipefd[0]);
    else fcntl(pipefd[0], F_SETFL, O_NONBLOCK);
    hal::MonotonicClock clk;
    const Micros start = clk.now_us();
    bool sent = false;
    int st = 0;
    while (clk.now_us() - start < 10'000'000) {
        r.emu.step(clk.now_us());
        if (!close_stdout) {
            char buf[4096];
            ssize_t k;
            while ((k = read(pipefd[0], buf, sizeof buf)) > 0) r.out.append(buf, static_cast<std::size_t>(k));
        }
        const bool moving = r.emu.trans_setpoint_mm_s() != 0 || r.emu.rot_setpoint_deg_s() != 0;
        if (!sent && r.emu.motors_enabled() && moving) {
            r.connected = true;
            kill(pid, sig);
            sent = true;
        }
        if (waitpid(pid, &st, WNOHANG) == pid) {
            r.status = st;
            break;
        }
        usleep(2000);
    }
    if (r.status == -1) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
    }
    for (int i = 0; i < 20; ++i) {  // what is still on the line
        r.emu.step(clk.now_us());
        usleep(1000);
    }
    if (!close_stdout) {
        char buf[4096];
        ssize_t k;
        while ((k = read(pipefd[0], buf, sizeof buf)) > 0) r.out.append(buf, static_cast<std::size_t>(k));
        close(pipefd[0]);
    }
    r.hist_n = r.emu.history(r.hist, sizeof r.hist);
    std::remove(ini);
}

void expect_clean_stop(const SignalRun& r, const char* name) {
    ASSERT_TRUE(r.connected) << name << ": never connected\n" << r.out;
    ASSERT_TRUE(WIFEXITED(r.status)) << name << " killed it (signal " << WTERMSIG(r.status) << ")\n" << r.out;
    EXPECT_EQ(WEXITSTATUS(r.status), 0) << r.out;
    EXPECT_FALSE(r.emu.motors_enabled()) << name;
    EXPECT_EQ(r.emu.link(), hal::p2os::EmuLink::waiting) << name << ": the robot was not closed";
    EXPECT_EQ(r.emu.trans_setpoint_mm_s(), 0) << name;
    EXPECT_EQ(r.emu.rot_setpoint_deg_s(), 0) << name;
    ASSERT_GE(r.hist_n, 2u);
    EXPECT_EQ(r.hist[r.hist_n - 2], hal::p2os::kEnable) << name << ": ENABLE (0) before CLOSE";
    EXPECT_EQ(r.hist[r.hist_n - 1], hal::p2os::kClose) << name;
}

class StopSignal : public testing::TestWithParam<int> {};

TEST_P(StopSignal, SafeStateStatsEnable0CloseAndExitZero) {
    auto run = std::make_unique<SignalRun>();  // the emulator is big: off the stack
    SignalRun& r = *run;
    const int sig = GetParam();
    run_and_signal(r, sig, false);
    expect_clean_stop(r, strsignal(sig));
    const std::string name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "SIGQUIT";
    EXPECT_NE(r.out.find("soccer: " + name + ": safe state, stopping"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("STAGE"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("exit ENABLE 0 + CLOSE sent"), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignal, testing::Values(SIGINT, SIGTERM, SIGHUP, SIGQUIT),
                         [](const testing::TestParamInfo<int>& i) {
                             return std::string(i.param == SIGINT    ? "SIGINT"
                                                : i.param == SIGTERM ? "SIGTERM"
                                                : i.param == SIGHUP  ? "SIGHUP"
                                                                     : "SIGQUIT");
                         });

TEST(StopSignal, SigpipeIsIgnoredAndSigtermStillStopsCleanly) {
    auto run = std::make_unique<SignalRun>();
    SignalRun& r = *run;
    run_and_signal(r, SIGTERM, true);  // stdout closed: the status lines raise SIGPIPE
    expect_clean_stop(r, "SIGTERM with stdout closed");
}

}  // namespace
