// One emulator and one driver on a real pty and the real clock, stepped the way the executive
// would: the emulator every 2 ms, the driver once per 58.8 ms cycle (poll, then command).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include "hal/clock.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/p2os/emulator.hpp"

namespace p2os_test {
using namespace hal::p2os;
using hal::BaseCommand;
using hal::BaseState;
using hal::BaseStatus;
using hal::Micros;

inline constexpr Micros kCycleUs = 58'824;  // 17 Hz
inline constexpr Micros kEmuTickUs = 2'000;

inline std::string unique_link() {
    static int n = 0;
    return "/tmp/p2os_emu_" + std::to_string(getpid()) + "_" + std::to_string(n++);
}

// One emulator and one driver, stepped the way the executive would: the emulator every 2 ms,
// the driver once per 58.8 ms cycle (poll, then command).
struct Rig {
    explicit Rig(const EmulatorConfig& ec = EmulatorConfig{}) : link(unique_link()), emu(ec) {
        EXPECT_TRUE(emu.open_pty(link.c_str())) << emu.error();
        std::snprintf(cfg.port, sizeof cfg.port, "%s", link.c_str());
        cfg.cycle_us = kCycleUs;
    }
    ~Rig() {
        drv.reset();
        unlink(link.c_str());
    }
    void start() {
        drv = std::make_unique<P2osDriver>(cfg);
        ASSERT_TRUE(drv->open(clk.now_us())) << drv->error();
        next_cycle = clk.now_us();
    }
    // Runs until pred() holds after a driver cycle or max_us passes; returns whether it held.
    template <typename Pred>
    bool run_until(Micros max_us, Pred pred) {
        const Micros end = clk.now_us() + max_us;
        for (;;) {
            const Micros now = clk.now_us();
            emu.step(now);
            if (drv && now >= next_cycle) {
                status = drv->poll(st, now);
                if (!drv->done()) drv->command(cmd, now);
                ++cycles;
                next_cycle += kCycleUs;
                if (next_cycle < now) next_cycle = now + kCycleUs;
                if (pred()) return true;
            }
            if (now >= end) return false;
            clk.sleep_until_us(now + kEmuTickUs);
        }
    }
    void run_for(Micros us) {
        run_until(us, [] { return false; });
    }
    bool connect(Micros max_us = 1'500'000) {
        return run_until(max_us, [&] { return drv->state() == LinkState::running; });
    }
    // A cycle never carries more than the baud allows.
    void expect_budget_kept() const {
        ASSERT_TRUE(drv);
        EXPECT_LE(static_cast<std::int64_t>(drv->counters().max_tx_bytes_per_call),
                  drv->cycle_budget_bytes());
    }

    std::string link;
    PioneerEmulator emu;
    P2osConfig cfg;
    std::unique_ptr<P2osDriver> drv;
    hal::MonotonicClock clk;
    Micros next_cycle = 0;
    BaseState st;
    BaseStatus status = BaseStatus::link_down;
    BaseCommand cmd;
    int cycles = 0;
};

}  // namespace p2os_test
