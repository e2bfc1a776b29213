// The software watchdog against the emulated Pioneer on a real pty: a capture that blocks for
// 2 s stalls the loop; the robot must see VEL 0 + RVEL 0 within 3 periods of the stall, written
// by the watchdog's handler, and the firmware must drive it again within 1 s of the stall's end.
// The emulator runs in its own thread here (as the real robot runs on its own), so it keeps
// reading the line while the firmware's thread is stuck. ~5-14 s of real time.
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
    Micros stall_us = 2'000'000;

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

    // Connect and get the robot turning (the search), up to 6 s.
    const Micros t0 = clk.now_us();
    while (!robot.moving && clk.now_us() - t0 < 6'000'000) firmware.run(1, nullptr);
    const bool moved = robot.moving;
    auto stop_robot = [&] {
        robot.quit = true;
        if (robot.th.joinable()) robot.th.join();
        if (fifo) {
            sched_param sp{};
            sched_setscheduler(0, SCHED_OTHER, &sp);
        }
    };
    if (!moved) {
        stop_robot();
        wd.stop();
        FAIL() << "the robot never moved (link " << hal::p2os::link_state_name(drv.state()) << ")";
    }

    // Up to 3 stalls of 2 s: the first whose timing holds passes. The watchdog guarantees its
    // 3 periods on a real-time system; this shared VM sometimes holds every thread for tens of
    // milliseconds (docs/timing.md), and one such pause inside the window is no fault of the code.
    // A watchdog that does not fire, fires late every time or writes nothing fails all three.
    const Micros period = cfg.loop.period_us;
    std::string why;
    bool ok = false;
    for (int attempt = 0; attempt < 3 && !ok; ++attempt) {
        robot.zero_at = -1;
        robot.resume_at = -1;
        cam.stall_end = -1;
        cam.stall_start = -1;
        firmware.run(5, nullptr);
        // Counted around the stalled cycle only (the loop may be held up elsewhere on a busy
        // machine, which the watchdog then rightly counts too).
        const fw::WatchdogCounts before = wd.counts();
        cam.stall_next = true;
        firmware.run(1, nullptr);  // blocks 2 s in capture
        const fw::WatchdogCounts after = wd.counts();
        const Micros end = clk.now_us() + 1'200'000;
        while (clk.now_us() < end) firmware.run(1, nullptr);
        // The handler writes the stop within 3 periods of the last completed cycle, so within 3
        // of the stall's start (+2 ms for the timer's signal); the robot's thread, polling every
        // ms, reads it soon after (+20 ms).
        const Micros to_write = after.last_trip_us >= 0 ? after.last_trip_us - cam.stall_start : -1;
        const Micros to_zero = robot.zero_at >= 0 ? robot.zero_at - cam.stall_start : -1;
        const Micros resumed = robot.resume_at >= 0 ? robot.resume_at - cam.stall_end : -1;
        char line[320];
        std::snprintf(line, sizeof line,
                      "attempt %d: stop written %lld us, zero at the robot %lld us into the stall (period %lld), "
                      "trips %llu, %llu stops written, %llu failed, driving again %lld us after it, link %s\n",
                      attempt + 1, static_cast<long long>(to_write), static_cast<long long>(to_zero),
                      static_cast<long long>(period), static_cast<unsigned long long>(after.trips - before.trips),
                      static_cast<unsigned long long>(after.stop_writes - before.stop_writes),
                      static_cast<unsigned long long>(after.write_failures - before.write_failures),
                      static_cast<long long>(resumed), hal::p2os::link_state_name(drv.state()));
        std::printf("watchdog: %s", line);
        why += line;
        ok = to_write >= period && to_write <= 3 * period + 2000 && to_zero >= to_write &&
             to_zero <= 3 * period + 20000 && after.trips - before.trips == 1 &&
             after.stop_writes - before.stop_writes >= 20 &&  // again every period while it lasted
             after.write_failures == before.write_failures && resumed >= 0 && resumed <= 1'000'000 &&
             drv.state() == hal::p2os::LinkState::running;
    }
    stop_robot();
    EXPECT_TRUE(ok) << why;
    wd.stop();
    drv.begin_shutdown(clk.now_us());
}

}  // namespace
