// The emulator's sonar: P2OS firing order and rate, per-array enable, only the discs fired since
// the last SIP in each SIP, and ranges ray cast against the simulated field's walls and ball.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal/p2os/sonar.hpp"
#include "hal/sim/world.hpp"
#include "tests/p2os/emu_harness.hpp"

using namespace p2os_test;

namespace {
std::vector<Sip> sips(const EmuHarness& h, std::size_t from = 0) {
    std::vector<Sip> r;
    for (std::size_t i = from; i < h.out.size(); ++i) {
        const auto& b = h.out[i].body;
        Sip s;
        if (!b.empty() && (b[0] == kSipStopped || b[0] == kSipMoving) && parse_sip(b.data(), b.size(), s) == SipStatus::ok)
            r.push_back(s);
    }
    return r;
}
double range_mm(const Sip& s, int number) {
    for (int k = 0; k < s.sonar_count; ++k)
        if (s.sonar_number[k] == number) return s.sonar_range[k] * P2dxParams{}.range_conv;
    return -1;
}
}  // namespace

TEST(EmuSonar, RayCastAgainstSegmentsAndACircle) {
    SonarScene s;
    s.segs[s.n_segs++] = {1000, -500, 1000, 500};
    EXPECT_NEAR(ray_range_mm(s, 0, 0, 0, 5000), 1000, 1e-9);
    EXPECT_NEAR(ray_range_mm(s, 0, 0, M_PI / 4, 5000), 5000, 1e-9) << "passes the segment's end";
    EXPECT_NEAR(ray_range_mm(s, 0, 0, M_PI, 5000), 5000, 1e-9) << "behind";
    s.circle_x = 400;
    s.circle_y = 0;
    s.circle_r = 100;
    EXPECT_NEAR(ray_range_mm(s, 0, 0, 0, 5000), 300, 1e-9);
    EXPECT_NEAR(ray_range_mm(s, 400, 0, 0, 5000), 0, 1e-9) << "inside the ball";
    // A transducer whose cone only grazes the wall still hears it: 30 deg beam.
    SonarScene w;
    w.segs[w.n_segs++] = {-5000, 600, 5000, 600};
    const double r0 = sonar_range_mm(w, 0, 0, 0, 0);  // sonar 0 looks left from (69, 136)
    EXPECT_NEAR(r0, 600 - 136, 1e-6);
    const double r1 = sonar_range_mm(w, 0, 0, 0, 1);  // 50 deg: the cone's edge at 65 deg
    EXPECT_NEAR(r1, (600 - 119) / std::sin(65 * M_PI / 180), 1e-6);
    EXPECT_EQ(sonar_range_mm(SonarScene{}, 0, 0, 0, 3), kSonarMaxRangeMm);
}

TEST(EmuSonar, FiringOrderRateAndOnlyFreshReadingsPerSip) {
    EmuHarness h;
    h.connect();
    EXPECT_EQ(h.emu.sonar_arrays(), 3) << "OPEN starts both arrays";
    const std::size_t from = h.out.size();
    h.run(3'200'000);
    const auto s = sips(h, from);
    ASSERT_GE(s.size(), 30u);
    std::vector<int> front, rear;
    int per_sip_max = 0;
    for (const Sip& x : s) {
        EXPECT_EQ(x.flags & 0x1E, 0x06) << "arrays 1 and 2 on";
        int f = 0, r = 0;
        for (int k = 0; k < x.sonar_count; ++k) {
            const int n = x.sonar_number[k];
            (n < 8 ? front : rear).push_back(n);
            (n < 8 ? f : r)++;
            EXPECT_NEAR(x.sonar_range[k] * 0.268, 5000, 0.2) << "nothing in 5 m: the maximum";
        }
        EXPECT_EQ(f, r);
        per_sip_max = std::max(per_sip_max, f);
        EXPECT_GE(f, 2);  // 100 ms SIP / 40 ms per disc
    }
    EXPECT_EQ(per_sip_max, 3);
    // 25 Hz per array: 80 firings in 3.2 s, in the default sequence 1-8 / 9-16.
    EXPECT_NEAR(static_cast<double>(front.size()), 80, 3);
    for (std::size_t i = 1; i < front.size(); ++i) {
        EXPECT_EQ(front[i], (front[i - 1] + 1) % 8);
        EXPECT_EQ(rear[i], 8 + (rear[i - 1] - 8 + 1) % 8);
    }
}

