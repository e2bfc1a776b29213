// The firmware's live socket ([viewer] socket): nothing listens by default; when set, the
// telemetry stage serves its newest cycle to a client without blocking, a client that does not
// read misses records (counted) instead of stalling the loop, and tools/viewer --connect shows
// what a running firmware sees.
#include <gtest/gtest.h>

#include "tests/repo_path.hpp"
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/live_view.hpp"

namespace {

int connect_to(const std::string& path) {
    const int fd = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strcpy(a.sun_path, path.c_str());
    if (connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

struct Rig {
    fw::Config cfg;
    hal::SimClock clock;
    hal::MonotonicClock meter;
    std::unique_ptr<fw::HalSet> hal = std::make_unique<fw::HalSet>();
    std::unique_ptr<fw::Firmware> fwm = std::make_unique<fw::Firmware>();
    Rig() {
        cfg.behaviors.avoid_model = "models/avoid-sim.j48";
        std::string err;
        EXPECT_TRUE(hal->init(cfg, 0, err)) << err;
        EXPECT_TRUE(fwm->init(cfg, clock, meter, hal->camera(), hal->base(), err)) << err;
    }
};

TEST(LiveView, OffByDefault) {
    fw::Config c;
    EXPECT_EQ(c.viewer.socket, "off");
    std::string err;
    ASSERT_TRUE(fw::load_config("config/soccer.ini", c, err)) << err;
    EXPECT_EQ(c.viewer.socket, "off");  // make run's config serves nothing
}

TEST(LiveView, ServesTheNewestCycleWithoutBlocking) {
    const std::string path = "/tmp/test_live_" + std::to_string(getpid()) + ".sock";
    Rig rig;
    auto live = std::make_unique<fw::LiveServer>();
    std::string err;
    ASSERT_TRUE(live->open(path.c_str(), err)) << err;
    live->attach(rig.fwm->executive());
    rig.fwm->blackboard().live = live.get();
    const int c = connect_to(path);
    ASSERT_GE(c, 0);
    // One record each time the telemetry stage runs (its rate divider in the cycle table),
    // read here after every cycle: none lost, the last one the blackboard of that cycle.
    auto rec = std::make_unique<fw::LiveRecord>();
    int received = 0;
    std::uint64_t served_before = 0;
    for (int i = 0; i < 40; ++i) {
        rig.fwm->run_cycle();
        const bool served = live->sent() > served_before;
        served_before = live->sent();
        while (recv(c, rec.get(), sizeof *rec, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof *rec)) ++received;
        if (!served) continue;
        const fw::Blackboard& bb = rig.fwm->blackboard();
        ASSERT_EQ(rec->magic, fw::kLiveMagic);
        EXPECT_EQ(rec->ball.seen, bb.percept.ball.seen);
        EXPECT_FLOAT_EQ(rec->ball.bearing_deg, bb.percept.ball.bearing_deg);
        EXPECT_FLOAT_EQ(rec->ball.distance_cm, bb.percept.ball.distance_cm);
        EXPECT_EQ(rec->goal.seen, bb.percept.goal.seen);
        EXPECT_EQ(rec->active, static_cast<std::uint8_t>(bb.command.active));
        EXPECT_EQ(rec->trans_mm_s, bb.command.trans_mm_s);
        EXPECT_EQ(rec->capture_us, bb.frame.t_capture_us);
        ASSERT_EQ(rec->width, 160);
        EXPECT_EQ(0, std::memcmp(rec->rgb + 3 * (60 * 160 + 80), &bb.frame.image.at(80, 60), 3));
    }
    EXPECT_EQ(live->accepted(), 1u);
    EXPECT_EQ(static_cast<std::uint64_t>(received), live->sent());
    EXPECT_EQ(live->missed(), 0u);
    EXPECT_GE(received, 2);
    EXPECT_EQ(rec->ball.seen, 1);  // the default start: the ball ahead
    EXPECT_EQ(rec->stage_count, fw::kCycleStages);
    EXPECT_STREQ(rec->stage_name[0], "capture");
    EXPECT_EQ(rec->budget_us[0], fw::kCycle[0].budget_us);
    EXPECT_NE(rec->stage_us[0], 0xFFFFFFFFu);  // capture ran since the previous record
    // A client that never reads: the loop goes on, records are missed and counted.
    for (int i = 0; i < 17 * 200; ++i) rig.fwm->run_cycle();
    EXPECT_GT(live->missed(), 0u);
    EXPECT_EQ(live->clients(), 1);
    close(c);
    for (int i = 0; i < 17 * 2; ++i) rig.fwm->run_cycle();
    EXPECT_EQ(live->clients(), 0);  // a client that went away is dropped
    live->close();
    EXPECT_NE(access(path.c_str(), F_OK), 0);  // the socket file is removed
}

std::string build_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    p = p.substr(0, p.rfind('/'));
    return p.substr(0, p.rfind('/'));
}

TEST(LiveView, ABadSocketPathStopsStartUp) {
    const std::string ini = "/tmp/test_live_bad_" + std::to_string(getpid()) + ".ini";
    std::FILE* f = std::fopen(ini.c_str(), "w");
    ASSERT_TRUE(f);
    std::fprintf(f, "[behaviors]\navoid_model = %s\n[viewer]\nsocket = /nonexistent/dir/s.sock\n",
                 repo_path("models/avoid-sim.j48").c_str());
    std::fclose(f);
    std::string out;
    std::FILE* p = popen((build_dir() + "/bin/soccer --config " + ini + " --cycles 5 2>&1").c_str(), "r");
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
    const int st = pclose(p);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << out;
    EXPECT_NE(out.find("[viewer] socket=/nonexistent/dir/s.sock: No such file or directory"), std::string::npos) << out;
    EXPECT_EQ(out.find("cycles"), std::string::npos) << "no cycle may run: " << out;
    unlink(ini.c_str());
}

TEST(LiveView, ViewerConnectsToARunningFirmware) {
    const std::string b = build_dir();
    const std::string sock = "/tmp/test_live_fw_" + std::to_string(getpid()) + ".sock";
    const std::string ini = "/tmp/test_live_fw_" + std::to_string(getpid()) + ".ini";
    std::FILE* f = std::fopen(ini.c_str(), "w");
    ASSERT_TRUE(f);
    std::fprintf(f, "[behaviors]\navoid_model = %s\n[viewer]\nsocket = %s\n", repo_path("models/avoid-sim.j48").c_str(),
                 sock.c_str());
    std::fclose(f);
    const pid_t pid = fork();
    if (pid == 0) {
        const std::string s = b + "/bin/soccer";
        std::freopen("/dev/null", "w", stdout);
        execl(s.c_str(), s.c_str(), "--config", ini.c_str(), "--realtime", "--cycles", "120", static_cast<char*>(nullptr));
        _exit(127);
    }
    for (int i = 0; i < 100 && access(sock.c_str(), F_OK) != 0; ++i) usleep(50000);
    ASSERT_EQ(access(sock.c_str(), F_OK), 0) << "the firmware did not open " << sock;
    std::string out;
    {
        std::FILE* v = popen((b + "/bin/viewer --headless --connect " + sock + " --cycles 2 --save /tmp/test_live_fw.png 2>&1").c_str(), "r");
        char buf[4096];
        std::size_t k;
        while ((k = std::fread(buf, 1, sizeof buf, v)) > 0) out.append(buf, k);
        EXPECT_EQ(pclose(v), 0) << out;
    }
    kill(pid, SIGTERM);
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << st;
    EXPECT_NE(out.find("viewer: 2 cycles"), std::string::npos) << out;
    EXPECT_NE(out.find("ball +"), std::string::npos) << out;  // the ball ahead at the start
    unlink(ini.c_str());
}

}  // namespace
