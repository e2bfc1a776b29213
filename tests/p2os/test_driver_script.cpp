// The P2OS driver on simulated time against a hand-scripted robot on a real pty: exact
// handshake order, bytes per cycle within the baud budget, link loss on the cycle the timeout
// passes (with zero motion on the wire in that same cycle), resend / PULSE periods, clamping.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <algorithm>
#include <vector>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/config_packet.hpp"
#include "hal/p2os/driver.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"

using namespace hal::p2os;
using hal::BaseCommand;
using hal::BaseState;
using hal::BaseStatus;
using hal::Micros;
using Bytes = std::vector<std::uint8_t>;

namespace {
constexpr Micros kCycleUs = 58'824;

struct Sent {
    std::uint8_t cmd;
    std::int32_t arg;  // 0 when none
    bool has_arg;
};

class ScriptedRobot {
public:
    ScriptedRobot() {
        termios tio{};
        cfmakeraw(&tio);
        EXPECT_EQ(openpty(&master_, &slave_, name_, &tio, nullptr), 0);
        fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    }
    ~ScriptedRobot() {
        close(master_);
        close(slave_);
    }
    const char* path() const { return name_; }
    // Everything the driver wrote since the last call (waits briefly for the pty to deliver).
    std::vector<Sent> take(std::size_t& bytes) {
        std::vector<Sent> out;
        bytes = 0;
        std::uint8_t b[1024];
        for (;;) {
            pollfd p{master_, POLLIN, 0};
            if (poll(&p, 1, 5) <= 0) break;
            const ssize_t r = read(master_, b, sizeof b);
            if (r <= 0) break;
            bytes += static_cast<std::size_t>(r);
            rx_.feed(b, static_cast<std::size_t>(r), [&](const PacketView& pk) {
                Sent s{pk.data[0], 0, false};
                s.has_arg = decode_int_arg(pk.data + 1, pk.n - 1, s.arg) == ArgStatus::ok;
                out.push_back(s);
            });
        }
        return out;
    }
    void reply(const Bytes& body) {
        std::uint8_t pkt[kMaxPacket];
        const std::size_t n = frame(pkt, sizeof pkt, body.data(), body.size());
        ASSERT_EQ(write(master_, pkt, n), static_cast<ssize_t>(n));
        usleep(2000);  // let the pty deliver before the driver's next poll
    }
    void sip(std::uint16_t x = 0) {
        Sip s;
        s.type = kSipStopped;
        s.xpos = x;
        s.flags = 1;
        std::uint8_t body[kMaxCount];
        const std::size_t n = encode_sip_body(s, body, sizeof body);
        reply(Bytes(body, body + n));
    }

private:
    int master_ = -1, slave_ = -1;
    char name_[128] = {};
    Receiver rx_;
};

struct Harness {
    explicit Harness(int baud = 9600) {
        std::snprintf(cfg.port, sizeof cfg.port, "%s", robot.path());
        cfg.baud = baud;
        cfg.cycle_us = kCycleUs;
    }
    void start() {
        drv = std::make_unique<P2osDriver>(cfg);
        ASSERT_TRUE(drv->open(t));
    }
    // One executive cycle at simulated time t, then what reached the robot in it.
    std::vector<Sent> cycle() {
        status = drv->poll(st, t);
        drv->command(cmd, t);
        t += kCycleUs;
        std::size_t bytes = 0;
        auto s = robot.take(bytes);
        max_bytes = std::max(max_bytes, bytes);
        last_bytes = bytes;
        return s;
    }
    void handshake() {
        auto s = cycle();
        ASSERT_FALSE(s.empty());
        ASSERT_EQ(s.back().cmd, kSync0);
        robot.reply({kSync0});
        ASSERT_EQ(cycle().back().cmd, kSync1);
        robot.reply({kSync1});
        ASSERT_EQ(cycle().back().cmd, kSync2);
        const char id[] = "\x02scripted\0Pioneer\0p2dx";
        robot.reply(Bytes(id, id + sizeof id));
        // OPEN and CONFIG, then the robot's configuration packet (no HOSTBAUD offered).
        for (const Sent& x : cycle()) opened.push_back(x);
        RobotConfigPacket rc;
        rc.trans_vel_max = 750;
        rc.rot_vel_max = 100;
        rc.reset_baud = 0;
        std::uint8_t body[kMaxCount];
        const std::size_t n = encode_config_body(rc, body, sizeof body);
        robot.reply(Bytes(body, body + n));
        for (int i = 0; i < 3; ++i)
            for (const Sent& x : cycle()) opened.push_back(x);
        robot.sip();
        cycle();
        ASSERT_EQ(drv->state(), LinkState::running);
    }
    ScriptedRobot robot;
    P2osConfig cfg;
    std::unique_ptr<P2osDriver> drv;
    Micros t = 1'000'000;
    BaseState st;
    BaseStatus status = BaseStatus::link_down;
    BaseCommand cmd;
    std::size_t max_bytes = 0, last_bytes = 0;
    std::vector<Sent> opened;
};

bool has(const std::vector<Sent>& v, std::uint8_t cmd, std::int32_t arg) {
    for (const Sent& s : v)
        if (s.cmd == cmd && s.arg == arg) return true;
    return false;
}
}  // namespace