TEST(EmuSonar, PerArrayEnableAndTheSipCountFollows) {
    EmuHarness h;
    h.connect();
    h.cmd_int(kSonar, 0);
    std::size_t from = h.out.size();
    h.run(500'000);
    for (const Sip& x : sips(h, from)) {
        EXPECT_EQ(x.sonar_count, 0);
        EXPECT_EQ(x.flags & 0x1E, 0);
    }
    h.cmd_int(kSonar, 3);  // bit 0 on, array 1
    h.run(100'000);
    from = h.out.size();
    h.run(500'000);
    for (const Sip& x : sips(h, from)) {
        EXPECT_EQ(x.flags & 0x1E, 0x02);
        EXPECT_GE(x.sonar_count, 2);
        for (int k = 0; k < x.sonar_count; ++k) EXPECT_LT(x.sonar_number[k], 8);
    }
    h.cmd_int(kSonar, 5);  // array 2 on as well
    h.cmd_int(kSonar, 2);  // array 1 off
    h.run(100'000);
    from = h.out.size();
    h.run(500'000);
    for (const Sip& x : sips(h, from)) {
        EXPECT_EQ(x.flags & 0x1E, 0x04);
        for (int k = 0; k < x.sonar_count; ++k) EXPECT_GE(x.sonar_number[k], 8);
    }
    // POLLING re-sequences one array: only discs 3 and 4 (1-based) of the front fire.
    h.cmd_int(kSonar, 1);
    h.cmd_str(kPolling, "\x03\x04", 2);
    h.run(100'000);
    from = h.out.size();
    h.run(500'000);
    for (const Sip& x : sips(h, from))
        for (int k = 0; k < x.sonar_count; ++k)
            if (x.sonar_number[k] < 8) {
                EXPECT_TRUE(x.sonar_number[k] == 2 || x.sonar_number[k] == 3);
            }
}

TEST(EmuSonar, FrontOnlyRobotHasNoRearArray) {
    EmulatorConfig ec;
    ec.rear_sonar = false;
    EmuHarness h(ec);
    h.connect();
    h.run(300'000);
    EXPECT_EQ(h.emu.sonar_arrays(), 1);
    for (const Sip& x : sips(h))
        for (int k = 0; k < x.sonar_count; ++k) EXPECT_LT(x.sonar_number[k], 8);
}

TEST(EmuSonar, RangesFromTheFieldsWallsAndBall) {
    hal::sim::WorldConfig wc;
    wc.robot.watchdog_us = 3'600'000'000LL;
    wc.robot.command_latency_us = 0;
    hal::sim::World world(wc);
    EmuHarness h;
    world.reset(1, h.t);
    // Robot at the centre facing the solid end wall at x = -90 cm; ball out of every cone.
    ASSERT_TRUE(world.place_robot({0, 0, M_PI}));
    ASSERT_TRUE(world.place_ball(60, 0));
    h.emu.attach_world(&world);
    h.connect();
    h.run(400'000);
    std::vector<double> r(16, -1);
    for (const Sip& x : sips(h))
        for (int i = 0; i < 16; ++i)
            if (range_mm(x, i) >= 0) r[i] = range_mm(x, i);
    // Disc 3 at (166, 27) mm, 10 deg: its cone holds the wall's normal -> 900 - 166.
    EXPECT_NEAR(r[3], 734, 0.5);
    EXPECT_NEAR(r[4], 734, 0.5);
    // Discs 0 and 7 look sideways from 136 mm off the centre line at the walls at 60 cm.
    EXPECT_NEAR(r[0], 464, 0.5);
    EXPECT_NEAR(r[7], 464, 0.5);
    // The ball in front of discs 3 / 4: 50 cm ahead (radius 9.5 cm).
    ASSERT_TRUE(world.place_ball(-50, 0));
    h.run(400'000);
    for (const Sip& x : sips(h))
        for (int i = 0; i < 16; ++i)
            if (range_mm(x, i) >= 0) r[i] = range_mm(x, i);
    const double expect = std::hypot(500 - 166, 27) - 95;  // to the ball's near surface
    EXPECT_NEAR(r[3], expect, 1.5);
    EXPECT_NEAR(r[4], expect, 1.5);
    EXPECT_NEAR(r[0], 464, 0.5) << "the side discs do not see it";
}
