// The emulator's command table: sync, session start and end, and every P2OS command a Pioneer
// 2-DX answers, with the CONFIG (0x20), ENCODER (0x90) and IOREQUEST (0xF0) replies and the
// HOSTBAUD speed switch (see emulator.hpp and docs/p2os.md).
#include <termios.h>

#include <cmath>
#include <cstring>
#include <initializer_list>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/config_packet.hpp"
#include "hal/p2os/emulator.hpp"
#include "hal/p2os/serial_port.hpp"
#include "hal/sim/world.hpp"

namespace hal::p2os {

namespace {
constexpr double kHalfTrackMm = 1.0 / 0.0056;  // effective track 357 mm (DiffConvFactor)
constexpr double kDegToRad = M_PI / 180.0;

bool is_motion(std::uint8_t cmd) {
    return cmd == kVel || cmd == kRVel || cmd == kVel2 || cmd == kStop || cmd == kEStop ||
           cmd == kRotate;
}
}  // namespace

void PioneerEmulator::handle(const PacketView& p, Micros now_us, EmuChannel from) {
    if (faults_.deaf) return;
    now_us_ = now_us;
    ++counters_.packets_in;
    const std::uint8_t cmd = p.data[0];
    ++counters_.cmd_count[cmd];
    history_[history_len_++ % kHistory] = cmd;
    if (log_packets_) log_packet("<-", p.data, p.n, now_us);
    if (from == EmuChannel::pty && channel_ == EmuChannel::tcp && client_fd_ >= 0) {
        ++counters_.ignored_in_wait;  // the robot belongs to its TCP client
        return;
    }
    out_ = from;
    if (link_ != EmuLink::connected) {
        if (!handle_sync(cmd, now_us, from)) ++counters_.ignored_in_wait;
        return;
    }
    last_cmd_us_ = now_us;
    if (watchdog_tripped_) watchdog_tripped_ = false;  // resumes the old setpoints, as P2OS does
    std::int32_t v = 0;
    const ArgStatus as = decode_int_arg(p.data + 1, p.n - 1, v);
    const bool has_int = as == ArgStatus::ok;
    if (!handle_motion(p, v, has_int, now_us) && !handle_other(p, v, has_int, now_us)) return;
    if (is_motion(cmd) && set_trans_ == 0 && set_rot_ == 0) last_zero_us_ = now_us;
}

bool PioneerEmulator::handle_sync(std::uint8_t cmd, Micros now_us, EmuChannel from) {
    // Waiting for the sync sequence: anything out of order is ignored; SYNC0 restarts it.
    const std::uint8_t echo = cmd;
    if (cmd == kSync0) {
        link_ = EmuLink::synced1;
        channel_ = from;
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
        // OPEN starts the servers: SIPs, and the sonar fitted fires in its default sequence.
        link_ = EmuLink::connected;
        ++counters_.sessions;
        motors_enabled_ = false;
        set_trans_ = set_rot_ = 0;
        trans_pos_mode_ = rot_pos_mode_ = false;
        head_goal_ = pose_.theta_rad;
        watchdog_tripped_ = false;
        last_cmd_us_ = now_us;
        sonar_.set_enabled(3);
        sonar_.reset(now_us);
        next_sip_us_ = now_us + cfg_.sip_period_us;
    } else {
        return false;
    }
    return true;
}

bool PioneerEmulator::handle_motion(const PacketView& p, std::int32_t v, bool has_int, Micros now_us) {
    const std::uint8_t cmd = p.data[0];
    auto need = [&]() {
        if (!has_int) {
            ++counters_.bad_args;
            log_bad("malformed", p, now_us);
        }
        return has_int;
    };
    const double th = pose_.theta_rad;
    if (cmd == kSetA || cmd == kSetRA || cmd == kSetV || cmd == kSetRV) {
        if (need()) handle_limits(cmd, v);
        return true;
    }
    switch (cmd) {
        case kEnable:
            if (need()) motors_enabled_ = v != 0;
            return true;
        case kSetO:
            reset_odometry(now_us);
            return true;
        case kMove:  // translate v mm at SETV speed, then hold
            if (need()) {
                trans_pos_mode_ = true;
                move_goal_mm_ = path_mm_ + v;
            }
            return true;
        case kVel:
            if (need()) {
                set_trans_ = v;
                trans_pos_mode_ = false;
            }
            return true;
        case kRotate:  // rotational velocity, a duplicate of RVEL
        case kRVel:
            if (need()) {
                set_rot_ = v;
                rot_pos_mode_ = false;
            }
            return true;
        case kHead:   // absolute heading, degrees
        case kDHead:  // relative to the current heading
        case kDcHead:  // relative to the last heading setpoint
            if (need()) {
                const double base = cmd == kHead ? 0 : (cmd == kDHead || !rot_pos_mode_) ? th : head_goal_;
                head_goal_ = std::remainder(base + v * kDegToRad, 2 * M_PI);
                rot_pos_mode_ = true;
            }
            return true;
        case kVel2:
            if (need()) {
                std::int32_t l = 0, r = 0;
                decode_vel2(v, l, r);
                const double lv = l * cfg_.params.vel2_divisor, rv = r * cfg_.params.vel2_divisor;
                set_trans_ = (lv + rv) / 2;
                set_rot_ = (rv - lv) / (2 * kHalfTrackMm) / kDegToRad;
                trans_pos_mode_ = rot_pos_mode_ = false;
            }
            return true;
        case kStop:  // zero under the deceleration limits, motors stay enabled
        case kEStop:  // zero at once, overriding the deceleration
            set_trans_ = set_rot_ = 0;
            trans_pos_mode_ = rot_pos_mode_ = false;
            if (cmd == kEStop) {
                cmd_v_ = cmd_w_ = 0;
                if (!world_) pose_.trans_mm_s = pose_.rot_deg_s = 0;
            }
            return true;
        default:
            return false;
    }
}

bool PioneerEmulator::handle_limits(std::uint8_t cmd, std::int32_t v) {
    // Called with a valid int argument: SETA / SETRA +accel -decel, SETV / SETRV the speed
    // limits, each capped at the top value.
    switch (cmd) {
        case kSetA:
        case kSetRA: {
            if (v == 0) return true;
            const bool rot = cmd == kSetRA;
            const double top = rot ? std::fmax(cfg_.rot_accel_deg_s2, cfg_.rot_decel_deg_s2)
                                   : std::fmax(cfg_.accel_mm_s2, cfg_.decel_mm_s2);
            const double a = std::fmin(std::abs(v), top);
            (v > 0 ? (rot ? rot_accel_ : accel_) : (rot ? rot_decel_ : decel_)) = a;
            return true;
        }
        case kSetV:
            max_trans_ = std::fmin(std::abs(v), cfg_.max_trans_mm_s);
            return true;
        case kSetRV:
            max_rot_ = std::fmin(std::abs(v), cfg_.max_rot_deg_s);
            return true;
        default:
            return false;
    }
}

bool PioneerEmulator::handle_other(const PacketView& p, std::int32_t v, bool has_int, Micros now_us) {
    const std::uint8_t cmd = p.data[0];
    const bool has_str = p.n >= 3 && p.data[1] == kArgStr && p.n >= 3u + p.data[2];
    auto need = [&](bool have) {
        if (!have) {
            ++counters_.bad_args;
            log_bad("malformed", p, now_us);
        }
        return have;
    };
    switch (cmd) {
        case kPulse:
        case kOpen:
        case kSay:          // the piezo: accepted
        case kGripper:      // no gripper fitted (CONFIG HasGripper 0): accepted
        case kBatteryInfo:  // accepted
            return true;
        case kClose:
            end_session("CLOSE", now_us);
            return true;
        case kPolling:
            if (need(has_str)) sonar_.set_polling(p.data + 3, p.data[2]);
            return true;
        case kConfig:
            if (!cfg_.answers_config) {  // not in this firmware: as any unknown command
                ++counters_.unsupported;
                log_bad("unsupported", p, now_us);
                return false;
            }
            send_config();
            return true;
        case kEncoder:  // > 0 a continuous stream of 0x90 packets after each SIP, 0 stop
            encoder_stream_ = !has_int || v > 0;
            return true;
        case kSonar: {  // bit 0 on / off; bits 1-3 the array (0 = all), 1 front, 2 rear
            if (!need(has_int)) return true;
            const int array = (v >> 1) & 7;
            const std::uint8_t mask = array == 0 ? 3 : array <= 2 ? static_cast<std::uint8_t>(1u << (array - 1)) : 0;
            const std::uint8_t now = sonar_.enabled();
            sonar_.set_enabled((v & 1) ? (now | mask) : (now & ~mask));
            return true;
        }
        case kDigOut:  // high byte selects the outputs, low byte sets them
            if (need(has_int)) {
                const std::uint8_t mask = static_cast<std::uint8_t>(v >> 8), val = static_cast<std::uint8_t>(v);
                digout_ = static_cast<std::uint8_t>((digout_ & ~mask) | (val & mask));
            }
            return true;
        case kIoRequest:  // 1 one packet, > 1 a stream, 0 stop
            if (need(has_int)) io_requests_ = v <= 0 ? 0 : v == 1 ? 1 : 2;
            return true;
        case kBumpStall:  // 0 off, 1 front, 2 rear, 3 both
            if (need(has_int) && v >= 0 && v <= 3) bumpstall_ = v;
            return true;
        case kHostBaud:
            if (!need(has_int)) return true;
            // On TCP (MobileSim) and on firmware without it, accepted and ignored.
            if (out_ == EmuChannel::pty && cfg_.hostbaud_supported && hostbaud_speed(v) != 0) {
                if (!faults_.hostbaud_fails) switch_baud(v);
            }
            return true;
        default:
            ++counters_.unsupported;
            log_bad("unsupported", p, now_us);
            return false;
    }
}

void PioneerEmulator::switch_baud(int code) {
    // After the command is taken (its reply, if any, already on the line) the robot's UART
    // changes speed; on a pty the termios is shared, so the emulator sets it as the robot would.
    const int baud = hostbaud_speed(code);
    hostbaud_ = baud;
    ++counters_.hostbaud_switches;
    if (slave_ < 0) return;
    termios tio{};
    if (tcgetattr(slave_, &tio) != 0) return;
    cfsetispeed(&tio, termios_speed(baud));
    cfsetospeed(&tio, termios_speed(baud));
    tcsetattr(slave_, TCSANOW, &tio);
}

void PioneerEmulator::reset_odometry(Micros now_us) {
    pose_.x_mm = pose_.y_mm = pose_.theta_rad = 0;
    path_mm_ = move_goal_mm_ = 0;
    head_goal_ = 0;
    if (world_) {
        const hal::sim::Pose2& o = world_->sample_at(now_us).odom;
        origin_x_cm_ = o.x_cm;
        origin_y_cm_ = o.y_cm;
        origin_th_ = o.theta_rad;
    }
}

void PioneerEmulator::start_session(EmuChannel ch, Micros now_us) {
    end_session(nullptr, now_us);
    channel_ = ch;
    max_trans_ = cfg_.max_trans_mm_s;
    max_rot_ = cfg_.max_rot_deg_s;
    accel_ = cfg_.accel_mm_s2;
    decel_ = cfg_.decel_mm_s2;
    rot_accel_ = cfg_.rot_accel_deg_s2;
    rot_decel_ = cfg_.rot_decel_deg_s2;
    digout_ = 0;
    bumpstall_ = 0;
    cmd_v_ = cmd_w_ = 0;  // a fresh robot stands still (the simulated field's coasts to rest)
    if (!world_) pose_.trans_mm_s = pose_.rot_deg_s = 0;
    reset_odometry(now_us);
}

void PioneerEmulator::end_session(const char* why, Micros now_us) {
    const bool was = link_ != EmuLink::waiting;
    link_ = EmuLink::waiting;
    channel_ = EmuChannel::none;
    motors_enabled_ = false;
    sonar_.set_enabled(0);
    set_trans_ = set_rot_ = 0;
    trans_pos_mode_ = rot_pos_mode_ = false;
    encoder_stream_ = false;
    io_requests_ = 0;
    // The host port goes back to its power-up speed for the next client (the host's side of the
    // line is the host's business: it must notice and follow).
    hostbaud_ = 0;
    if (why && log_ && was) std::fprintf(log_, "pioneer_emu: %.3f s: session ended: %s\n", (now_us - log_t0_us_) * 1e-6, why);
}

void PioneerEmulator::power_cycle(Micros now_us) {
    if (log_) std::fprintf(log_, "pioneer_emu: %.3f s: power cycle\n", (now_us - log_t0_us_) * 1e-6);
    start_session(EmuChannel::none, now_us);
}

void PioneerEmulator::config_packet(RobotConfigPacket& c) const {
    c = RobotConfigPacket{};
    c.rot_vel_top = static_cast<std::uint16_t>(std::lround(cfg_.max_rot_deg_s));
    c.trans_vel_top = static_cast<std::uint16_t>(std::lround(cfg_.max_trans_mm_s));
    c.rot_acc_top = static_cast<std::uint16_t>(std::lround(std::fmax(cfg_.rot_accel_deg_s2, cfg_.rot_decel_deg_s2)));
    c.trans_acc_top = static_cast<std::uint16_t>(std::lround(std::fmax(cfg_.accel_mm_s2, cfg_.decel_mm_s2)));
    std::snprintf(c.name, sizeof c.name, "%s", cfg_.name);
    c.sip_cycle_ms = static_cast<std::uint8_t>(cfg_.sip_period_us / 1000);
    c.host_baud = static_cast<std::uint8_t>(hostbaud_ ? hostbaud_code(hostbaud_) : 0);
    c.rear_sonar = cfg_.rear_sonar ? 1 : 0;
    c.watchdog_ms = static_cast<std::uint16_t>(cfg_.watchdog_us / 1000);
    c.rot_vel_max = static_cast<std::uint16_t>(std::lround(max_rot_));
    c.trans_vel_max = static_cast<std::uint16_t>(std::lround(max_trans_));
    c.rot_acc = static_cast<std::uint16_t>(std::lround(rot_accel_));
    c.rot_decel = static_cast<std::uint16_t>(std::lround(rot_decel_));
    c.trans_acc = static_cast<std::uint16_t>(std::lround(accel_));
    c.trans_decel = static_cast<std::uint16_t>(std::lround(decel_));
    c.sonar_cycle_ms = static_cast<std::uint8_t>(kSonarCycleUs / 1000);
    c.reset_baud = cfg_.hostbaud_supported ? 2 : 0;
}

void PioneerEmulator::send_config() {
    RobotConfigPacket c;
    config_packet(c);
    std::uint8_t body[kMaxCount];
    const std::size_t n = encode_config_body(c, body, kMaxCount - 2);
    if (n && send_packet(body, n)) ++counters_.config_packets;
}

void PioneerEmulator::send_encoder() {
    // Type 0x90: left and right encoder counts, 4 bytes each, little-endian.
    std::uint8_t b[9];
    b[0] = kEncoderPacket;
    const double ticks_mm = RobotConfigPacket{}.ticks_mm;
    const std::int32_t e[2] = {static_cast<std::int32_t>(std::lround(enc_l_ * ticks_mm)),
                               static_cast<std::int32_t>(std::lround(enc_r_ * ticks_mm))};
    for (int w = 0; w < 2; ++w)
        for (int k = 0; k < 4; ++k) b[1 + 4 * w + k] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(e[w]) >> (8 * k));
    if (send_packet(b, sizeof b)) ++counters_.encoder_packets;
}

void PioneerEmulator::send_io() {
    // Type 0xF0: count + digital inputs, count + digital outputs, count + analog inputs (2 bytes).
    const std::uint8_t b[] = {kIoPacket, 1, 0, 1, digout_, 0};
    if (send_packet(b, sizeof b)) ++counters_.io_packets;
}

}  // namespace hal::p2os
