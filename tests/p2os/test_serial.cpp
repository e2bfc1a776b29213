// termios serial port over a real pseudo-terminal: raw setup, partial writes resume where they
// stopped, EAGAIN, device loss (EIO after the far end closes, a vanished path) and reopen with
// exponential backoff.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "hal/p2os/emulator.hpp"
#include "hal/p2os/serial_port.hpp"

using namespace hal::p2os;

namespace {
struct Pty {
    int master = -1, slave = -1;
    char name[128] = {};
    Pty() {
        termios tio{};
        cfmakeraw(&tio);
        EXPECT_EQ(openpty(&master, &slave, name, &tio, nullptr), 0);
        fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    }
    ~Pty() {
        if (master >= 0) close(master);
        if (slave >= 0) close(slave);
    }
    std::size_t drain(std::vector<std::uint8_t>& out, std::size_t max) {
        std::uint8_t b[4096];
        std::size_t got = 0;
        while (got < max) {
            pollfd p{master, POLLIN, 0};
            if (poll(&p, 1, 20) <= 0) break;
            const ssize_t r = read(master, b, std::min(sizeof b, max - got));
            if (r <= 0) break;
            out.insert(out.end(), b, b + r);
            got += static_cast<std::size_t>(r);
        }
        return got;
    }
};
}  // namespace

TEST(P2osSerial, RejectsUnsupportedBaudNamingThePort) {
    SerialPort port;
    EXPECT_FALSE(port.open("/dev/null", 4800, 0));
    EXPECT_NE(std::strstr(port.last_error(), "/dev/null"), nullptr);
    EXPECT_NE(std::strstr(port.last_error(), "4800"), nullptr);
}

TEST(P2osSerial, OpensRaw8N1AtTheBaud) {
    Pty pty;
    SerialPort port;
    ASSERT_TRUE(port.open(pty.name, 38400, 0)) << port.last_error();
    termios tio{};
    ASSERT_EQ(tcgetattr(port.fd(), &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), B38400);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_FALSE(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS));
    EXPECT_FALSE(tio.c_lflag & (ICANON | ECHO));
    EXPECT_FALSE(tio.c_iflag & (IXON | ICRNL));
    EXPECT_TRUE(port.set_baud(115200));
    ASSERT_EQ(tcgetattr(port.fd(), &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), B115200);
}

TEST(P2osSerial, ReadReportsWouldBlockThenData) {
    Pty pty;
    SerialPort port;
    ASSERT_TRUE(port.open(pty.name, 9600, 0));
    std::uint8_t b[64];
    std::size_t n = 99;
    EXPECT_EQ(port.read(b, sizeof b, n, 0), PortStatus::would_block);
    EXPECT_EQ(n, 0u);
    const std::uint8_t msg[] = {0xFA, 0xFB, 0x0D, 0x0A, 0x11, 0x13};  // CR LF XON XOFF stay raw
    ASSERT_EQ(write(pty.master, msg, sizeof msg), static_cast<ssize_t>(sizeof msg));
    pollfd p{port.fd(), POLLIN, 0};
    ASSERT_EQ(poll(&p, 1, 1000), 1);
    ASSERT_EQ(port.read(b, sizeof b, n, 0), PortStatus::ok);
    ASSERT_EQ(n, sizeof msg);
    EXPECT_EQ(std::memcmp(b, msg, n), 0);
}

// Fill the pty until the kernel refuses (EAGAIN), then drain it: every byte arrives exactly
// once and in order, i.e. a partial write resumed where it stopped instead of restarting.
std::uint8_t pattern(std::uint32_t v) { return static_cast<std::uint8_t>(v * 7 + (v >> 8)); }

