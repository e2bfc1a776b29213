// The onboard binary as an operator meets it: exit codes, FILE:LINE config errors, the stats
// table, and SIGINT/SIGTERM ending a real-time run cleanly with the motors commanded to zero.
#include <gtest/gtest.h>

#include "tests/process.hpp"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace {

std::string soccer_path() { return bin_dir() + "/soccer"; }

using Outcome = ProcessResult;
Outcome run(const std::string& args) { return run_process(soccer_path() + " " + args); }

std::string temp_ini(const std::string& text) {
    char name[] = "/tmp/soccer-cli-XXXXXX";
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    std::ofstream(name) << text;
    return name;
}

TEST(SoccerCli, SimulatedRunPrintsTheStatsTable) {
    const Outcome r = run("--config config/soccer.ini --cycles 40");
    ASSERT_EQ(r.status, 0) << r.out;
    for (const char* s : {"STAGE", "capture ", "classify ", "segment ", "arbitrate ", "actuate ", "LOOP ", "WAKE ",
                          "deadline misses", "simulated field:"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(SoccerCli, BadConfigExitsTwoWithFileAndLine) {
    const std::string ini = temp_ini("[loop]\nperiod_us = 58824\n[camera]\ntilt_deg = sideways\n");
    const Outcome r = run("--config " + ini + " --cycles 5");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find(ini + ":4: [camera] tilt_deg = \"sideways\": not a number"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("STAGE"), std::string::npos) << "nothing may start on a bad config";
    std::remove(ini.c_str());
}

TEST(SoccerCli, MissingAvoidModelExitsTwoAndNamesIt) {
    const std::string ini = temp_ini("[behaviors]\navoid_model = /nonexistent/tree.j48\n");
    const Outcome r = run("--config " + ini + " --cycles 5");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.out.find("/nonexistent/tree.j48"), std::string::npos) << r.out;
    std::remove(ini.c_str());
}

TEST(SoccerCli, BadArgumentsExitTwo) {
    EXPECT_EQ(run("--cycles many").status, 2);
    EXPECT_EQ(run("--no-such-flag").status, 2);
    EXPECT_EQ(run("stray").status, 2);
    EXPECT_EQ(run("--help").status, 0);
}

TEST(SoccerCli, PrintConfigIsAValidConfig) {
    const Outcome r = run("--print-config");
    ASSERT_EQ(r.status, 0);
    const std::string ini = temp_ini(r.out);
    const Outcome again = run("--config " + ini + " --cycles 3");
    EXPECT_EQ(again.status, 0) << again.out;
    std::remove(ini.c_str());
}

void signal_ends_run_cleanly(int sig) {
    int pipefd[2];
    ASSERT_EQ(pipe(pipefd), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        dup2(pipefd[1], 1);
        dup2(pipefd[1], 2);
        close(pipefd[0]);
        const std::string exe = soccer_path();
        execl(exe.c_str(), exe.c_str(), "--config", "config/soccer.ini", "--realtime", "--cycles", "0",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    close(pipefd[1]);
    usleep(700000);  // about a dozen real cycles
    kill(pid, sig);
    std::string out;
    char buf[4096];
    ssize_t k;
    while ((k = read(pipefd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(k));
    close(pipefd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st)) << out;
    EXPECT_EQ(WEXITSTATUS(st), 0) << out;
    EXPECT_NE(out.find("STAGE"), std::string::npos) << out;
    EXPECT_NE(out.find("safe states 1"), std::string::npos) << out;  // the exit's safe state
}

TEST(SoccerCli, SigintEndsARealtimeRunWithStatsAndExitZero) { signal_ends_run_cleanly(SIGINT); }
TEST(SoccerCli, SigtermEndsARealtimeRunWithStatsAndExitZero) { signal_ends_run_cleanly(SIGTERM); }

}  // namespace
