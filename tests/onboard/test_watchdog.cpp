// The software watchdog against the emulated Pioneer on a real pty: a capture that blocks for
// 3 s stalls the loop; the robot must see VEL 0 + RVEL 0 within 3 periods of the stall, written
// by the watchdog's handler, and the firmware must drive it again within 1 s of the stall's end.
// The emulator runs in its own thread here (as the real robot runs on its own), so it keeps
// reading the line while the firmware's thread is stuck. ~6 s of real time.
#include <gtest/gtest.h>

#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/watchdog.hpp"
#include "hal/clock.hpp"
#include "hal/frame_source.hpp"
#include "hal/p2os/codec.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/p2os/emulator.hpp"

namespace {

using hal::Micros;

TEST(Watchdog, StopIsVelZeroThenRvelZero) {
    std::uint8_t b[fw::Watchdog::kMaxStopBytes];
    const std::size_t n = fw::Watchdog::stop_bytes(b, sizeof b);
    std::uint8_t want[32];
    std::size_t k = hal::p2os::encode_int(want, sizeof want, hal::p2os::kVel, 0);
    k += hal::p2os::encode_int(want + k, sizeof want - k, hal::p2os::kRVel, 0);
    ASSERT_EQ(n, k);
    EXPECT_EQ(0, std::memcmp(b, want, n));
}

// Grey frames (nothing seen: the robot turns to search); blocks once for stall_us when asked.
class StallingCamera final : public hal::FrameSource {
public:
    explicit StallingCamera(hal::Clock& clk) : clk_(clk) {}
    hal::CaptureStatus capture(hal::CameraFrame& out, Micros now) override {
        if (stall_next.exchange(false)) {
            stall_start = clk_.now_us();
            // The watchdog's signal interrupts sleeps (EINTR): keep blocking, as a stuck driver does.
            while (clk_.now_us() - stall_start < stall_us) usleep(10000);
            stall_end = clk_.now_us();
        }
        out.t_capture_us = now;
        out.image.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
        for (auto& p : out.image.px) p = {90, 90, 90};
        return hal::CaptureStatus::ok;
    }
    std::atomic<bool> stall_next{false};
    std::atomic<Micros> stall_start{-1}, stall_end{-1};
    Micros stall_us = 3'000'000;

private:
    hal::Clock& clk_;
};

struct Robot {  // the emulator in its own thread, and what it saw when
    hal::p2os::PioneerEmulator emu;
    std::thread th;
    std::atomic<bool> quit{false};
    std::atomic<bool> moving{false};
    std::atomic<Micros> zero_at{-1}, resume_at{-1};
    const StallingCamera* cam = nullptr;

