// The driver's use of the whole robot, against the emulator on a real pty (real clock, generous
// bounds): CONFIG limits and the fallback without an answer, HOSTBAUD at each speed with the
// byte budget following it, a switch the robot does not follow, a robot restarting at its
// power-up speed, sonar arrays into the base state, and every kind of link loss counted.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/p2os/codec.hpp"
#include "hal/sim/world.hpp"
#include "tests/p2os/emu_rig.hpp"

using namespace p2os_test;

namespace {
bool running(Rig& rig) { return rig.drv->state() == LinkState::running; }
}  // namespace

TEST(P2osDriverLink, ConfigLimitsHoldTheDriverToTheRobot) {
    EmulatorConfig ec;
    ec.max_trans_mm_s = 400;
    ec.max_rot_deg_s = 60;
    Rig rig(ec);
    rig.start();
    ASSERT_TRUE(rig.connect(3'000'000));
    EXPECT_TRUE(rig.drv->has_robot_config());
    EXPECT_EQ(rig.drv->robot_config().trans_vel_top, 400);
    EXPECT_EQ(rig.drv->trans_limit_mm_s(), 400);
    EXPECT_EQ(rig.drv->rot_limit_deg_s(), 60);
    EXPECT_EQ(rig.drv->robot_config().rot_kp, 40) << "PID values come with it";
    rig.cmd = {700, -90};
    ASSERT_TRUE(rig.run_until(1'000'000, [&] { return rig.emu.trans_setpoint_mm_s() != 0; }));
    EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 400);
    EXPECT_EQ(rig.emu.rot_setpoint_deg_s(), -60);
    EXPECT_EQ(rig.drv->sent_command().trans_mm_s, 400);
}

TEST(P2osDriverLink, NoConfigAnswerFallsBackToTheConfiguredLimits) {
    EmulatorConfig ec;
    ec.answers_config = false;  // P2OS before 1.4
    Rig rig(ec);
    rig.cfg.max_trans_mm_s = 500;
    rig.cfg.switch_baud = 38400;
    rig.start();
    ASSERT_TRUE(rig.connect(3'000'000));
    EXPECT_FALSE(rig.drv->has_robot_config());
    EXPECT_EQ(rig.drv->counters().config_timeouts, 1u);
    EXPECT_EQ(rig.drv->trans_limit_mm_s(), 500);
    EXPECT_EQ(rig.drv->baud(), 9600) << "no CONFIG, no HOSTBAUD offer";
    EXPECT_EQ(rig.emu.counters().cmd_count[kHostBaud], 0u);
}

TEST(P2osDriverLink, HostbaudSwitchesAndResyncsAtEachSpeed) {
    for (const int speed : {19200, 38400, 57600, 115200}) {
        SCOPED_TRACE(speed);
        Rig rig;
        rig.emu.faults().expect_baud = 9600;  // the robot garbles a host at another speed
        rig.cfg.switch_baud = speed;
        rig.start();
        ASSERT_TRUE(rig.connect(3'000'000)) << link_state_name(rig.drv->state());
        EXPECT_EQ(rig.drv->baud(), speed);
        EXPECT_EQ(rig.emu.line_baud(), speed);
        EXPECT_EQ(rig.emu.counters().hostbaud_switches, 1u);
        EXPECT_EQ(rig.drv->counters().baud_switches, 1u);
        EXPECT_EQ(rig.drv->counters().baud_reverts, 0u);
        EXPECT_EQ(rig.drv->cycle_budget_bytes(), static_cast<std::int64_t>(speed) / 10 * kCycleUs / 1'000'000);
        const std::uint64_t sips = rig.drv->counters().sips;
        rig.cmd = {200, 0};
        rig.run_for(1'000'000);
        EXPECT_GE(rig.drv->counters().sips - sips, 7u) << "SIPs keep coming at the new speed";
        EXPECT_EQ(rig.emu.trans_setpoint_mm_s(), 200);
        EXPECT_EQ(rig.drv->counters().link_loss_total(), 0u);
        rig.expect_budget_kept();
    }
}