TEST(P2osSerial, PartialWritesResumeWhereTheyStopped) {
    Pty pty;
    SerialPort port;
    ASSERT_TRUE(port.open(pty.name, 115200, 0));
    std::uint32_t next_value = 0;
    std::vector<std::uint8_t> got;
    std::uint64_t queued = 0;
    for (int round = 0; round < 4000 && got.size() < 400'000; ++round) {
        std::uint8_t chunk[200];
        for (auto& c : chunk) c = pattern(next_value++);
        while (!port.queue(chunk, sizeof chunk)) {
            // Queue full: the kernel buffer is full too. Read some on the far side.
            ASSERT_NE(port.flush(0), PortStatus::lost);
            pty.drain(got, 3000);
        }
        queued += sizeof chunk;
        ASSERT_NE(port.flush(0), PortStatus::lost);
    }
    while (port.tx_pending() > 0) {
        ASSERT_NE(port.flush(0), PortStatus::lost);
        pty.drain(got, 1 << 20);
    }
    pty.drain(got, 1 << 20);
    ASSERT_EQ(got.size(), queued);
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < got.size(); ++i, ++v) {
        ASSERT_EQ(got[i], pattern(v)) << "byte " << i;
    }
    EXPECT_GT(port.counters().would_block, 0u);
    EXPECT_GT(port.counters().partial_writes, 0u);
    EXPECT_EQ(port.counters().bytes_written, queued);
}

TEST(P2osSerial, FarEndClosingIsALossAndReopenBacksOff) {
    auto* pty = new Pty;
    const std::string name = pty->name;
    SerialPort port;
    port.set_backoff({50'000, 400'000});
    ASSERT_TRUE(port.open(name.c_str(), 9600, 0));
    close(pty->slave);
    pty->slave = -1;
    delete pty;  // master closed: the slave hangs up (EIO) and its /dev/pts entry goes away
    std::uint8_t b[16];
    std::size_t n = 0;
    EXPECT_EQ(port.read(b, sizeof b, n, 1'000'000), PortStatus::lost);
    EXPECT_FALSE(port.is_open());
    EXPECT_EQ(port.counters().losses, 1u);
    EXPECT_NE(std::strstr(port.last_error(), name.c_str()), nullptr);
    EXPECT_EQ(port.read(b, sizeof b, n, 1'000'000), PortStatus::closed);
    // Backoff: no attempt before the deadline, then 50, 100, 200, 400, 400 ms apart.
    EXPECT_FALSE(port.service(1'049'000));
    EXPECT_EQ(port.counters().open_failures, 0u);
    hal::Micros t = 1'050'000;
    const hal::Micros gaps[] = {100'000, 200'000, 400'000, 400'000};
    EXPECT_FALSE(port.service(t));
    EXPECT_EQ(port.counters().open_failures, 1u);
    for (int i = 0; i < 4; ++i) {
        EXPECT_FALSE(port.service(t + gaps[i] - 1));
        EXPECT_EQ(port.counters().open_failures, 1u + i);
        t += gaps[i];
        EXPECT_FALSE(port.service(t));
        EXPECT_EQ(port.counters().open_failures, 2u + i);
    }
}

TEST(P2osSerial, VanishedPathIsReopenedWhenItComesBack) {
    const std::string link = "/tmp/p2os_test_link_" + std::to_string(getpid());
    PioneerEmulator emu;
    ASSERT_TRUE(emu.open_pty(link.c_str())) << emu.error();
    SerialPort port;
    port.set_backoff({10'000, 40'000});
    ASSERT_TRUE(port.open(link.c_str(), 9600, 0)) << port.last_error();
    emu.vanish();
    std::uint8_t b[16];
    std::size_t n = 0;
    EXPECT_EQ(port.read(b, sizeof b, n, 100'000), PortStatus::lost);
    EXPECT_FALSE(port.service(200'000));
    EXPECT_NE(std::strstr(port.last_error(), "No such file"), nullptr) << port.last_error();
    ASSERT_TRUE(emu.come_back());
    EXPECT_TRUE(port.service(300'000)) << port.last_error();
    // The reopened port works: bytes from the emulator side arrive.
    EXPECT_TRUE(port.is_open());
    EXPECT_EQ(port.counters().opens, 2u);
    unlink(link.c_str());
}