TEST(P2osDriverScript, HandshakeOrderAndBytesPerCycleAt9600) {
    Harness h;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    EXPECT_STREQ(h.drv->identity().name, "scripted");
    ASSERT_EQ(h.opened.size(), 7u);
    const std::uint8_t order[] = {kOpen, kConfig, kEnable, kSonar, kSetO, kVel, kRVel};
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(h.opened[i].cmd, order[i]) << i;
    EXPECT_EQ(h.opened[2].arg, 1);  // ENABLE 1
    EXPECT_EQ(h.opened[3].arg, 0);  // SONAR 0
    EXPECT_TRUE(h.drv->has_robot_config());
    // 9600 baud carries 56 bytes in a 58.8 ms cycle; the 54-byte opening goes out over two:
    // OPEN + CONFIG (12), then with the answer ENABLE, SONAR, SETO and the zero motion (42, the
    // zero motion in the reserve kept for it).
    EXPECT_EQ(h.drv->cycle_budget_bytes(), 56);
    EXPECT_LE(h.max_bytes, 56u);
    EXPECT_LE(static_cast<std::int64_t>(h.drv->counters().max_tx_bytes_per_call), 56);
}

TEST(P2osDriverScript, SonarArraysOnRequestAndAnOpeningOverTheBudgetWaits) {
    Harness h;
    h.cfg.sonar_arrays = 3;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    // SONAR 0 (all off), then 3 (bit 0 on, array 1) and 5 (array 2): 69 bytes of opening.
    EXPECT_TRUE(has(h.opened, kSonar, 0));
    EXPECT_TRUE(has(h.opened, kSonar, 3));
    EXPECT_TRUE(has(h.opened, kSonar, 5));
    EXPECT_GT(h.drv->counters().budget_deferrals, 0u);
    EXPECT_LE(h.max_bytes, 56u);
}

TEST(P2osDriverScript, OpeningFitsOneCycleAt115200) {
    Harness h(115200);
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    EXPECT_EQ(h.drv->cycle_budget_bytes(), 677);
    EXPECT_EQ(h.drv->counters().budget_deferrals, 0u);
}

TEST(P2osDriverScript, LinkLossOnTheCycleTheTimeoutPassesWithZeroOnTheWire) {
    Harness h;
    h.cfg.link_timeout_us = 500'000;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    h.cmd = {400, -20};
    for (int i = 0; i < 4; ++i) {
        h.robot.sip();
        h.cycle();
    }
    EXPECT_EQ(h.status, BaseStatus::ok);
    const Micros t_last_sip = h.t;  // the next poll sees this SIP
    h.robot.sip();
    h.cycle();
    int n = 0;
    for (;;) {
        const Micros t_poll = h.t;
        const auto s = h.cycle();
        ++n;
        ASSERT_LT(n, 20);
        if (h.status == BaseStatus::link_down) {
            EXPECT_GT(t_poll - t_last_sip, h.cfg.link_timeout_us);
            EXPECT_LE(t_poll - t_last_sip, h.cfg.link_timeout_us + kCycleUs);
            EXPECT_TRUE(has(s, kVel, 0)) << "zero trans in the same cycle";
            EXPECT_TRUE(has(s, kRVel, 0)) << "zero rot in the same cycle";
            EXPECT_EQ(s.back().cmd, kSync0);
            EXPECT_FALSE(h.st.link_ok);
            EXPECT_FALSE(h.st.motors_enabled);
            break;
        }
        EXPECT_EQ(h.status, BaseStatus::ok);
        EXPECT_FALSE(has(s, kVel, 0));
    }
    EXPECT_EQ(h.drv->counters().link_losses, 1u);
    EXPECT_LE(h.max_bytes, 56u);
}

