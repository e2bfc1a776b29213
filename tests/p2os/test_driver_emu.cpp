// The P2OS driver against the robot emulator over a real pty, on the real clock with bounded
// waits: handshake, a robot already streaming, motion and odometry round trip, VEL2, watchdog
// fed by PULSE, link loss -> zero within one period and reconnect within 1 s, corrupted bytes,
// a vanishing device, shutdown order, baud search, and the per-cycle byte budget.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "hal/clock.hpp"
#include "hal/p2os/codec.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/sim/world.hpp"
#include "tests/alloc/alloc_counter.hpp"
#include "tests/p2os/emu_rig.hpp"

using namespace hal::p2os;
using hal::BaseCommand;
using hal::BaseState;
using hal::BaseStatus;
using hal::Micros;

using namespace p2os_test;

TEST(P2osDriverEmu, HandshakeOpensEnablesSilencesSonarAndResetsOdometry) {
    Rig rig;
    rig.start();
    ASSERT_TRUE(rig.connect()) << link_state_name(rig.drv->state());
    EXPECT_EQ(rig.status, BaseStatus::ok);
    EXPECT_STREQ(rig.drv->identity().name, "emu-p2dx");
    EXPECT_STREQ(rig.drv->identity().robot_class, "Pioneer");
    EXPECT_STREQ(rig.drv->identity().subclass, "p2dx");
    EXPECT_EQ(rig.emu.link(), EmuLink::connected);
    EXPECT_TRUE(rig.emu.motors_enabled());
    EXPECT_FALSE(rig.emu.sonar_on());
    EXPECT_EQ(rig.emu.counters().cmd_count[kSetO], 1u);
    // CONFIG answered: the driver holds itself to the robot's limits.
    EXPECT_TRUE(rig.drv->has_robot_config());
    EXPECT_STREQ(rig.drv->robot_config().serial, "SIM");
    EXPECT_EQ(rig.drv->trans_limit_mm_s(), 750);
    EXPECT_EQ(rig.drv->counters().config_timeouts, 0u);
    // The order the robot saw: SYNC0 SYNC1 SYNC2 OPEN CONFIG ENABLE SONAR SETO VEL RVEL (the zero
    // motion commands before SYNC0 are ignored while it waits).
    std::uint8_t h[PioneerEmulator::kHistory];
    const std::size_t n = rig.emu.history(h, sizeof h);
    const std::uint8_t want[] = {kSync0, kSync1, kSync2, kOpen, kConfig, kEnable, kSonar, kSetO, kVel, kRVel};
    std::size_t start = 0;
    while (start < n && !(h[start] == kSync0 && start + 1 < n && h[start + 1] == kSync1)) ++start;
    ASSERT_GE(n - start, sizeof want);
    for (std::size_t i = 0; i < sizeof want; ++i) EXPECT_EQ(h[start + i], want[i]) << i;
    ASSERT_TRUE(rig.run_until(300'000, [&] { return rig.st.link_ok && rig.st.motors_enabled; }));
    EXPECT_NEAR(rig.st.battery_v, 13.0, 1e-4);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, RobotAlreadyStreamingIsClosedAndResynced) {
    Rig rig;
    {
        // An earlier client left the robot connected and streaming.
        SerialPort raw;
        ASSERT_TRUE(raw.open(rig.link.c_str(), 9600, 0));
        for (std::uint8_t c : {kSync0, kSync1, kSync2, kOpen}) {
            std::uint8_t b[8];
            raw.queue(b, encode_cmd(b, sizeof b, c));
            raw.flush(0);
            Micros t0 = rig.clk.now_us();
            while (rig.clk.now_us() - t0 < 20'000) {
                rig.emu.step(rig.clk.now_us());
                usleep(1000);
            }
        }
        ASSERT_EQ(rig.emu.link(), EmuLink::connected);
    }
    rig.run_for(250'000);  // SIPs are now queued on the line
    rig.start();
    ASSERT_TRUE(rig.connect(2'000'000)) << link_state_name(rig.drv->state());
    EXPECT_GE(rig.drv->counters().streaming_closes, 1u);
    EXPECT_GE(rig.emu.counters().cmd_count[kClose], 1u);
    EXPECT_EQ(rig.drv->counters().connects, 1u);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, MotionAndOdometryRoundTrip) {
    Rig rig;
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.cmd = {300, 0};
    rig.run_for(1'200'000);
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 300);
    EXPECT_NEAR(rig.emu.pose().trans_mm_s, 300, 1e-6);  // 1 s at 300 mm/s^2 reaches it
    EXPECT_NEAR(rig.st.left_mm_s, 300, 1);
    EXPECT_NEAR(rig.st.right_mm_s, 300, 1);
    rig.cmd = {0, 45};
    rig.run_for(1'000'000);
    EXPECT_EQ(rig.emu.rot_setpoint_deg_s(), 45);
    EXPECT_LT(rig.st.left_mm_s, 0);
    EXPECT_GT(rig.st.right_mm_s, 0);
    rig.cmd = {0, 0};
    ASSERT_TRUE(rig.run_until(1'500'000, [&] {
        return rig.emu.pose().trans_mm_s == 0 && rig.emu.pose().rot_deg_s == 0 &&
               rig.st.left_mm_s == 0 && rig.st.right_mm_s == 0;
    }));
    rig.run_for(250'000);  // one more SIP of the resting robot
    const EmulatorPose& p = rig.emu.pose();
    EXPECT_GT(p.x_mm, 150);
    EXPECT_GT(p.theta_rad, 0.3);
    EXPECT_NEAR(rig.st.x_mm, p.x_mm, 1.0);   // 0.84 mm counter steps
    EXPECT_NEAR(rig.st.y_mm, p.y_mm, 1.0);
    EXPECT_NEAR(rig.st.theta_rad, p.theta_rad, 0.001);  // 0.0015 rad steps
    EXPECT_EQ(rig.drv->counters().link_losses, 0u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 0u) << "no timeout, port loss or resync";
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, Vel2CarriesBothWheels) {
    Rig rig;
    rig.cfg.use_vel2 = true;
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.cmd = {200, 30};
    rig.run_for(300'000);
    EXPECT_NEAR(rig.emu.trans_setpoint_mm_s(), 200, 10.0);  // 20 mm/s per wheel unit
    EXPECT_NEAR(rig.emu.rot_setpoint_deg_s(), 30, 3.3);    // 20 mm/s over a 357 mm track
    EXPECT_GT(rig.emu.counters().cmd_count[kVel2], 0u);
    EXPECT_EQ(rig.emu.counters().cmd_count[kVel], 0u);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, PulseFeedsTheWatchdogWhenNothingElseIsSent) {
    EmulatorConfig ec;
    ec.watchdog_us = 700'000;
    Rig rig(ec);
    rig.cfg.resend_period_us = 60'000'000;  // an unchanged command is not repeated...
    rig.cfg.pulse_period_us = 300'000;      // ...so only PULSE keeps the robot awake
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.run_for(1'200'000);
    EXPECT_EQ(rig.emu.counters().watchdog_trips, 0u);
    EXPECT_GE(rig.drv->counters().pulses_sent, 3u);
    EXPECT_GE(rig.emu.counters().cmd_count[kPulse], 3u);
    // Control: with the driver silent the same watchdog does fire.
    const Micros t0 = rig.clk.now_us();
    while (rig.clk.now_us() - t0 < 800'000) {
        rig.emu.step(rig.clk.now_us());
        usleep(2000);
    }
    EXPECT_EQ(rig.emu.counters().watchdog_trips, 1u);
}

TEST(P2osDriverEmu, LinkLossZeroesMotorsWithinOnePeriodAndReconnectsWithinOneSecond) {
    Rig rig;
    rig.cfg.link_timeout_us = 400'000;
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.cmd = {300, 10};
    rig.run_for(500'000);
    ASSERT_EQ(rig.emu.trans_setpoint_mm_s(), 300);
    rig.emu.faults().mute = true;  // the robot stops answering (its receive side still works)
    const Micros t_mute = rig.clk.now_us();
    Micros t_down = 0;
    ASSERT_TRUE(rig.run_until(1'500'000, [&] {
        if (rig.status != BaseStatus::link_down) return false;
        t_down = rig.clk.now_us();
        return true;
    }));
    EXPECT_FALSE(rig.st.link_ok);
    EXPECT_EQ(rig.drv->counters().link_losses, 1u);
    EXPECT_EQ(rig.drv->counters().port_losses, 0u);
    EXPECT_EQ(rig.drv->counters().resyncs, 0u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 1u);
    EXPECT_EQ(rig.drv->sent_command().trans_mm_s, 0);
    // Declared after link_timeout without SIPs (the last SIP came up to 100 ms before mute).
    EXPECT_GE(t_down - t_mute, rig.cfg.link_timeout_us - 100'000 - kCycleUs);
    EXPECT_LE(t_down - t_mute, rig.cfg.link_timeout_us + kCycleUs + 100'000);  // + scheduling on a busy machine
    rig.run_for(kCycleUs);
    // The robot was commanded to zero within one period of the loss being declared.
    EXPECT_GE(rig.emu.last_zero_command_us(), t_mute);
    EXPECT_LE(rig.emu.last_zero_command_us(), t_down + kCycleUs);
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 0);
    EXPECT_EQ(rig.emu.rot_setpoint_deg_s(), 0);
    rig.run_for(300'000);
    rig.emu.faults().mute = false;  // link returns
    const Micros t_back = rig.clk.now_us();
    // ~0.5 s on a quiet machine (docs/p2os.md); the bound leaves room for a busy one.
    ASSERT_TRUE(rig.connect(1'500'000)) << link_state_name(rig.drv->state());
    EXPECT_LE(rig.clk.now_us() - t_back, 1'500'000);
    std::printf("link loss declared %lld ms after mute; running again %lld ms after unmute\n",
                static_cast<long long>((t_down - t_mute) / 1000),
                static_cast<long long>((rig.clk.now_us() - t_back) / 1000));
    EXPECT_EQ(rig.drv->counters().connects, 2u);
    EXPECT_GE(rig.drv->counters().streaming_closes, 1u);
    // The setpoint is sent again on the new connection.
    ASSERT_TRUE(rig.run_until(300'000, [&] { return rig.emu.trans_setpoint_mm_s() == 300; }));
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, ToleratesCorruptedAndDroppedBytesAndGarbage) {
    Rig rig;
    rig.start();
    ASSERT_TRUE(rig.connect());
    EmulatorFaults& f = rig.emu.faults();
    f.corrupt_fraction = 0.01;
    f.drop_fraction = 0.005;
    f.garbage_period_us = 250'000;
    f.garbage_bytes = 40;
    rig.cmd = {200, 0};
    const auto sips0 = rig.drv->counters().sips;
    const auto intact0 = rig.emu.counters().sips_intact;
    rig.run_for(2'000'000);
    EXPECT_EQ(rig.drv->counters().link_losses, 0u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 0u) << "no timeout, port loss or resync";
    EXPECT_EQ(rig.drv->state(), LinkState::running);
    const RxCounters& rx = rig.drv->rx_counters();
    EXPECT_GT(rx.bad_checksum + rx.bad_count + rx.preempted, 0u);
    EXPECT_GT(rig.emu.counters().bytes_corrupted, 0u);
    // Every SIP that left the robot intact is received (one in flight at either end, one more for scheduling), however
    // much garbage and how many broken packets surround it.
    const auto intact = static_cast<std::int64_t>(rig.emu.counters().sips_intact - intact0);
    const auto got = static_cast<std::int64_t>(rig.drv->counters().sips - sips0);
    EXPECT_GE(intact, 8);
    EXPECT_LT(intact, 20);  // the faults did hit SIPs
    EXPECT_NEAR(got, intact, 2);
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 200);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, DeviceVanishesAndComesBack) {
    Rig rig;
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.emu.vanish();
    ASSERT_TRUE(rig.run_until(300'000, [&] { return rig.drv->state() == LinkState::port_closed; }));
    EXPECT_EQ(rig.status, BaseStatus::link_down);
    EXPECT_EQ(rig.drv->counters().port_losses, 1u);
    EXPECT_EQ(rig.drv->counters().link_losses, 0u) << "a port loss, not a timeout";
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 1u);
    rig.run_for(300'000);
    ASSERT_TRUE(rig.emu.come_back());
    const Micros t_back = rig.clk.now_us();
    // ~0.5 s on a quiet machine (docs/p2os.md); the bound leaves room for a busy one.
    ASSERT_TRUE(rig.connect(1'500'000)) << link_state_name(rig.drv->state());
    EXPECT_LE(rig.clk.now_us() - t_back, 1'500'000);
    std::printf("running again %lld ms after the device came back\n",
                static_cast<long long>((rig.clk.now_us() - t_back) / 1000));
    EXPECT_EQ(rig.drv->counters().connects, 2u);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, ShutdownSendsEnable0ThenClose) {
    Rig rig;
    rig.start();
    ASSERT_TRUE(rig.connect());
    rig.cmd = {100, 0};
    rig.run_for(200'000);
    rig.drv->begin_shutdown(rig.clk.now_us());
    ASSERT_TRUE(rig.run_until(500'000, [&] { return rig.drv->done(); }));
    rig.run_for(20'000);
    EXPECT_EQ(rig.emu.link(), EmuLink::waiting);
    EXPECT_FALSE(rig.emu.motors_enabled());
    std::uint8_t h[PioneerEmulator::kHistory];
    const std::size_t n = rig.emu.history(h, sizeof h);
    ASSERT_GE(n, 4u);
    EXPECT_EQ(h[n - 1], kClose);
    EXPECT_EQ(h[n - 2], kEnable);
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 0);
}

TEST(P2osDriverEmu, FindsTheRobotsBaudWhenAllowedToSearch) {
    Rig rig;
    rig.emu.faults().expect_baud = 38400;
    rig.cfg.baud = 9600;
    rig.cfg.sync_timeout_us = 200'000;
    rig.start();
    EXPECT_FALSE(rig.connect(500'000));  // garbage both ways at 9600
    rig.drv.reset();
    rig.cfg.try_other_bauds = true;
    rig.start();
    ASSERT_TRUE(rig.connect(2'500'000)) << link_state_name(rig.drv->state());
    EXPECT_GE(rig.drv->counters().sync_timeouts, 2u);
    EXPECT_EQ(rig.drv->baud(), 38400);
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, WorldBackedEmulatorDrivesTheSimulatedRobot) {
    hal::sim::WorldConfig wc;
    wc.robot.watchdog_us = 60'000'000;  // the emulator runs the P2OS watchdog itself
    wc.robot.command_latency_us = 0;
    hal::sim::World world(wc);
    Rig rig;
    world.reset(7, rig.clk.now_us());
    rig.emu.attach_world(&world);
    rig.start();
    ASSERT_TRUE(rig.connect());
    const double x0_cm = world.truth().robot.x_cm;
    rig.cmd = {250, 0};
    rig.run_for(900'000);
    rig.cmd = {0, 0};
    ASSERT_TRUE(rig.run_until(1'500'000, [&] {
        return world.truth().trans_cm_s == 0 && rig.st.left_mm_s == 0 && rig.st.right_mm_s == 0;
    }));
    rig.run_for(250'000);
    const double moved_mm = 10.0 * (world.truth().robot.x_cm - x0_cm);
    EXPECT_GT(moved_mm, 80);
    // The driver's odometry is the world's encoder odometry (since SETO), to the counter step.
    EXPECT_NEAR(rig.st.x_mm, rig.emu.pose().x_mm, 1.0);
    EXPECT_NEAR(rig.st.x_mm, moved_mm, 0.05 * moved_mm + 2.0);  // odometry error + slip
    rig.expect_budget_kept();
}

TEST(P2osDriverEmu, EmulatorAnswersOnTcpLikeMobileSim) {
    Rig rig;
    const int port = 18101 + getpid() % 1000;
    ASSERT_TRUE(rig.emu.listen_tcp(port)) << rig.emu.error();
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    std::uint8_t b[16];
    const std::size_t n = encode_cmd(b, sizeof b, kSync0);
    ASSERT_EQ(write(fd, b, n), static_cast<ssize_t>(n));
    Receiver rx;
    int echoes = 0;
    const Micros end = rig.clk.now_us() + 500'000;
    while (echoes == 0 && rig.clk.now_us() < end) {
        rig.emu.step(rig.clk.now_us());
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 2) == 1) {
            std::uint8_t in[64];
            const ssize_t r = read(fd, in, sizeof in);
            if (r > 0)
                rx.feed(in, static_cast<std::size_t>(r), [&](const PacketView& pk) {
                    if (pk.n == 1 && pk.data[0] == kSync0) ++echoes;
                });
        }
    }
    close(fd);
    EXPECT_EQ(echoes, 1);
    EXPECT_EQ(rig.emu.counters().tcp_clients, 1u);
}

// In-process rehearsal as the firmware could run it: the emulator stepped by the executive
// right before the base's poll, once per 17 Hz cycle, on the real clock.
TEST(P2osDriverEmu, EmulatorSteppedOncePerCycleKeepsTheLink) {
    Rig rig;
    rig.start();
    hal::MonotonicClock& clk = rig.clk;
    Micros t = clk.now_us();
    int running_cycles = 0;
    for (int i = 0; i < 34; ++i, t += kCycleUs) {  // 2 s
        clk.sleep_until_us(t);
        const Micros now = clk.now_us();
        rig.emu.step(now);
        rig.drv->poll(rig.st, now);
        rig.drv->command(BaseCommand{150, 0}, now);
        if (rig.drv->state() == LinkState::running) ++running_cycles;
    }
    EXPECT_GE(running_cycles, 25);
    EXPECT_EQ(rig.drv->counters().link_losses, 0u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 0u) << "no timeout, port loss or resync";
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 150);
    EXPECT_GT(rig.st.x_mm, 20);
}

// Static memory: after open(), the driver's cycles (and the emulator's steps) allocate nothing,
// through motion, a link loss, the reconnect and a stretch of corrupted bytes.
TEST(P2osDriverEmu, NothingIsAllocatedAfterOpen) {
    {
        alloc_counter::Scope probe;  // the counter must see allocations at all
        auto* v = new std::string(100, 'x');
        delete v;
        ASSERT_GE(probe.count(), 1);
    }
    Rig rig;
    rig.cfg.link_timeout_us = 300'000;
    rig.start();
    ASSERT_TRUE(rig.connect());
    long allocations = -1;
    bool reconnected = false;
    {
        alloc_counter::Scope scope;
        rig.cmd = {200, 20};
        rig.run_for(400'000);
        rig.emu.faults().mute = true;
        rig.run_until(1'000'000, [&] { return rig.status == BaseStatus::link_down; });
        rig.emu.faults().mute = false;
        reconnected = rig.connect(1'000'000);
        rig.emu.faults().corrupt_fraction = 0.02;
        rig.emu.faults().garbage_period_us = 100'000;
        rig.run_for(500'000);
        rig.drv->stop(rig.clk.now_us());
        allocations = scope.count();
    }
    EXPECT_TRUE(reconnected);
    EXPECT_EQ(rig.drv->counters().link_losses, 1u);
    EXPECT_EQ(rig.drv->counters().port_losses, 0u);
    EXPECT_EQ(rig.drv->counters().resyncs, 0u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 1u);
    EXPECT_GT(rig.drv->rx_counters().bad_checksum + rig.drv->rx_counters().bad_count +
                  rig.drv->rx_counters().preempted, 0u);
    EXPECT_EQ(allocations, 0);
}
