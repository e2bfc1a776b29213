// Start-up order of the onboard binary, and its refusals of bad files and arguments: every file
// is read and checked before any device is opened, so a bad avoid model stops `soccer` with
// zero bytes reaching the robot (a P2OS emulator on a pty stands for it), while a good model
// connects to the same emulator (the control that shows the rig sees packets).
#include <gtest/gtest.h>

#include "tests/repo_path.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/config.hpp"
#include "firmware/ini_text.hpp"
#include "hal/clock.hpp"
#include "hal/p2os/emulator.hpp"

namespace {

// build/<arch>/tests/test_cli -> build/<arch>/bin/soccer
std::string soccer_exe() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/')) + "/bin/soccer";
}

std::string temp_path(const char* what) {
    static int n = 0;
    return "/tmp/soccer-startup-" + std::to_string(getpid()) + "-" + std::to_string(n++) + what;
}

std::string write_file(const char* what, const std::string& text) {
    const std::string p = temp_path(what);
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

struct Outcome {
    int status = -1;
    std::string out;
    std::uint64_t packets = 0, bytes = 0;  // what reached the emulator
    // With a signal: ms from the signal to zero setpoints at the robot, to motors disabled
    // (ENABLE 0), to the robot's own watchdog stopping it, and to the process's exit (-1: never).
    double zero_ms = -1, disabled_ms = -1, watchdog_ms = -1, exit_ms = -1;
};

struct Signal {
    int sig = 0;  // 0: none
    hal::Micros after_driving_us = 1'000'000;  // sent this long after the robot first drives
};

// Runs soccer with args (output captured) while stepping emu every 2 ms, up to 20 s; with a
// signal, keeps stepping the emulator 3 s after the exit to see what the robot does.
Outcome run_with(hal::p2os::PioneerEmulator* emu, const std::vector<std::string>& args, Signal signal = {}) {
    Outcome r;
    int fds[2];
    if (pipe(fds) != 0) return r;
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(fds[1], 1);
        dup2(fds[1], 2);
        close(fds[0]);
        const std::string exe = soccer_exe();
        std::vector<char*> argv{const_cast<char*>(exe.c_str())};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    close(fds[1]);
    hal::MonotonicClock clk;
    const hal::Micros end = clk.now_us() + 20'000'000;
    int st = 0;
    hal::Micros t_driving = -1, t_sig = -1;
    const auto ms_since = [&](hal::Micros t) { return (clk.now_us() - t) * 1e-3; };
    const auto watch = [&] {
        if (!emu) return;
        emu->step(clk.now_us());
        const bool moving = emu->trans_setpoint_mm_s() != 0 || emu->rot_setpoint_deg_s() != 0;
        if (moving && t_driving < 0) t_driving = clk.now_us();
        if (t_sig < 0) return;
        if (r.zero_ms < 0 && !moving) r.zero_ms = ms_since(t_sig);
        if (r.disabled_ms < 0 && !emu->motors_enabled()) r.disabled_ms = ms_since(t_sig);
        if (r.watchdog_ms < 0 && emu->watchdog_tripped()) r.watchdog_ms = ms_since(t_sig);
    };
    while (waitpid(pid, &st, WNOHANG) == 0) {
        watch();
        if (signal.sig && t_sig < 0 && t_driving >= 0 && clk.now_us() - t_driving >= signal.after_driving_us) {
            kill(pid, signal.sig);
            t_sig = clk.now_us();
        }
        if (clk.now_us() > end) {
            kill(pid, SIGKILL);
            waitpid(pid, &st, 0);
            break;
        }
        usleep(2000);
    }
    if (t_sig >= 0) {
        r.exit_ms = ms_since(t_sig);
        const hal::Micros after = clk.now_us() + 3'000'000;
        while (clk.now_us() < after) {
            watch();
            usleep(2000);
        }
    }
    char buf[4096];
    ssize_t k;
    while ((k = read(fds[0], buf, sizeof buf)) > 0) r.out.append(buf, static_cast<std::size_t>(k));
    close(fds[0]);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (emu) {
        emu->step(clk.now_us());
        r.packets = emu->counters().packets_in;
        r.bytes = emu->rx_counters().bytes_in;
    }
    return r;
}

// The hardware-in-the-loop set-up against the emulator standing for the Pioneer on a serial device.
std::string serial_config(const std::string& port, const std::string& model) {
    return "[loop]\nrealtime = true\n[camera]\nsource = sim-odometry\n[robot]\nport = " + port +
           "\n[behaviors]\navoid_model = " + model + "\n";
}

struct StartupOrder : ::testing::Test {
    void SetUp() override { ASSERT_TRUE(emu.open_pty(link.c_str())) << emu.error(); }
    void TearDown() override {
        unlink(link.c_str());
        for (const std::string& f : files) unlink(f.c_str());
    }
    std::string file(const char* what, const std::string& text) {
        files.push_back(write_file(what, text));
        return files.back();
    }
    std::string link = temp_path(".pty");
    hal::p2os::PioneerEmulator emu;
    std::vector<std::string> files;
};

TEST_F(StartupOrder, ABadModelStopsStartUpBeforeAnyByteReachesTheRobot) {
    const std::string bad[] = {
        "J48 pruned tree\n------------------\n\ndsrRow21 <= 31: 1 (2.0)\nno such line\n",  // malformed
        "J48 pruned tree\n------------------\n\nnoSuchFeature <= 31: 1 (2.0)\nnoSuchFeature > 31: 0 (3.0)\n",
        "",  // empty
    };
    for (const std::string& text : bad) {
        const std::string model = file(".j48", text);
        const std::string ini = file(".ini", serial_config(link, model));
        const Outcome r = run_with(&emu, {"--config", ini, "--cycles", "20"});
        EXPECT_EQ(r.status, 2) << r.out;
        EXPECT_NE(r.out.find(model), std::string::npos) << "the error names the model file\n" << r.out;
        EXPECT_EQ(r.bytes, 0u) << r.out;
        EXPECT_EQ(r.packets, 0u) << r.out;
    }
    // A directory and a missing file as the model: the same.
    for (const std::string& model : {std::string("/tmp"), temp_path(".missing")}) {
        const std::string ini = file(".ini", serial_config(link, model));
        const Outcome r = run_with(&emu, {"--config", ini, "--cycles", "20"});
        EXPECT_EQ(r.status, 2) << r.out;
        EXPECT_EQ(r.bytes, 0u) << r.out;
    }
}

TEST_F(StartupOrder, AGoodModelConnectsToTheSameRobot) {
    const std::string ini = file(".ini", serial_config(link, repo_path("models/avoid-thesis.j48")));
    const Outcome r = run_with(&emu, {"--config", ini, "--cycles", "10"});
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_GT(r.packets, 3u) << r.out;  // the sync handshake at least
}

// Signals, measured against the emulator standing for the Pioneer on a serial device.
TEST_F(StartupOrder, SigintAndSigtermStopTheRobotAndDisableItsMotors) {
    const std::string ini = file(".ini", serial_config(link, repo_path("models/avoid-thesis.j48")));
    for (int sig : {SIGINT, SIGTERM}) {
        const Outcome r = run_with(&emu, {"--config", ini, "--cycles", "0"}, Signal{sig});
        std::printf("fault-table: %-16s zero at the robot %.0f ms, motors disabled %.0f ms, exit %.0f ms after the "
                    "signal\n", sig == SIGINT ? "SIGINT" : "SIGTERM", r.zero_ms, r.disabled_ms, r.exit_ms);
        EXPECT_EQ(r.status, 0) << r.out;
        EXPECT_NE(r.out.find("ENABLE 0 + CLOSE sent"), std::string::npos) << r.out;
        ASSERT_GE(r.zero_ms, 0) << r.out;
        EXPECT_LE(r.zero_ms, 200);
        ASSERT_GE(r.disabled_ms, 0) << r.out;
        EXPECT_LE(r.disabled_ms, 600);
        EXPECT_LT(r.watchdog_ms, 0) << "stopped by the firmware, not by the robot's watchdog";
    }
}

TEST_F(StartupOrder, SigkillLeavesTheRobotToItsOwnWatchdog) {
    // Nothing in a process can answer SIGKILL: the robot's P2OS watchdog (2 s without a
    // command) is what stops it. The table states this; this test measures it.
    const std::string ini = file(".ini", serial_config(link, repo_path("models/avoid-thesis.j48")));
    const Outcome r = run_with(&emu, {"--config", ini, "--cycles", "0"}, Signal{SIGKILL});
    std::printf("fault-table: %-16s zero at the robot %.0f ms (its own watchdog), exit %.0f ms after the signal\n",
                "SIGKILL", r.watchdog_ms, r.exit_ms);
    EXPECT_EQ(r.status, 128 + SIGKILL);
    ASSERT_GE(r.watchdog_ms, 0);
    EXPECT_GE(r.watchdog_ms, 1800);
    EXPECT_LE(r.watchdog_ms, 2300);
}

TEST(SoccerRefuses, ADirectoryAnEmptyFileOrANulByteAsConfig) {
    Outcome r = run_with(nullptr, {"--config", "/tmp", "--cycles", "1"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("/tmp: is a directory, not a file"), std::string::npos) << r.out;

    const std::string empty = write_file(".ini", "; nothing set\n");
    r = run_with(nullptr, {"--config", empty, "--cycles", "1"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find(empty + ": empty config"), std::string::npos) << r.out;
    r = run_with(nullptr, {"--config", empty, "--defaults", "--cycles", "1"});
    EXPECT_EQ(r.status, 0) << r.out;

    const std::string nul = write_file(".ini", std::string("[loop]\ncycles = 1\0period_us = 1000\n", 35));
    r = run_with(nullptr, {"--config", nul, "--cycles", "1"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find(nul + ":2: NUL byte 0x00 at column 11"), std::string::npos) << r.out;
    unlink(empty.c_str());
    unlink(nul.c_str());
}

TEST(SoccerRefuses, NumericArgumentsOutOfRangeExitTwo) {
    for (const char* bad : {"99999999999999999999", "9223372036854775808", "1000000000001", "-1", "+5", " 5", "5 ",
                            "0x10", "1e3", ""}) {
        const Outcome r = run_with(nullptr, {"--cycles", bad});
        EXPECT_EQ(r.status, 2) << "--cycles \"" << bad << "\"\n" << r.out;
        EXPECT_NE(r.out.find("not an integer in [0, 1000000000000]"), std::string::npos) << r.out;
    }
    EXPECT_EQ(run_with(nullptr, {"--cycles", "2"}).status, 0);
}

TEST(SoccerPrintConfig, AwkwardValuesReadBackThroughTheBinary) {
    const std::string port = "/dev/serial/by-id/usb-Prolific_Technology_Inc._USB-Serial_Controller_D-if00-port0;#x";
    const std::string ini = write_file(".ini", "[robot]\nport = " + fw::ini_quote(port) + "\n");
    const Outcome r = run_with(nullptr, {"--config", ini, "--print-config"});
    ASSERT_EQ(r.status, 0) << r.out;
    fw::Config c;
    std::string err;
    ASSERT_TRUE(fw::load_config_text("printed", r.out, c, err)) << err;
    EXPECT_EQ(c.robot.port, port);
    unlink(ini.c_str());
}

}  // namespace