TEST(P2osDriverScript, UnchangedCommandIsResentAndIdleLinkIsPulsed) {
    Harness h;
    h.cfg.resend_period_us = 500'000;
    h.cfg.pulse_period_us = 500'000;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    h.cmd = {200, 0};
    std::vector<Micros> vel_at;
    const Micros t0 = h.t;
    for (int i = 0; i < 52; ++i) {  // ~3 s
        if (i % 2 == 0) h.robot.sip();
        const Micros now = h.t;
        for (const Sent& s : h.cycle())
            if (s.cmd == kVel) vel_at.push_back(now);
    }
    ASSERT_GE(vel_at.size(), 6u);
    EXPECT_EQ(vel_at.front(), t0);  // the change goes out in its own cycle
    for (std::size_t i = 1; i < vel_at.size(); ++i) {
        EXPECT_GE(vel_at[i] - vel_at[i - 1], 500'000);
        EXPECT_LE(vel_at[i] - vel_at[i - 1], 500'000 + kCycleUs);
    }
    // The repeats keep the link busy, so no PULSE was needed; with repeats off it pulses.
    EXPECT_EQ(h.drv->counters().pulses_sent, 0u);
}

TEST(P2osDriverScript, PulsesWhenNothingElseIsSent) {
    Harness h;
    h.cfg.resend_period_us = 60'000'000;
    h.cfg.pulse_period_us = 400'000;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    std::vector<Micros> pulse_at;
    for (int i = 0; i < 52; ++i) {
        if (i % 2 == 0) h.robot.sip();
        const Micros now = h.t;
        for (const Sent& s : h.cycle())
            if (s.cmd == kPulse) pulse_at.push_back(now);
    }
    ASSERT_GE(pulse_at.size(), 6u);
    for (std::size_t i = 1; i < pulse_at.size(); ++i) {
        EXPECT_GE(pulse_at[i] - pulse_at[i - 1], 400'000);
        EXPECT_LE(pulse_at[i] - pulse_at[i - 1], 400'000 + kCycleUs);
    }
}

TEST(P2osDriverScript, CommandsAreClampedAndStopIsImmediate) {
    Harness h;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    h.cmd = {5000, -900};
    h.robot.sip();
    auto s = h.cycle();
    EXPECT_TRUE(has(s, kVel, 750));
    EXPECT_TRUE(has(s, kRVel, -100));
    h.drv->stop(h.t);  // safe state from outside the normal poll/command order
    std::size_t bytes = 0;
    s = h.robot.take(bytes);
    EXPECT_TRUE(has(s, kVel, 0));
    EXPECT_TRUE(has(s, kRVel, 0));
    EXPECT_EQ(h.drv->sent_command().trans_mm_s, 0);
}

TEST(P2osDriverScript, OwnerThatStopsCommandingGetsZeroMotion) {
    Harness h;
    h.cfg.command_timeout_us = 300'000;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    h.cmd = {300, 15};
    h.robot.sip();
    ASSERT_TRUE(has(h.cycle(), kVel, 300));
    // Only poll() from now on, as an executive whose actuate stage hangs would.
    const Micros t_last_command = h.t - kCycleUs;
    bool zeroed = false;
    for (int i = 0; i < 10 && !zeroed; ++i) {
        h.robot.sip();
        h.drv->poll(h.st, h.t);
        std::size_t bytes = 0;
        const auto s = h.robot.take(bytes);
        if (has(s, kVel, 0) && has(s, kRVel, 0)) {
            zeroed = true;
            EXPECT_GT(h.t - t_last_command, h.cfg.command_timeout_us);
            EXPECT_LE(h.t - t_last_command, h.cfg.command_timeout_us + kCycleUs);
        }
        h.t += kCycleUs;
    }
    EXPECT_TRUE(zeroed);
    EXPECT_EQ(h.drv->counters().command_timeouts, 1u);
    EXPECT_EQ(h.drv->state(), LinkState::running);  // the link itself is fine
}

TEST(P2osDriverScript, OdometryComesFromTheSipCounters) {
    Harness h;
    h.start();
    ASSERT_NO_FATAL_FAILURE(h.handshake());
    h.robot.sip(32760);  // just behind the origin, then across the wrap
    h.cycle();
    EXPECT_NEAR(h.st.x_mm, -8 * 0.84, 1e-9);
    h.robot.sip(20);
    h.cycle();
    EXPECT_NEAR(h.st.x_mm, 20 * 0.84, 1e-9);
    EXPECT_TRUE(h.st.motors_enabled);
    EXPECT_TRUE(h.st.link_ok);
}

TEST(P2osDriverScript, ConfigErrorsAreReportedNotDefaulted) {
    P2osConfig cfg;
    cfg.baud = 4800;
    P2osDriver d(cfg);
    EXPECT_FALSE(d.open(0));
    EXPECT_NE(std::strstr(d.error(), "4800"), nullptr);
    BaseState st;
    EXPECT_EQ(d.poll(st, 0), BaseStatus::fault);
    P2osConfig empty;
    empty.port[0] = 0;
    P2osDriver e(empty);
    EXPECT_FALSE(e.open(0));
    EXPECT_NE(std::strstr(e.error(), "port"), nullptr);
}