    void run(hal::MonotonicClock& clk) {
        th = std::thread([this, &clk] {
            while (!quit) {
                // The stall's marks are read before the step and the time after it, so a
                // preempted thread can only make the figures worse, never better.
                const Micros s0 = cam->stall_start, s1 = cam->stall_end;
                emu.step(clk.now_us());
                const bool nonzero = emu.trans_setpoint_mm_s() != 0 || emu.rot_setpoint_deg_s() != 0;
                moving = nonzero && emu.motors_enabled();
                const Micros now = clk.now_us();
                if (s0 >= 0 && s1 < 0 && zero_at < 0 && !nonzero) zero_at = now;
                if (s1 >= 0 && resume_at < 0 && nonzero) resume_at = now;
                usleep(1000);
            }
        });
    }
};

TEST(Watchdog, StalledCaptureZeroesTheMotorsWithinThreePeriodsAndTheLoopRecovers) {
    // As on the robot, the loop (and here the robot's thread, created after) run SCHED_FIFO when
    // permitted, so the busy shared machine's other processes do not decide the timing.
    sched_param fifo_param{};
    fifo_param.sched_priority = 50;
    const bool fifo = sched_setscheduler(0, SCHED_FIFO, &fifo_param) == 0;
    hal::MonotonicClock clk;
    static Robot robot;
    ASSERT_TRUE(robot.emu.open_pty(nullptr)) << robot.emu.error();
    fw::Config cfg;
    cfg.loop.realtime = true;
    hal::p2os::P2osConfig pc;
    std::snprintf(pc.port, sizeof pc.port, "%s", robot.emu.slave_path());
    pc.cycle_us = cfg.loop.period_us;
    static hal::p2os::P2osDriver drv(pc);
    static StallingCamera cam(clk);
    robot.cam = &cam;
    robot.run(clk);
    ASSERT_TRUE(drv.open(clk.now_us())) << drv.error();
    static fw::Firmware firmware;
    std::string err;
    ASSERT_TRUE(firmware.init(cfg, clk, clk, cam, drv, err)) << err;
    static fw::Watchdog wd;
    ASSERT_TRUE(wd.start(cfg.loop.period_us, 3, err)) << err;
    firmware.set_cycle_hook([](void*) { wd.kick(drv.link_fd()); }, nullptr);

    // Connect and get the robot turning (the search), up to 3 s.
    const Micros t0 = clk.now_us();
    while (!robot.moving && clk.now_us() - t0 < 3'000'000) firmware.run(1, nullptr);
    ASSERT_TRUE(robot.moving) << "the robot never moved";
    firmware.run(5, nullptr);

    // (Counted around the stalled cycle only: on a busy shared machine the loop may also be held
    // up for a few periods elsewhere, which the watchdog then rightly counts too.)
    const fw::WatchdogCounts before = wd.counts();
    cam.stall_next = true;
    firmware.run(1, nullptr);  // blocks 3 s in capture
    const fw::WatchdogCounts after = wd.counts();
    const Micros end = clk.now_us() + 1'500'000;
    while (clk.now_us() < end) firmware.run(1, nullptr);
    robot.quit = true;
    robot.th.join();

    if (fifo) {
        sched_param sp{};
        sched_setscheduler(0, SCHED_OTHER, &sp);
    }
    const Micros period = cfg.loop.period_us;
    // The handler wrote the stop within 3 periods of the last completed cycle, so within 3 of the
    // stall's start (+2 ms for the timer's signal); the robot side read it soon after (its own
    // thread, polling every ms on a shared machine: +60 ms).
    ASSERT_GE(after.last_trip_us, 0);
    const Micros to_write = after.last_trip_us - cam.stall_start;
    EXPECT_LE(to_write, 3 * period + 2000) << "stop written " << to_write << " us into the stall";
    EXPECT_GE(to_write, period) << "written before the watchdog was due";
    ASSERT_GE(robot.zero_at.load(), 0) << "the robot was never stopped during the stall";
    const Micros to_zero = robot.zero_at - cam.stall_start;
    EXPECT_LE(to_zero, 3 * period + 60000) << "stop reached the robot " << to_zero << " us into the stall";
    EXPECT_GE(to_zero, to_write) << "the robot stopped before the stop was written: something else did it";
    EXPECT_EQ(after.trips - before.trips, 1u);
    EXPECT_GE(after.stop_writes - before.stop_writes, 30u);  // again every period while the 3 s lasted
    EXPECT_EQ(after.write_failures, 0u);
    ASSERT_GE(robot.resume_at.load(), 0) << "the robot never drove again";
    EXPECT_LE(robot.resume_at - cam.stall_end, 1'000'000);
    EXPECT_EQ(drv.state(), hal::p2os::LinkState::running);
    std::printf("watchdog: stop written %lld us, zero at the robot %lld us into the stall (period %lld), "
                "%llu stops written, driving again %lld us after it\n",
                static_cast<long long>(to_write), static_cast<long long>(to_zero), static_cast<long long>(period),
                static_cast<unsigned long long>(after.stop_writes - before.stop_writes), static_cast<long long>(robot.resume_at - cam.stall_end));
    wd.stop();
    drv.begin_shutdown(clk.now_us());
}

}  // namespace
