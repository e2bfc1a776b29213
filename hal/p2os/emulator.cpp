// Pioneer 2-DX robot-side emulator: pty and TCP plumbing, sessions, faults, the step loop (see
// emulator.hpp and docs/p2os.md). Commands: emu_commands.cpp; motion and SIPs: emu_motion.cpp.
#include "hal/p2os/emulator.hpp"
#include "hal/p2os/serial_port.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "hal/p2os/codec.hpp"
#include "hal/sim/world.hpp"

namespace hal::p2os {

namespace {
void set_nonblock(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }
}  // namespace

PioneerEmulator::PioneerEmulator(const EmulatorConfig& cfg)
    : cfg_(cfg),
      max_trans_(cfg.max_trans_mm_s),
      max_rot_(cfg.max_rot_deg_s),
      accel_(cfg.accel_mm_s2),
      decel_(cfg.decel_mm_s2),
      rot_accel_(cfg.rot_accel_deg_s2),
      rot_decel_(cfg.rot_decel_deg_s2),
      rng_(0) {
    sonar_.set_present(cfg.rear_sonar ? 3 : 1);
}

PioneerEmulator::~PioneerEmulator() {
    vanish();
    if (client_fd_ >= 0) ::close(client_fd_);
    if (listen_fd_ >= 0) ::close(listen_fd_);
}

bool PioneerEmulator::open_pty(const char* link_path) {
    if (link_path) std::snprintf(link_path_, sizeof link_path_, "%s", link_path);
    return come_back();
}

bool PioneerEmulator::come_back() {
    if (master_ >= 0) return true;
    termios tio{};
    cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    cfsetispeed(&tio, B9600);
    cfsetospeed(&tio, B9600);
    if (openpty(&master_, &slave_, slave_path_, &tio, nullptr) != 0) {
        std::snprintf(err_, sizeof err_, "openpty: %s", std::strerror(errno));
        master_ = slave_ = -1;
        return false;
    }
    set_nonblock(master_);
    // The emulator keeps the slave open so the pty never hangs up between host sessions.
    rx_.reset();
    set_link();
    return true;
}

void PioneerEmulator::set_link() {
    if (!link_path_[0]) return;
    ::unlink(link_path_);
    if (master_ >= 0 && ::symlink(slave_path_, link_path_) != 0)
        std::snprintf(err_, sizeof err_, "symlink %s: %s", link_path_, std::strerror(errno));
}

void PioneerEmulator::vanish() {
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
    set_link();
}

bool PioneerEmulator::listen_tcp(int port) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) {
        std::snprintf(err_, sizeof err_, "socket: %s", std::strerror(errno));
        return false;
    }
    const int one = 1;
    setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listen_fd_, 4) != 0) {
        std::snprintf(err_, sizeof err_, "127.0.0.1:%d: %s", port, std::strerror(errno));
        ::close(listen_fd_);
        listen_fd_ = -1;
        return false;
    }
    return true;
}

std::uint32_t PioneerEmulator::rnd() {
    if (rng_ == 0) rng_ = faults_.seed ? faults_.seed : 1;  // seeded on first use
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
}

double PioneerEmulator::rnd01() { return (rnd() >> 8) * (1.0 / 16777216.0); }

bool PioneerEmulator::baud_mismatch() const {
    if (line_baud() == 0 || slave_ < 0) return false;
    termios tio{};
    if (tcgetattr(slave_, &tio) != 0) return false;  // host and emulator share the termios
    return cfgetospeed(&tio) != termios_speed(line_baud());
}

bool PioneerEmulator::write_out(const std::uint8_t* bytes, std::size_t n) {
    std::uint8_t buf[2 * kMaxPacket];
    std::size_t m = 0;
    const bool garble = out_ == EmuChannel::pty && baud_mismatch();
    bool intact = !garble;
    for (std::size_t i = 0; i < n && m < sizeof buf; ++i) {
        std::uint8_t b = bytes[i];
        if (faults_.drop_fraction > 0 && rnd01() < faults_.drop_fraction) {
            ++counters_.bytes_dropped;
            intact = false;
            continue;
        }
        if (faults_.corrupt_fraction > 0 && rnd01() < faults_.corrupt_fraction) {
            b ^= static_cast<std::uint8_t>(1u << (rnd() % 8));
            ++counters_.bytes_corrupted;
            intact = false;
        }
        if (garble) b = static_cast<std::uint8_t>(b * 37 + 11);  // framing at the wrong speed
        buf[m++] = b;
    }
    counters_.bytes_out += m;
    // A full pty buffer (nobody reading) drops the bytes, as a serial line would.
    if (out_ == EmuChannel::tcp) {
        if (client_fd_ >= 0) (void)!::send(client_fd_, buf, m, MSG_NOSIGNAL);
    } else if (master_ >= 0) {
        (void)!::write(master_, buf, m);
    }
    if (sink_) sink_(sink_ctx_, buf, m);
    return intact;
}

bool PioneerEmulator::send_packet(const std::uint8_t* body, std::size_t n) {
    if (faults_.mute) return false;
    std::uint8_t pkt[kMaxPacket];
    const std::size_t len = frame(pkt, sizeof pkt, body, n);
    if (log_packets_) log_packet("->", body, n, now_us_);
    return len && write_out(pkt, len);
}