TEST(P2osDriverLink, SwitchTheRobotDoesNotFollowRevertsTo9600) {
    Rig rig;
    rig.emu.faults().expect_baud = 9600;
    rig.emu.faults().hostbaud_fails = true;
    rig.cfg.switch_baud = 38400;
    rig.start();
    ASSERT_TRUE(rig.connect(4'000'000)) << link_state_name(rig.drv->state());
    EXPECT_EQ(rig.drv->baud(), 9600);
    EXPECT_EQ(rig.drv->counters().baud_reverts, 1u);
    EXPECT_EQ(rig.drv->counters().resyncs, 1u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 1u);
    EXPECT_EQ(rig.drv->counters().link_losses, 0u);
    EXPECT_EQ(rig.drv->counters().port_losses, 0u);
    EXPECT_EQ(rig.drv->cycle_budget_bytes(), 56);
    rig.cmd = {150, 0};
    ASSERT_TRUE(rig.run_until(1'000'000, [&] { return rig.emu.trans_setpoint_mm_s() == 150; }));
}

TEST(P2osDriverLink, RobotRestartingAtItsPowerUpSpeedIsFoundAgain) {
    Rig rig;
    rig.emu.faults().expect_baud = 9600;
    rig.cfg.switch_baud = 57600;
    rig.cfg.link_timeout_us = 400'000;
    rig.start();
    ASSERT_TRUE(rig.connect(3'000'000));
    ASSERT_EQ(rig.drv->baud(), 57600);
    rig.emu.power_cycle(rig.clk.now_us());
    ASSERT_TRUE(rig.run_until(1'000'000, [&] { return !running(rig); }));
    ASSERT_TRUE(rig.run_until(5'000'000, [&] { return running(rig); })) << link_state_name(rig.drv->state());
    EXPECT_EQ(rig.drv->baud(), 57600) << "back at 9600, then switched again";
    EXPECT_EQ(rig.drv->counters().baud_reverts, 1u);
    EXPECT_EQ(rig.drv->counters().baud_switches, 2u);
    EXPECT_EQ(rig.drv->counters().link_losses, 1u);
    EXPECT_EQ(rig.drv->counters().link_loss_total(), 1u);
    EXPECT_EQ(rig.drv->counters().connects, 2u);
}

TEST(P2osDriverLink, SonarArraysOnRequestRangesInTheBaseState) {
    hal::sim::WorldConfig wc;
    wc.robot.watchdog_us = 3'600'000'000LL;
    wc.robot.command_latency_us = 0;
    hal::sim::World world(wc);
    Rig rig;
    world.reset(1, rig.clk.now_us());
    ASSERT_TRUE(world.place_robot({0, 0, M_PI}));  // facing the end wall at 90 cm
    ASSERT_TRUE(world.place_ball(60, 0));
    rig.emu.attach_world(&world);
    rig.cfg.sonar_arrays = 1;  // front only
    rig.start();
    ASSERT_TRUE(rig.connect(3'000'000));
    EXPECT_EQ(rig.emu.sonar_arrays(), 1);
    ASSERT_TRUE(rig.run_until(1'000'000, [&] { return rig.st.sonar_mm[3] != 0 && rig.st.sonar_mm[0] != 0; }));
    EXPECT_NEAR(rig.st.sonar_mm[3], 734, 2);
    EXPECT_NEAR(rig.st.sonar_mm[0], 464, 2);
    for (int i = 8; i < 16; ++i) EXPECT_EQ(rig.st.sonar_mm[i], 0) << i;
    EXPECT_EQ(rig.st.sonar_fresh & 0xFF00u, 0u);
    EXPECT_GT(rig.drv->counters().sonar_readings, 0u);
}
