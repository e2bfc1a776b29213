// The static-memory rule for replay and the live view: after init, replaying a PPM directory with
// no base, and serving a connected viewer from the telemetry stage, allocate nothing.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "firmware/live_view.hpp"
#include "hal/replay/ppm.hpp"
#include "tests/alloc/alloc_counter.hpp"

namespace {

TEST(StaticMemory, ReplayAndLiveViewRunWithoutAllocating) {
    static fw::HalSet hal_set;
    static fw::Firmware firmware;
    std::string err;
    // 120 frames of the simulated field as PPM files.
    char tmpl[] = "/tmp/test_alloc_replay_XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    {
        hal::SimClock clock;
        fw::Config cfg;
        ASSERT_TRUE(hal_set.init(cfg, clock.now_us(), err)) << err;
        ASSERT_TRUE(firmware.init(cfg, clock, clock, hal_set.camera(), hal_set.base(), err)) << err;
        for (int i = 0; i < 120; ++i) {
            firmware.run_cycle();
            char name[64];
            std::snprintf(name, sizeof name, "/f_%04d.ppm", i);
            ASSERT_TRUE(hal::replay::write_ppm((dir + name).c_str(), firmware.blackboard().frame.image, err)) << err;
        }
    }
    hal::SimClock clock;
    fw::Config cfg;
    cfg.camera.source = fw::CameraSource::replay;
    cfg.camera.replay_path = dir;
    cfg.robot.port = "none";
    ASSERT_TRUE(hal_set.init(cfg, clock.now_us(), err)) << err;
    ASSERT_TRUE(firmware.init(cfg, clock, clock, hal_set.camera(), hal_set.base(), err)) << err;
    static fw::LiveServer live;
    const std::string sock = dir + "/live.sock";
    ASSERT_TRUE(live.open(sock.c_str(), err)) << err;
    live.attach(firmware.executive());
    firmware.blackboard().live = &live;
    const int c = socket(AF_UNIX, SOCK_SEQPACKET, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strcpy(a.sun_path, sock.c_str());
    ASSERT_EQ(connect(c, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
    firmware.run(18, nullptr);  // warm-up: the client is accepted in the first telemetry run
    ASSERT_EQ(live.accepted(), 1u);
    long allocations = 0;
    {
        alloc_counter::Scope scope;
        firmware.run(100, nullptr);
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(hal_set.replay()->counters().delivered, 118u);
    EXPECT_GE(live.sent(), 1u);
    EXPECT_GE(live.sent() + live.missed(), 6u);  // a client that never reads fills its buffer: missed
    close(c);
    live.close();
}

}  // namespace