void PioneerEmulator::read_fd(int fd, Receiver& rx, Micros now_us, EmuChannel ch) {
    std::uint8_t buf[512];
    for (int k = 0; k < 8; ++k) {
        const ssize_t r = ::read(fd, buf, sizeof buf);
        if (r == 0 && ch == EmuChannel::tcp) {
            drop_client(now_us);
            return;
        }
        if (r <= 0) return;  // EAGAIN, or EIO while no host has the slave open
        feed_from(buf, static_cast<std::size_t>(r), rx, now_us, ch);
    }
}

void PioneerEmulator::feed(const std::uint8_t* bytes, std::size_t n, Micros now_us) {
    now_us_ = now_us;
    feed_from(bytes, n, rx_, now_us, EmuChannel::pty);
}

void PioneerEmulator::feed_from(const std::uint8_t* bytes, std::size_t n, Receiver& rx,
                                Micros now_us, EmuChannel ch) {
    std::uint8_t buf[512];
    const bool garble = ch == EmuChannel::pty && baud_mismatch();
    while (n > 0) {
        const std::size_t chunk = n < sizeof buf ? n : sizeof buf;
        std::size_t m = 0;
        for (std::size_t i = 0; i < chunk; ++i) {
            std::uint8_t b = bytes[i];
            if (faults_.faults_on_input) {
                if (faults_.drop_fraction > 0 && rnd01() < faults_.drop_fraction) continue;
                if (faults_.corrupt_fraction > 0 && rnd01() < faults_.corrupt_fraction)
                    b ^= static_cast<std::uint8_t>(1u << (rnd() % 8));
            }
            if (garble) b = static_cast<std::uint8_t>(b * 37 + 11);
            buf[m++] = b;
        }
        rx.feed(buf, m, [&](const PacketView& p) { handle(p, now_us, ch); });
        bytes += chunk;
        n -= chunk;
    }
}

void PioneerEmulator::accept_clients(Micros now_us) {
    for (int k = 0; k < 4; ++k) {
        const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (c < 0) return;
        ++counters_.tcp_clients;
        const char* why = nullptr;
        if (client_fd_ >= 0) why = "a client is already connected";
        else if (channel_ == EmuChannel::pty && link_ != EmuLink::waiting)
            why = "the robot is in use on the serial port";
        if (why) {
            ++counters_.tcp_refused;
            if (log_) std::fprintf(log_, "pioneer_emu: %.3f s: tcp client refused: %s\n", (now_us - log_t0_us_) * 1e-6, why);
            ::close(c);
            continue;
        }
        client_fd_ = c;
        rx_tcp_.reset();
        // MobileSim: every client gets a fresh robot (odometry at zero, motors off).
        start_session(EmuChannel::tcp, now_us);
        if (log_) std::fprintf(log_, "pioneer_emu: %.3f s: tcp client connected: new session\n", (now_us - log_t0_us_) * 1e-6);
    }
}

void PioneerEmulator::drop_client(Micros now_us) {
    ::close(client_fd_);
    client_fd_ = -1;
    rx_tcp_.reset();
    if (channel_ == EmuChannel::tcp) end_session("tcp client disconnected", now_us);
}

std::size_t PioneerEmulator::history(std::uint8_t* out, std::size_t cap) const {
    const std::size_t have = history_len_ < kHistory ? history_len_ : kHistory;
    const std::size_t n = have < cap ? have : cap;
    for (std::size_t i = 0; i < n; ++i) out[i] = history_[(history_len_ - n + i) % kHistory];
    return n;
}


void PioneerEmulator::attach_world(hal::sim::World* world) { world_ = world; }

void PioneerEmulator::step(Micros now_us) {
    now_us_ = now_us;
    if (listen_fd_ >= 0) accept_clients(now_us);
    if (master_ >= 0) read_fd(master_, rx_, now_us, EmuChannel::pty);
    if (client_fd_ >= 0) read_fd(client_fd_, rx_tcp_, now_us, EmuChannel::tcp);
    if (link_ == EmuLink::connected && !watchdog_tripped_ &&
        now_us - last_cmd_us_ > cfg_.watchdog_us) {
        watchdog_tripped_ = true;
        ++counters_.watchdog_trips;
    }
    move(now_us);
    if (link_ == EmuLink::connected) fire_sonar(now_us);
    if (link_ == EmuLink::connected && now_us >= next_sip_us_) {
        out_ = channel_;
        send_sip(now_us);
        if (encoder_stream_) send_encoder();
        if (io_requests_ > 0) {
            send_io();
            if (io_requests_ == 1) io_requests_ = 0;
        }
        next_sip_us_ += cfg_.sip_period_us;
        if (next_sip_us_ <= now_us) next_sip_us_ = now_us + cfg_.sip_period_us;
    }
    if (faults_.garbage_period_us > 0 && now_us >= next_garbage_us_) {
        if (next_garbage_us_ != 0 && !faults_.mute) {
            std::uint8_t g[256];
            const std::size_t n = faults_.garbage_bytes < sizeof g ? faults_.garbage_bytes : sizeof g;
            for (std::size_t i = 0; i < n; ++i) g[i] = static_cast<std::uint8_t>(rnd());
            counters_.garbage_bytes += n;
            out_ = channel_ == EmuChannel::tcp ? EmuChannel::tcp : EmuChannel::pty;
            write_out(g, n);
        }
        next_garbage_us_ = now_us + faults_.garbage_period_us;
    }
}

}  // namespace hal::p2os
