// The fault table of docs/reliability.md, measured: the whole firmware (fw::Firmware over HalSet,
// port=emulator: the real P2OS driver over a pty to the emulator, real clock) playing, then one
// fault at a time. For each: how long until the robot is commanded to zero (the emulator's
// setpoints, i.e. what reached the robot) or stops by its own watchdog, and how long after the
// fault ends until it drives again. Each test prints one "fault-table:" line (the figures in
// docs/reliability.md) and asserts the bound the table states. About 30 s of real time.
#include <gtest/gtest.h>

#include <time.h>

#include <cstdio>
#include <string>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "firmware/hal_setup.hpp"
#include "hal/clock.hpp"
#include "hal/p2os/emulator.hpp"

namespace {

using hal::CaptureStatus;
using hal::Micros;
using hal::p2os::LinkState;

// The camera as the firmware sees it, with one fault switched on and off by the test.
class FaultCamera final : public hal::FrameSource {
public:
    enum class Mode { none, lost, stalled, corrupt, slow_once };
    explicit FaultCamera(hal::FrameSource& inner) : inner_(inner) {}
    CaptureStatus capture(hal::CameraFrame& out, Micros now_us) override {
        switch (mode) {
            case Mode::lost: return CaptureStatus::device_lost;
            case Mode::stalled: return CaptureStatus::timeout;  // the grabber's poll times out
            case Mode::corrupt: return CaptureStatus::corrupt;
            case Mode::slow_once: {
                mode = Mode::none;
                const timespec ts{0, 200'000'000};  // one capture blocks 200 ms: the loop overruns
                nanosleep(&ts, nullptr);
                break;
            }
            case Mode::none: break;
        }
        return inner_.capture(out, now_us);
    }
    Mode mode = Mode::none;

private:
    hal::FrameSource& inner_;
};

fw::HalSet& hal_set() {
    static fw::HalSet hs;
    return hs;
}
fw::Firmware& firmware() {
    static fw::Firmware f;
    return f;
}

struct Rig {
    hal::MonotonicClock clk;
    fw::Config cfg;
    FaultCamera* camera = nullptr;
    hal::p2os::PioneerEmulator* emu = nullptr;
    hal::p2os::P2osDriver* drv = nullptr;

