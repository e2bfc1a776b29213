// Pioneer 2-DX robot-side emulator (see emulator.hpp and docs/p2os.md).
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
#include <initializer_list>

#include "hal/p2os/codec.hpp"
#include "hal/sim/world.hpp"

namespace hal::p2os {

namespace {
constexpr double kHalfTrackMm = 1.0 / 0.0056;  // effective track 357 mm (DiffConvFactor)

void set_nonblock(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

double approach(double v, double target, double up, double down, double dt) {
    // Speeding up (same sign, larger magnitude) uses accel, everything else decel.
    const bool speeding_up = (target >= 0 && v >= 0 && target > v) || (target <= 0 && v <= 0 && target < v);
    const double rate = speeding_up ? up : down;
    const double step = rate * dt;
    if (target > v) return v + step < target ? v + step : target;
    return v - step > target ? v - step : target;
}
}  // namespace

PioneerEmulator::PioneerEmulator(const EmulatorConfig& cfg)
    : cfg_(cfg), max_trans_(cfg.max_trans_mm_s), max_rot_(cfg.max_rot_deg_s), rng_(0) {}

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
        ::listen(listen_fd_, 1) != 0) {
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
    if (faults_.expect_baud == 0 || slave_ < 0) return false;
    termios tio{};
    if (tcgetattr(slave_, &tio) != 0) return false;  // host and emulator share the termios
    return cfgetospeed(&tio) != termios_speed(faults_.expect_baud);
}

bool PioneerEmulator::write_out(const std::uint8_t* bytes, std::size_t n) {
    std::uint8_t buf[2 * kMaxPacket];
    std::size_t m = 0;
    const bool garble = baud_mismatch();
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
    if (master_ >= 0) (void)!::write(master_, buf, m);
    if (client_fd_ >= 0) (void)!::send(client_fd_, buf, m, MSG_NOSIGNAL);
    return intact;
}

bool PioneerEmulator::send_packet(const std::uint8_t* body, std::size_t n) {
    if (faults_.mute) return false;
    std::uint8_t pkt[kMaxPacket];
    const std::size_t len = frame(pkt, sizeof pkt, body, n);
    return len && write_out(pkt, len);
}

void PioneerEmulator::read_fd(int fd, Receiver& rx, Micros now_us, bool is_tcp) {
    std::uint8_t buf[512];
    for (int k = 0; k < 8; ++k) {
        const ssize_t r = ::read(fd, buf, sizeof buf);
        if (r == 0 && is_tcp) {
            ::close(client_fd_);
            client_fd_ = -1;
            rx_tcp_.reset();
            return;
        }
        if (r <= 0) return;  // EAGAIN, or EIO while no host has the slave open
        std::size_t m = 0;
        const bool garble = !is_tcp && baud_mismatch();
        for (ssize_t i = 0; i < r; ++i) {
            std::uint8_t b = buf[i];
            if (faults_.faults_on_input) {
                if (faults_.drop_fraction > 0 && rnd01() < faults_.drop_fraction) continue;
                if (faults_.corrupt_fraction > 0 && rnd01() < faults_.corrupt_fraction)
                    b ^= static_cast<std::uint8_t>(1u << (rnd() % 8));
            }
            if (garble) b = static_cast<std::uint8_t>(b * 37 + 11);
            buf[m++] = b;
        }
        rx.feed(buf, m, [&](const PacketView& p) { handle(p, now_us); });
    }
}

std::size_t PioneerEmulator::history(std::uint8_t* out, std::size_t cap) const {
    const std::size_t have = history_len_ < kHistory ? history_len_ : kHistory;
    const std::size_t n = have < cap ? have : cap;
    for (std::size_t i = 0; i < n; ++i) out[i] = history_[(history_len_ - n + i) % kHistory];
    return n;
}

void PioneerEmulator::handle(const PacketView& p, Micros now_us) {
    if (faults_.deaf) return;
    ++counters_.packets_in;
    const std::uint8_t cmd = p.data[0];
    ++counters_.cmd_count[cmd];
    history_[history_len_++ % kHistory] = cmd;
    if (link_ != EmuLink::connected) {
        // Waiting for the sync sequence: anything out of order is ignored; SYNC0 restarts it.
        const std::uint8_t echo = cmd;
        if (cmd == kSync0) {
            link_ = EmuLink::synced1;
            send_packet(&echo, 1);
        } else if (cmd == kSync1 && link_ == EmuLink::synced1) {
            link_ = EmuLink::synced2;
            send_packet(&echo, 1);
        } else if (cmd == kSync2 && link_ == EmuLink::synced2) {
            std::uint8_t body[100];
            std::size_t n = 0;
            body[n++] = kSync2;
            for (const char* s : {static_cast<const char*>(cfg_.name), "Pioneer", "p2dx"}) {
                const std::size_t l = std::strlen(s);
                std::memcpy(body + n, s, l + 1);
                n += l + 1;
            }
            link_ = EmuLink::identified;
            send_packet(body, n);
        } else if (cmd == kOpen && link_ == EmuLink::identified) {
            link_ = EmuLink::connected;
            motors_enabled_ = false;
            sonar_on_ = true;
            set_trans_ = set_rot_ = 0;
            watchdog_tripped_ = false;
            last_cmd_us_ = now_us;
            next_sip_us_ = now_us + cfg_.sip_period_us;
        } else {
            ++counters_.ignored_in_wait;
        }
        return;
    }
    last_cmd_us_ = now_us;
    if (watchdog_tripped_) watchdog_tripped_ = false;  // resumes the old setpoints, as P2OS does
    std::int32_t v = 0;
    const bool has_int = decode_int_arg(p.data + 1, p.n - 1, v) == ArgStatus::ok;
    auto need_int = [&]() {
        if (!has_int) ++counters_.bad_args;
        return has_int;
    };
    switch (cmd) {
        case kPulse:
        case kOpen:
            break;
        case kClose:
            link_ = EmuLink::waiting;
            motors_enabled_ = false;
            sonar_on_ = false;
            set_trans_ = set_rot_ = 0;
            break;
        case kEnable:
            if (need_int()) motors_enabled_ = v != 0;
            break;
        case kSetO:
            pose_.x_mm = pose_.y_mm = pose_.theta_rad = 0;
            if (world_) {
                const hal::sim::Pose2& o = world_->sample_at(now_us).odom;
                origin_x_cm_ = o.x_cm;
                origin_y_cm_ = o.y_cm;
                origin_th_ = o.theta_rad;
            }
            break;
        case kSetV:
            if (need_int()) max_trans_ = std::fmin(v, cfg_.max_trans_mm_s);
            break;
        case kSetRV:
            if (need_int()) max_rot_ = std::fmin(v, cfg_.max_rot_deg_s);
            break;
        case kVel:
            if (need_int()) set_trans_ = v;
            break;
        case kRVel:
            if (need_int()) set_rot_ = v;
            break;
        case kVel2:
            if (need_int()) {
                std::int32_t l = 0, r = 0;
                decode_vel2(v, l, r);
                const double lv = l * cfg_.params.vel2_divisor, rv = r * cfg_.params.vel2_divisor;
                set_trans_ = (lv + rv) / 2;
                set_rot_ = (rv - lv) / (2 * kHalfTrackMm) * 180.0 / M_PI;
            }
            break;
        case kSonar:
            if (need_int()) sonar_on_ = v != 0;
            break;
        case kStop:
        case kEStop:
            set_trans_ = set_rot_ = 0;
            pose_.trans_mm_s = pose_.rot_deg_s = 0;
            break;
        default:
            ++counters_.unsupported;
            return;
    }
    if ((cmd == kVel || cmd == kRVel || cmd == kVel2 || cmd == kStop || cmd == kEStop) &&
        set_trans_ == 0 && set_rot_ == 0)
        last_zero_us_ = now_us;
}

void PioneerEmulator::move(Micros now_us) {
    if (last_step_us_ < 0) last_step_us_ = now_us;
    const double dt = (now_us - last_step_us_) * 1e-6;
    last_step_us_ = now_us;
    if (dt <= 0) return;
    const bool drive = link_ == EmuLink::connected && motors_enabled_ && !watchdog_tripped_;
    const double vt = drive ? std::fmax(-max_trans_, std::fmin(max_trans_, set_trans_)) : 0;
    const double wt = drive ? std::fmax(-max_rot_, std::fmin(max_rot_, set_rot_)) : 0;
    if (world_) {
        // Re-command at least every 100 ms so the world's own watchdog never decides.
        if (vt != world_v_ || wt != world_w_ || now_us - world_cmd_us_ >= 100'000) {
            world_->command(vt / 10.0, wt * M_PI / 180.0, now_us);
            world_v_ = vt;
            world_w_ = wt;
            world_cmd_us_ = now_us;
        }
        world_->advance_to(now_us);
        const hal::sim::WorldSample& s = world_->sample_at(now_us);
        const double dx = s.odom.x_cm - origin_x_cm_, dy = s.odom.y_cm - origin_y_cm_;
        const double c = std::cos(origin_th_), sn = std::sin(origin_th_);
        pose_.x_mm = 10.0 * (c * dx + sn * dy);
        pose_.y_mm = 10.0 * (-sn * dx + c * dy);
        pose_.theta_rad = std::remainder(s.odom.theta_rad - origin_th_, 2 * M_PI);
        wheel_l_mm_s_ = 10.0 * s.left_cm_s;
        wheel_r_mm_s_ = 10.0 * s.right_cm_s;
        pose_.trans_mm_s = (wheel_l_mm_s_ + wheel_r_mm_s_) / 2;
        pose_.rot_deg_s = (wheel_r_mm_s_ - wheel_l_mm_s_) / (10.0 * world_->config().robot.track_cm) *
                          180.0 / M_PI;
        stall_l_ = s.left_stall;
        stall_r_ = s.right_stall;
        return;
    }
    pose_.trans_mm_s = approach(pose_.trans_mm_s, vt, cfg_.accel_mm_s2, cfg_.decel_mm_s2, dt);
    pose_.rot_deg_s =
        approach(pose_.rot_deg_s, wt, cfg_.rot_accel_deg_s2, cfg_.rot_accel_deg_s2, dt);
    const double w = pose_.rot_deg_s * M_PI / 180.0;
    const double mid = pose_.theta_rad + 0.5 * w * dt;  // midpoint heading for the arc
    pose_.x_mm += pose_.trans_mm_s * std::cos(mid) * dt;
    pose_.y_mm += pose_.trans_mm_s * std::sin(mid) * dt;
    pose_.theta_rad = std::remainder(pose_.theta_rad + w * dt, 2 * M_PI);
    wheel_l_mm_s_ = pose_.trans_mm_s - w * kHalfTrackMm;
    wheel_r_mm_s_ = pose_.trans_mm_s + w * kHalfTrackMm;
}

void PioneerEmulator::send_sip() {
    Sip s;
    const bool moving = std::fabs(pose_.trans_mm_s) > 0 || std::fabs(pose_.rot_deg_s) > 0;
    s.type = moving ? kSipMoving : kSipStopped;
    const double dc = cfg_.params.dist_conv;
    s.xpos = static_cast<std::uint16_t>(std::lround(pose_.x_mm / dc) & 0x7FFF);
    s.ypos = static_cast<std::uint16_t>(std::lround(pose_.y_mm / dc) & 0x7FFF);
    long th = std::lround(pose_.theta_rad / cfg_.params.angle_conv);
    s.theta = static_cast<std::int16_t>(th);
    s.left_vel = static_cast<std::int16_t>(std::lround(wheel_l_mm_s_));
    s.right_vel = static_cast<std::int16_t>(std::lround(wheel_r_mm_s_));
    s.stall_bumpers = static_cast<std::uint16_t>((stall_l_ ? 0x0001 : 0) | (stall_r_ ? 0x0100 : 0));
    s.battery_dv = cfg_.battery_dv;
    s.flags = static_cast<std::uint16_t>((motors_enabled_ ? 1 : 0) | (sonar_on_ ? 0x1E : 0));
    s.compass = 0;
    s.sonar_count = 0;
    if (sonar_on_) {
        const int k = cfg_.sonar_count < static_cast<int>(kMaxSonars) ? cfg_.sonar_count
                                                                     : static_cast<int>(kMaxSonars);
        s.sonar_count = static_cast<std::uint8_t>(k);
        for (int i = 0; i < k; ++i) {
            s.sonar_number[i] = static_cast<std::uint8_t>(i);
            s.sonar_range[i] = static_cast<std::uint16_t>(5000 / cfg_.params.range_conv);
        }
    }
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_sip_body(s, body, sizeof body);
    if (n && !faults_.mute) {
        if (send_packet(body, n)) ++counters_.sips_intact;
        ++counters_.sips_sent;
    }
}

void PioneerEmulator::step(Micros now_us) {
    if (listen_fd_ >= 0 && client_fd_ < 0) {
        const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (c >= 0) {
            client_fd_ = c;
            rx_tcp_.reset();
            ++counters_.tcp_clients;
        }
    }
    if (master_ >= 0) read_fd(master_, rx_, now_us, false);
    if (client_fd_ >= 0) read_fd(client_fd_, rx_tcp_, now_us, true);
    if (link_ == EmuLink::connected && !watchdog_tripped_ &&
        now_us - last_cmd_us_ > cfg_.watchdog_us) {
        watchdog_tripped_ = true;
        ++counters_.watchdog_trips;
    }
    move(now_us);
    if (link_ == EmuLink::connected && now_us >= next_sip_us_) {
        send_sip();
        next_sip_us_ += cfg_.sip_period_us;
        if (next_sip_us_ <= now_us) next_sip_us_ = now_us + cfg_.sip_period_us;
    }
    if (faults_.garbage_period_us > 0 && now_us >= next_garbage_us_) {
        if (next_garbage_us_ != 0 && !faults_.mute) {
            std::uint8_t g[256];
            const std::size_t n = faults_.garbage_bytes < sizeof g ? faults_.garbage_bytes : sizeof g;
            for (std::size_t i = 0; i < n; ++i) g[i] = static_cast<std::uint8_t>(rnd());
            counters_.garbage_bytes += n;
            write_out(g, n);
        }
        next_garbage_us_ = now_us + faults_.garbage_period_us;
    }
}

}  // namespace hal::p2os
