// The whole firmware (fw::Firmware over HalSet) on the real clock through the real P2OS driver
// over a real pty: against the in-process emulator moving the simulated robot (port=emulator),
// a link loss and the shutdown, and hardware in the loop against an emulator that stands for
// the real Pioneer on a serial device (source=sim-odometry). Bounded: ~25 s of real time.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/clock.hpp"
#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"

namespace {

using hal::Micros;
using hal::p2os::LinkState;

// One firmware and one HAL for the whole binary: both are big, and built by each test's init.
fw::HalSet& hal_set() {
    static fw::HalSet hs;
    return hs;
}
fw::Firmware& firmware() {
    static fw::Firmware f;
    return f;
}

fw::Config emulator_cfg(fw::CameraSource src = fw::CameraSource::sim) {
    fw::Config c;
    c.loop.realtime = true;
    c.robot.port = "emulator";
    c.camera.source = src;
    return c;
}

double dist(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

// Runs firmware cycles on the real clock until pred() holds or max_us passes.
template <typename Pred>
bool run_until(hal::MonotonicClock& clk, Micros max_us, Pred pred) {
    const Micros end = clk.now_us() + max_us;
    while (clk.now_us() < end) {
        firmware().run_cycle();
        if (pred()) return true;
    }
    return false;
}

TEST(Rehearsal, WholeFirmwarePlaysAgainstTheEmulatorThroughTheRealDriver) {
    hal::MonotonicClock clk;
    const fw::Config cfg = emulator_cfg();
    std::string err;
    ASSERT_TRUE(hal_set().init(cfg, clk.now_us(), err)) << err;
    ASSERT_TRUE(firmware().init(cfg, clk, clk, hal_set().camera(), hal_set().base(), err)) << err;
    hal::sim::World& w = *hal_set().world();
    hal::p2os::P2osDriver& drv = *hal_set().p2os();
    const hal::sim::TrueState t0 = w.truth();
    const double d0 = dist(t0.robot.x_cm, t0.robot.y_cm, t0.ball_x_cm, t0.ball_y_cm);
    const Micros start = clk.now_us();
    Micros t_running = -1, t_touch = -1;
    double travel_cm = 0, min_d = d0;
    hal::sim::Pose2 last = t0.robot;
    bool held = false, approached = false;
    // Up to 15 s: stop once the ball was touched (it moved or is held).
    run_until(clk, 15'000'000, [&] {
        const hal::sim::TrueState& t = w.truth();
        if (t_running < 0 && drv.state() == LinkState::running) t_running = clk.now_us() - start;
        travel_cm += dist(t.robot.x_cm, t.robot.y_cm, last.x_cm, last.y_cm);
        last = t.robot;
        min_d = std::min(min_d, dist(t.robot.x_cm, t.robot.y_cm, t.ball_x_cm, t.ball_y_cm));
        held = held || t.ball_held;
        if (firmware().blackboard().command.active == behaviors::Behaviour::approaching_ball &&
            firmware().blackboard().command.trans_mm_s > 0)
            approached = true;
        const bool touched = t.ball_held || dist(t.ball_x_cm, t.ball_y_cm, t0.ball_x_cm, t0.ball_y_cm) > 2;
        if (touched && t_touch < 0) t_touch = clk.now_us() - start;
        return touched;
    });
    const Micros elapsed = clk.now_us() - start;
    std::printf("rehearsal: running after %.2f s, ball touched at %.2f s, robot travelled %.0f cm, "
                "robot-ball %.1f -> min %.1f cm, held %s, cycles %llu, max %llu bytes a cycle (budget %lld)\n",
                t_running * 1e-6, t_touch * 1e-6, travel_cm, d0, min_d, held ? "yes" : "no",
                static_cast<unsigned long long>(firmware().executive().loop_stats().cycles),
                static_cast<unsigned long long>(drv.counters().max_tx_bytes_per_call),
                static_cast<long long>(drv.cycle_budget_bytes()));
    ASSERT_GE(t_running, 0) << "never connected: " << hal::p2os::link_state_name(drv.state());
    EXPECT_LT(t_running, 1'000'000);
    EXPECT_EQ(drv.counters().link_losses, 0u);
    EXPECT_GT(travel_cm, 15);                // the robot moved, driven over the serial line
    EXPECT_TRUE(approached);                 // the behaviours went for the ball
    EXPECT_LT(min_d, d0 - 15);               // and got to it
    EXPECT_GE(t_touch, 0) << "ball not touched in " << elapsed * 1e-6 << " s";
    EXPECT_GT(hal_set().emulator()->counters().cmd_count[hal::p2os::kVel], 0u);
    EXPECT_LE(static_cast<std::int64_t>(drv.counters().max_tx_bytes_per_call), drv.cycle_budget_bytes());
    EXPECT_EQ(firmware().executive().loop_stats().deadline_misses, 0u);
    firmware().stop();
    hal_set().shutdown(clk, 500'000);
}

TEST(Rehearsal, EmulatorLinkLossZeroesTheMotorsAndTheLinkComesBack) {
    hal::MonotonicClock clk;
    fw::Config cfg = emulator_cfg();
    cfg.robot.link_timeout_us = 400'000;
    std::string err;
    ASSERT_TRUE(hal_set().init(cfg, clk.now_us(), err)) << err;
    ASSERT_TRUE(firmware().init(cfg, clk, clk, hal_set().camera(), hal_set().base(), err)) << err;
    hal::p2os::PioneerEmulator& emu = *hal_set().emulator();
    hal::p2os::P2osDriver& drv = *hal_set().p2os();
    // Connected and driving (the first behaviours move the robot at once).
    ASSERT_TRUE(run_until(clk, 4'000'000, [&] {
        return drv.state() == LinkState::running &&
               (emu.trans_setpoint_mm_s() != 0 || emu.rot_setpoint_deg_s() != 0);
    }));
    const std::uint64_t safe0 = firmware().executive().loop_stats().safe_states;
    emu.faults().mute = true;  // the robot stops answering (it still obeys what it hears)
    const Micros t_mute = clk.now_us();
    Micros t_down = -1;
    ASSERT_TRUE(run_until(clk, 1'500'000, [&] { return drv.state() != LinkState::running; }));
    t_down = clk.now_us();
    firmware().run_cycle();  // one more period: the zero must have reached the robot by now
    const Micros t_zero = emu.last_zero_command_us();
    EXPECT_EQ(emu.trans_setpoint_mm_s(), 0);
    EXPECT_EQ(emu.rot_setpoint_deg_s(), 0);
    EXPECT_GE(emu.last_zero_command_us(), t_mute);
    EXPECT_LE(emu.last_zero_command_us(), t_down + cfg.loop.period_us);
    EXPECT_GT(firmware().executive().loop_stats().safe_states, safe0);
    EXPECT_EQ(firmware().blackboard().sent.trans_mm_s, 0);
    EXPECT_EQ(drv.sent_command().trans_mm_s, 0);
    EXPECT_EQ(drv.sent_command().rot_deg_s, 0);
    // Still zero for as long as the robot is mute, whatever the behaviours would like.
    run_until(clk, 600'000, [&] {
        EXPECT_EQ(emu.trans_setpoint_mm_s(), 0);
        EXPECT_EQ(emu.rot_setpoint_deg_s(), 0);
        return false;
    });
    emu.faults().mute = false;
    const Micros t_back = clk.now_us();
    ASSERT_TRUE(run_until(clk, 1'500'000, [&] { return drv.state() == LinkState::running; }));
    const Micros t_up = clk.now_us();
    std::printf("link loss: declared %.0f ms after mute, zero at the robot by %.0f ms after mute, running "
                "again %.0f ms after the robot answers\n",
                (t_down - t_mute) * 1e-3, (t_zero - t_mute) * 1e-3, (t_up - t_back) * 1e-3);
    EXPECT_EQ(drv.counters().link_losses, 1u);
    EXPECT_EQ(drv.counters().connects, 2u);
    EXPECT_LE(t_up - t_back, 1'000'000);
    // Orderly exit: zero, ENABLE 0, CLOSE reach the robot.
    firmware().stop();
    hal_set().shutdown(clk, 500'000);
    EXPECT_TRUE(drv.done());
    EXPECT_FALSE(emu.motors_enabled());
    EXPECT_EQ(emu.link(), hal::p2os::EmuLink::waiting);
    EXPECT_EQ(emu.trans_setpoint_mm_s(), 0);
}

// Hardware in the loop as on the bare floor: the "real" Pioneer is an emulator on its own pty
// (kinematic model, no field), stepped by this test as independent hardware would run; the
// firmware sees only the serial device and renders the field from the odometry it reports.
TEST(Hil, FirmwareDrivesTheSerialRobotTowardTheVirtualBall) {
    hal::p2os::PioneerEmulator robot;  // built-in kinematic model: a bare floor
    const std::string link = "/tmp/hil_test_" + std::to_string(getpid());
    ASSERT_TRUE(robot.open_pty(link.c_str())) << robot.error();
    hal::MonotonicClock clk;
    fw::Config cfg;
    cfg.loop.realtime = true;
    cfg.robot.port = robot.slave_path();
    cfg.camera.source = fw::CameraSource::sim_odometry;
    cfg.camera.start_x_cm = -50;
    cfg.camera.start_y_cm = -20;
    cfg.camera.start_theta_deg = 30;
    cfg.camera.ball_x_cm = 10;
    cfg.camera.ball_y_cm = 15;  // 69 cm away, straight ahead at 30 degrees
    std::string err;
    ASSERT_TRUE(hal_set().init(cfg, clk.now_us(), err)) << err;
    ASSERT_TRUE(firmware().init(cfg, clk, clk, hal_set().camera(), hal_set().base(), err)) << err;
    hal::hil::OdometryCamera& cam = *hal_set().odometry_camera();
    hal::p2os::P2osDriver& drv = *hal_set().p2os();
    EXPECT_EQ(hal_set().emulator(), nullptr);  // nothing emulated inside the firmware
    const double d0 = dist(cfg.camera.start_x_cm, cfg.camera.start_y_cm, cfg.camera.ball_x_cm, cfg.camera.ball_y_cm);
    double min_d = d0;
    bool pose_checked = false;
    const Micros start = clk.now_us();
    while (clk.now_us() - start < 8'000'000) {
        robot.step(clk.now_us());
        firmware().run_cycle();
        robot.step(clk.now_us());
        const hal::sim::Pose2& p = cam.pose();
        min_d = std::min(min_d, dist(p.x_cm, p.y_cm, cam.ball().x_cm, cam.ball().y_cm));
        // The pose the camera renders is the robot's odometry composed onto the start pose.
        if (!pose_checked && drv.state() == LinkState::running && robot.pose().x_mm > 50) {
            const hal::BaseState& st = cam.base_state();
            const hal::sim::Pose2 q = hal::hil::field_pose(hal::hil::OdometryCameraConfig{-50, -20, 30, 10, 15},
                                                           st.x_mm, st.y_mm, st.theta_rad);
            EXPECT_NEAR(p.x_cm, q.x_cm, 8.0);  // extrapolated to the frame instant, <= 200 ms
            EXPECT_NEAR(p.y_cm, q.y_cm, 8.0);
            pose_checked = true;
        }
        if (cam.ball().held || cam.ball().contacts > 0) break;
    }
    const double secs = (clk.now_us() - start) * 1e-6;
    std::printf("hil: %.2f s, robot odometry x=%.0f y=%.0f mm, robot-ball %.1f -> min %.1f cm, contacts %u, "
                "held %s, frames %llu\n",
                secs, robot.pose().x_mm, robot.pose().y_mm, d0, min_d, cam.ball().contacts,
                cam.ball().held ? "yes" : "no", static_cast<unsigned long long>(cam.frames()));
    EXPECT_TRUE(pose_checked);
    EXPECT_GE(drv.counters().connects, 1u);
    EXPECT_GT(std::hypot(robot.pose().x_mm, robot.pose().y_mm), 100);  // the serial robot moved
    EXPECT_LT(min_d, d0 - 20);                                          // toward the virtual ball
    firmware().stop();
    hal_set().shutdown(clk, 500'000);
    for (int i = 0; i < 5; ++i) robot.step(clk.now_us());
    EXPECT_FALSE(robot.motors_enabled());
    EXPECT_EQ(robot.trans_setpoint_mm_s(), 0);
    hal_set().clear();
    unlink(link.c_str());
}

}  // namespace