    Rig() {
        cfg.loop.realtime = true;
        cfg.robot.port = "emulator";
        std::string err;
        EXPECT_TRUE(hal_set().init(cfg, clk.now_us(), err)) << err;
        static FaultCamera* cam = nullptr;
        delete cam;
        cam = new FaultCamera(hal_set().camera());
        camera = cam;
        EXPECT_TRUE(firmware().init(cfg, clk, clk, *camera, hal_set().base(), err)) << err;
        emu = hal_set().emulator();
        drv = hal_set().p2os();
    }
    ~Rig() {
        firmware().stop();
        hal_set().shutdown(clk, 500'000);
    }
    bool moving() const { return emu->trans_setpoint_mm_s() != 0 || emu->rot_setpoint_deg_s() != 0; }
    template <typename Pred>
    bool run_until(Micros max_us, Pred pred) {
        const Micros end = clk.now_us() + max_us;
        while (clk.now_us() < end) {
            firmware().run_cycle();
            if (pred()) return true;
        }
        return false;
    }
    void run_for(Micros us) {
        run_until(us, [] { return false; });
    }
    // Connected and the behaviours driving.
    bool playing() { return run_until(4'000'000, [&] { return drv->state() == LinkState::running && moving(); }); }
};

// Runs the fault from now for hold_us; returns ms (and cycles) from onset to zero at the robot
// (-1: never) and from the end of the fault to the robot driving again (-1: not within 6 s).
// Bounds are asserted in cycles where the loop is what decides, so a loaded machine that
// stretches the periods does not fail them; the ms are what the table reports.
struct Measured {
    double zero_ms = -1, recover_ms = -1;
    int zero_cycles = -1, recover_cycles = -1;
};

template <typename On, typename Off>
Measured measure(Rig& r, Micros hold_us, On on, Off off) {
    Measured m;
    const Micros t0 = r.clk.now_us();
    on();
    int n = 0;
    r.run_until(hold_us, [&] {
        ++n;
        if (m.zero_ms < 0 && !r.moving()) {
            m.zero_ms = (r.clk.now_us() - t0) * 1e-3;
            m.zero_cycles = n;
        }
        return false;
    });
    off();
    const Micros t1 = r.clk.now_us();
    n = 0;
    if (r.run_until(6'000'000, [&] { return ++n, r.moving(); })) {
        m.recover_ms = (r.clk.now_us() - t1) * 1e-3;
        m.recover_cycles = n;
    }
    return m;
}

void report(const char* fault, const Measured& m, const char* note = "") {
    std::printf("fault-table: %-16s zero at the robot %7.0f ms, driving again %6.0f ms after the fault ends%s\n", fault,
                m.zero_ms, m.recover_ms, note);
}

const double kPeriodMs = 58.824;

TEST(FaultTable, CameraLostZeroesTheMotorsInTheSameCycle) {
    Rig r;
    ASSERT_TRUE(r.playing());
    const Measured m = measure(r, 800'000, [&] { r.camera->mode = FaultCamera::Mode::lost; },
                               [&] { r.camera->mode = FaultCamera::Mode::none; });
    report("camera lost", m);
    ASSERT_GE(m.zero_ms, 0);
    EXPECT_EQ(m.zero_cycles, 1);  // zero at the robot after the first cycle that saw the fault
    ASSERT_GE(m.recover_ms, 0);
    EXPECT_LE(m.recover_cycles, 3);
    EXPECT_GT(firmware().blackboard().faults.capture[static_cast<int>(CaptureStatus::device_lost)], 0u);
}

TEST(FaultTable, CameraStalledZeroesTheMotorsInTheSameCycle) {
    Rig r;
    ASSERT_TRUE(r.playing());
    const Measured m = measure(r, 800'000, [&] { r.camera->mode = FaultCamera::Mode::stalled; },
                               [&] { r.camera->mode = FaultCamera::Mode::none; });
    report("camera stalled", m);
    ASSERT_GE(m.zero_ms, 0);
    EXPECT_EQ(m.zero_cycles, 1);  // zero at the robot after the first cycle that saw the fault
    ASSERT_GE(m.recover_ms, 0);
    EXPECT_LE(m.recover_cycles, 3);
}

TEST(FaultTable, CameraCorruptZeroesTheMotorsInTheSameCycle) {
    Rig r;
    ASSERT_TRUE(r.playing());
    const Measured m = measure(r, 800'000, [&] { r.camera->mode = FaultCamera::Mode::corrupt; },
                               [&] { r.camera->mode = FaultCamera::Mode::none; });
    report("camera corrupt", m);
    ASSERT_GE(m.zero_ms, 0);
    EXPECT_EQ(m.zero_cycles, 1);  // zero at the robot after the first cycle that saw the fault
    ASSERT_GE(m.recover_ms, 0);
    EXPECT_LE(m.recover_cycles, 3);
}

TEST(FaultTable, SerialMutedZeroesTheMotorsAfterTheLinkTimeout) {
    Rig r;
    ASSERT_TRUE(r.playing());
    const Measured m = measure(r, 1'200'000, [&] { r.emu->faults().mute = true; },
                               [&] { r.emu->faults().mute = false; });
    report("serial muted", m);
    ASSERT_GE(m.zero_ms, 0);
    // Declared after link_timeout_us (500 ms) without a SIP; the last SIP came up to 100 ms before.
    EXPECT_LE(m.zero_ms, r.cfg.robot.link_timeout_us * 1e-3 + 4 * kPeriodMs);
    // Reconnecting is the driver's handshake on the real clock: under a load average of 25 it
    // took over 3 s, so the bound here is generous; the table reports what it took.
    ASSERT_GE(m.recover_ms, 0);
    EXPECT_LE(m.recover_ms, 5000);
}

TEST(FaultTable, SerialVanishedLeavesTheRobotToItsOwnWatchdog) {
    Rig r;
    ASSERT_TRUE(r.playing());
    // Nothing reaches a robot whose port is gone: its P2OS watchdog (2 s without a command)
    // is what stops it. Measured on the emulator's watchdog.
    Measured m;
    const Micros t0 = r.clk.now_us();
    r.emu->vanish();
    r.run_until(3'000'000, [&] {
        if (m.zero_ms < 0 && r.emu->watchdog_tripped()) m.zero_ms = (r.clk.now_us() - t0) * 1e-3;
        return m.zero_ms >= 0;
    });
    ASSERT_TRUE(r.emu->come_back());
    const Micros t1 = r.clk.now_us();
    if (r.run_until(6'000'000, [&] { return r.drv->state() == LinkState::running && r.moving() && !r.emu->watchdog_tripped(); }))
        m.recover_ms = (r.clk.now_us() - t1) * 1e-3;
    report("serial vanished", m, " (robot's own watchdog)");
    ASSERT_GE(m.zero_ms, 0);
    EXPECT_GE(m.zero_ms, 1800);
    EXPECT_LE(m.zero_ms, 2000 + 4 * kPeriodMs);  // the emulator is stepped once a cycle
    ASSERT_GE(m.recover_ms, 0);
    // The reopen back-off has reached its 400 ms by then, then the handshake and the first SIP
    // (generous for a loaded machine, as above).
    EXPECT_LE(m.recover_ms, 5000);
}

TEST(FaultTable, CorruptedSerialBytesAreNoFaultTheRobotKeepsPlaying) {
    Rig r;
    ASSERT_TRUE(r.playing());
    hal::p2os::EmulatorFaults& f = r.emu->faults();
    f.corrupt_fraction = 0.01;
    f.drop_fraction = 0.005;
    f.garbage_period_us = 250'000;
    f.garbage_bytes = 40;
    const std::uint64_t losses0 = r.drv->counters().link_losses;
    int zero_cycles = 0, cycles = 0;
    r.run_until(2'000'000, [&] {
        ++cycles;
        zero_cycles += !r.moving();
        return false;
    });
    f = hal::p2os::EmulatorFaults{};
    std::printf("fault-table: %-16s no stop: link losses %llu, bytes corrupted %llu, %d of %d cycles at zero\n",
                "serial corrupted", static_cast<unsigned long long>(r.drv->counters().link_losses - losses0),
                static_cast<unsigned long long>(r.emu->counters().bytes_corrupted), zero_cycles, cycles);
    EXPECT_EQ(r.drv->counters().link_losses, losses0);
    EXPECT_GT(r.emu->counters().bytes_corrupted, 0u);
    EXPECT_GT(r.drv->rx_counters().bad_checksum + r.drv->rx_counters().bad_count + r.drv->rx_counters().preempted, 0u);
}

TEST(FaultTable, ALoopOverrunKeepsTheLastSetpointForItsLength) {
    Rig r;
    ASSERT_TRUE(r.playing());
    r.run_for(300'000);
    const std::uint64_t misses0 = firmware().executive().loop_stats().deadline_misses;
    const Micros last_before = r.emu->last_command_us();
    const Micros t0 = r.clk.now_us();
    r.camera->mode = FaultCamera::Mode::slow_once;
    firmware().run_cycle();  // the overrunning cycle
    const Micros t1 = r.clk.now_us();
    // The next command after the overrun, and the cycles it took.
    Micros gap = -1;
    int cycles = 0;
    r.run_until(1'000'000, [&] {
        ++cycles;
        if (r.emu->last_command_us() > t1) gap = r.emu->last_command_us() - last_before;
        return gap >= 0;
    });
    std::printf("fault-table: %-16s no stop: the robot kept its setpoint %.0f ms without a command (overrun %.0f ms), "
                "deadline misses +%llu, driving on the next cycle\n",
                "loop overrun", gap * 1e-3, (t1 - t0) * 1e-3,
                static_cast<unsigned long long>(firmware().executive().loop_stats().deadline_misses - misses0));
    EXPECT_GE(t1 - t0, 200'000);
    EXPECT_GT(firmware().executive().loop_stats().deadline_misses, misses0);
    ASSERT_GE(gap, 0);
    EXPECT_GE(gap, t1 - t0);  // nothing reached the robot while the loop overran
    EXPECT_LE(cycles, 2);     // and the next cycle (or the one after) drove again
    EXPECT_TRUE(r.moving());
}

}  // namespace
