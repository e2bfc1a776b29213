// The emulator's TCP sessions as MobileSim runs them: each client a fresh robot (odometry at
// zero, motors off), the session over when the client goes, a second client refused with a
// logged reason, HOSTBAUD accepted and ignored. Real sockets on the real clock, generous bounds.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/p2os/codec.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/p2os/receiver.hpp"
#include "tests/p2os/emu_rig.hpp"

using namespace p2os_test;

namespace {
int tcp_port() {
    static int n = 0;
    return 20101 + (getpid() * 7 + n++) % 20000;
}

struct Client {
    explicit Client(int port) {
        fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    }
    ~Client() { hang_up(); }
    void hang_up() {
        if (fd >= 0) close(fd);
        fd = -1;
    }
    void cmd(std::uint8_t c) {
        std::uint8_t b[8];
        const std::size_t n = encode_cmd(b, sizeof b, c);
        EXPECT_EQ(write(fd, b, n), static_cast<ssize_t>(n));
    }
    void cmd_int(std::uint8_t c, std::int32_t v) {
        std::uint8_t b[12];
        const std::size_t n = encode_int(b, sizeof b, c, v);
        EXPECT_EQ(write(fd, b, n), static_cast<ssize_t>(n));
    }
    // Reads what is there; false once the emulator closed the connection.
    bool pump() {
        pollfd p{fd, POLLIN, 0};
        while (poll(&p, 1, 0) == 1) {
            std::uint8_t in[512];
            const ssize_t r = read(fd, in, sizeof in);
            if (r <= 0) return false;
            rx.feed(in, static_cast<std::size_t>(r), [&](const PacketView& pk) { types.push_back(pk.data[0]); });
        }
        return true;
    }
    int count(std::uint8_t type) const {
        int n = 0;
        for (std::uint8_t t : types) n += t == type;
        return n;
    }
    int fd = -1;
    bool ok = false;
    Receiver rx;
    std::vector<std::uint8_t> types;
};

struct TcpRig {
    TcpRig() : port(tcp_port()) {
        log = fmemopen(logbuf, sizeof logbuf - 1, "w");
        emu.set_log(log, false);
        listening = emu.listen_tcp(port);
    }
    ~TcpRig() { std::fclose(log); }
    // Steps the emulator every 2 ms until pred() or max_us.
    template <typename Pred>
    bool until(Micros max_us, Pred pred) {
        const Micros end = clk.now_us() + max_us;
        while (clk.now_us() < end) {
            emu.step(clk.now_us());
            if (pred()) return true;
            clk.sleep_until_us(clk.now_us() + 2000);
        }
        return false;
    }
    void open_session(Client& c) {
        ASSERT_TRUE(c.ok);
        ASSERT_TRUE(until(1'000'000, [&] { return emu.session_channel() == EmuChannel::tcp; }));
        c.cmd(kSync0);
        c.cmd(kSync1);
        c.cmd(kSync2);
        c.cmd(kOpen);
        c.cmd_int(kEnable, 1);
        ASSERT_TRUE(until(1'000'000, [&] { return emu.motors_enabled(); }));
    }
    std::string text() {
        std::fflush(log);
        return logbuf;
    }
    int port;
    PioneerEmulator emu;
    hal::MonotonicClock clk;
    char logbuf[8192] = {};
    std::FILE* log = nullptr;
    bool listening = false;
};
}  // namespace

TEST(EmuTcp, EachClientAFreshSessionEndedByItsDisconnect) {
    TcpRig r;
    ASSERT_TRUE(r.listening) << r.emu.error();
    {
        Client a(r.port);
        ASSERT_NO_FATAL_FAILURE(r.open_session(a));
        a.cmd_int(kVel, 300);
        ASSERT_TRUE(r.until(3'000'000, [&] { a.pump(); return r.emu.pose().x_mm > 50; }));
        EXPECT_GT(a.count(kSipMoving), 0);
        a.hang_up();
        ASSERT_TRUE(r.until(1'000'000, [&] { return r.emu.link() == EmuLink::waiting; }));
        EXPECT_FALSE(r.emu.motors_enabled()) << "the session ends with the client";
        EXPECT_EQ(r.emu.trans_setpoint_mm_s(), 0);
        EXPECT_EQ(r.emu.session_channel(), EmuChannel::none);
    }
    const double x_before = r.emu.pose().x_mm;
    EXPECT_GT(x_before, 50);
    Client b(r.port);
    ASSERT_TRUE(b.ok);
    ASSERT_TRUE(r.until(1'000'000, [&] { return r.emu.session_channel() == EmuChannel::tcp; }));
    EXPECT_NEAR(r.emu.pose().x_mm, 0, 1e-9) << "fresh session: odometry reset";
    EXPECT_FALSE(r.emu.motors_enabled());
    ASSERT_NO_FATAL_FAILURE(r.open_session(b));
    ASSERT_TRUE(r.until(1'000'000, [&] { b.pump(); return b.count(kSipStopped) + b.count(kSipMoving) > 2; }));
    EXPECT_EQ(r.emu.counters().sessions, 2u);
    EXPECT_NE(r.text().find("session ended: tcp client disconnected"), std::string::npos) << r.text();
}

TEST(EmuTcp, SecondClientIsRefusedWithALoggedReason) {
    TcpRig r;
    ASSERT_TRUE(r.listening) << r.emu.error();
    Client a(r.port);
    ASSERT_NO_FATAL_FAILURE(r.open_session(a));
    Client b(r.port);
    ASSERT_TRUE(b.ok);  // the kernel accepts; the emulator closes it
    bool closed = false;
    ASSERT_TRUE(r.until(1'000'000, [&] { return closed = !b.pump(); }));
    EXPECT_TRUE(closed);
    EXPECT_EQ(r.emu.counters().tcp_refused, 1u);
    EXPECT_NE(r.text().find("tcp client refused: a client is already connected"), std::string::npos) << r.text();
    const int before = a.count(kSipStopped);
    ASSERT_TRUE(r.until(1'000'000, [&] { a.pump(); return a.count(kSipStopped) > before + 3; }))
        << "the first client's session goes on";
}

TEST(EmuTcp, HostbaudIsAcceptedAndIgnoredOnTcp) {
    TcpRig r;
    ASSERT_TRUE(r.listening) << r.emu.error();
    Client a(r.port);
    ASSERT_NO_FATAL_FAILURE(r.open_session(a));
    a.cmd_int(kHostBaud, 4);
    const int before = a.count(kSipStopped);
    ASSERT_TRUE(r.until(1'000'000, [&] { a.pump(); return a.count(kSipStopped) > before + 3; }));
    EXPECT_EQ(r.emu.counters().cmd_count[kHostBaud], 1u);
    EXPECT_EQ(r.emu.counters().hostbaud_switches, 0u);
    EXPECT_EQ(r.emu.counters().unsupported, 0u);
    EXPECT_EQ(r.emu.line_baud(), 0);
}

TEST(EmuTcp, TcpClientRefusedWhileTheSerialHostHoldsTheRobot) {
    Rig rig;
    const int port = tcp_port();
    ASSERT_TRUE(rig.emu.listen_tcp(port)) << rig.emu.error();
    rig.start();
    ASSERT_TRUE(rig.connect(3'000'000));
    Client c(port);
    ASSERT_TRUE(c.ok);
    bool closed = false;
    ASSERT_TRUE(rig.run_until(1'000'000, [&] { return closed = !c.pump(); }));
    EXPECT_EQ(rig.emu.counters().tcp_refused, 1u);
    EXPECT_EQ(rig.drv->state(), LinkState::running);
}
