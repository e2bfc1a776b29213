// P2OS driver state machine (see driver.hpp and docs/p2os.md).
#include "hal/p2os/driver.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "hal/p2os/codec.hpp"

namespace hal::p2os {

namespace {
constexpr std::size_t kReadChunk = 256;
constexpr int kMaxReadsPerCall = 16;
// Normal packets leave this much of the cycle budget for forced ones (zero motion 18 + ENABLE 0
// 9), so even a cycle that ends in stop() or link loss stays inside what the baud carries.
constexpr std::int64_t kForcedReserveBytes = 27;  // 4 KB per cycle: more than 115200 baud carries in 60 ms

std::int32_t clamp(std::int32_t v, std::int32_t lim) { return v > lim ? lim : (v < -lim ? -lim : v); }
}  // namespace

const char* link_state_name(LinkState s) {
    switch (s) {
        case LinkState::port_closed: return "port_closed";
        case LinkState::sync0: return "sync0";
        case LinkState::sync1: return "sync1";
        case LinkState::sync2: return "sync2";
        case LinkState::closing: return "closing";
        case LinkState::opening: return "opening";
        case LinkState::wait_sip: return "wait_sip";
        case LinkState::running: return "running";
        case LinkState::shutting_down: return "shutting_down";
        case LinkState::off: return "off";
    }
    return "?";
}

P2osDriver::P2osDriver(const P2osConfig& cfg) : cfg_(cfg) {
    port_.set_backoff(cfg_.backoff);
    baud_index_ = baud_order_index(cfg_.baud);
}

P2osDriver::~P2osDriver() {
    // Best effort when the owner never ran begin_shutdown(): zero, ENABLE 0, CLOSE in one go.
    if (port_.is_open() && state_ != LinkState::off) {
        std::uint8_t b[16];
        port_.drop_tx();
        if (const std::size_t n = encode_int(b, sizeof b, kVel, 0)) port_.queue(b, n);
        if (const std::size_t n = encode_int(b, sizeof b, kRVel, 0)) port_.queue(b, n);
        if (const std::size_t n = encode_int(b, sizeof b, kEnable, 0)) port_.queue(b, n);
        if (const std::size_t n = encode_cmd(b, sizeof b, kClose)) port_.queue(b, n);
        port_.flush(state_since_us_);
    }
}

std::int64_t P2osDriver::cycle_budget_bytes() const {
    return static_cast<std::int64_t>(port_.baud()) / 10 * cfg_.cycle_us / 1'000'000;
}

bool P2osDriver::open(Micros now_us) {
    if (cfg_.port[0] == 0) {
        std::snprintf(err_, sizeof err_, "[robot] port is empty");
        return false;
    }
    if (!supported_baud(cfg_.baud)) {
        std::snprintf(err_, sizeof err_, "[robot] baud=%d: use 9600 19200 38400 57600 115200",
                      cfg_.baud);
        return false;
    }
    if (cfg_.switch_baud != 0 && !supported_baud(cfg_.switch_baud)) {
        std::snprintf(err_, sizeof err_, "[robot] switch_baud=%d: use 0 (stay), 9600 19200 38400 57600 115200",
                      cfg_.switch_baud);
        return false;
    }
    if (cfg_.sonar_arrays > 3) {
        std::snprintf(err_, sizeof err_, "sonar arrays 0x%x: a 2-DX has array 1 (front) and 2 (rear)",
                      cfg_.sonar_arrays);
        return false;
    }
    odo_.reset();
    odometry_reset_done_ = false;
    have_sip_ = false;
    have_config_ = false;
    switched_ = false;
    baud_before_ = 0;
    trans_limit_ = cfg_.max_trans_mm_s;
    rot_limit_ = cfg_.max_rot_deg_s;
    want_ = sent_ = BaseCommand{};
    budget_t_us_ = now_us;
    budget_ubytes_ = cycle_budget_bytes() * 1'000'000;
    if (port_.open(cfg_.port, cfg_.baud, now_us)) {
        enter(LinkState::sync0, now_us);
    } else {
        enter(LinkState::port_closed, now_us);
    }
    return true;
}

void P2osDriver::enter(LinkState s, Micros now_us) {
    state_ = s;
    state_since_us_ = now_us;
    step_since_us_ = now_us;
    open_step_ = 0;
}

void P2osDriver::refill(Micros now_us) {
    const Micros dt = now_us - budget_t_us_;
    budget_t_us_ = now_us;
    if (dt <= 0) return;
    const std::int64_t cap = cycle_budget_bytes() * 1'000'000;
    budget_ubytes_ += dt * (port_.baud() / 10);
    if (budget_ubytes_ > cap) budget_ubytes_ = cap;
}

bool P2osDriver::send(const std::uint8_t* pkt, std::size_t n, bool force) {
    if (!port_.is_open() || n == 0) return false;
    const std::int64_t cost = static_cast<std::int64_t>(n) * 1'000'000;
    // Forced packets (zero motion, ENABLE 0, CLOSE) may overdraw the budget: the overdraft is
    // paid back before anything else goes out, so the long-run rate still fits the baud.
    if (!force && budget_ubytes_ < cost + kForcedReserveBytes * 1'000'000) {
        ++counters_.budget_deferrals;
        return false;
    }
    if (!port_.queue(pkt, n)) return false;
    budget_ubytes_ -= cost;
    call_tx_bytes_ += static_cast<std::int64_t>(n);
    counters_.tx_bytes += n;
    last_tx_us_ = budget_t_us_;
    return true;
}

bool P2osDriver::send_cmd(std::uint8_t cmd) {
    std::uint8_t b[8];
    return send(b, encode_cmd(b, sizeof b, cmd));
}

bool P2osDriver::send_int(std::uint8_t cmd, std::int32_t v) {
    std::uint8_t b[12];
    return send(b, encode_int(b, sizeof b, cmd, v));
}

bool P2osDriver::send_motion(const BaseCommand& c, bool force) {
    std::uint8_t b[24];
    std::size_t n = 0;
    if (cfg_.use_vel2) {
        // Wheel speeds from (v, w): the effective track is 2 / DiffConvFactor = 357 mm.
        const double half_track_mm = 1.0 / 0.0056;
        const double w = c.rot_deg_s * M_PI / 180.0;
        const double d = cfg_.params.vel2_divisor;
        auto units = [&](double mm_s) {
            const long u = std::lround(mm_s / d);
            return static_cast<std::int32_t>(u > 127 ? 127 : (u < -128 ? -128 : u));
        };
        n = encode_vel2(b, sizeof b, units(c.trans_mm_s - w * half_track_mm),
                        units(c.trans_mm_s + w * half_track_mm));
    } else {
        n = encode_int(b, sizeof b, kVel, c.trans_mm_s);
        n += encode_int(b + n, sizeof b - n, kRVel, c.rot_deg_s);
    }
    if (!send(b, n, force)) return false;
    sent_ = c;
    last_motion_us_ = budget_t_us_;
    ++counters_.motion_sent;
    return true;
}

void P2osDriver::service_motion(Micros now_us) {
    const bool changed = want_.trans_mm_s != sent_.trans_mm_s || want_.rot_deg_s != sent_.rot_deg_s;
    if (changed || motion_dirty_ || now_us - last_motion_us_ >= cfg_.resend_period_us) {
        if (send_motion(want_, false)) motion_dirty_ = false;
    }
}

void P2osDriver::go_safe(Micros now_us) {
    (void)now_us;
    want_ = BaseCommand{};
    send_motion(want_, true);
    motion_dirty_ = true;  // say it again once the link is back
}

void P2osDriver::flush(Micros now_us) {
    if (port_.flush(now_us) == PortStatus::lost) lost_port(now_us);
}

void P2osDriver::read_input(Micros now_us) {
    std::uint8_t buf[kReadChunk];
    for (int i = 0; i < kMaxReadsPerCall && port_.is_open(); ++i) {
        std::size_t n = 0;
        const PortStatus st = port_.read(buf, sizeof buf, n, now_us);
        if (st == PortStatus::lost) {
            lost_port(now_us);
            return;
        }
        if (st != PortStatus::ok) return;
        rx_.feed(buf, n, [&](const PacketView& p) { on_packet(p, now_us); });
    }
}

BaseStatus P2osDriver::poll(BaseState& out, Micros now_us) {
    call_tx_bytes_ = 0;
    refill(now_us);
    if (state_ == LinkState::port_closed) pump(now_us);
    read_input(now_us);
    pump(now_us);
    flush(now_us);
    if (have_sip_) {
        out.t_us = sip_t_us_;
        out.x_mm = odo_.x_mm();
        out.y_mm = odo_.y_mm();
        out.theta_rad = theta_rad(sip_.theta, cfg_.params.angle_conv);
        out.left_mm_s = static_cast<std::int32_t>(std::lround(sip_.left_vel * cfg_.params.vel_conv));
        out.right_mm_s =
            static_cast<std::int32_t>(std::lround(sip_.right_vel * cfg_.params.vel_conv));
        out.left_stall = sip_.left_stall();
        out.right_stall = sip_.right_stall();
        out.front_bumpers = sip_.front_bumpers();
        out.rear_bumpers = sip_.rear_bumpers();
        out.battery_v = sip_.battery_dv * 0.1f;
        out.motors_enabled = sip_.has_flags && sip_.motors_enabled();
        for (int i = 0; i < BaseState::kSonars; ++i) out.sonar_mm[i] = sonar_mm_[i];
        out.sonar_fresh = sonar_fresh_;
    }
    out.link_ok = state_ == LinkState::running;
    if (!out.link_ok) out.motors_enabled = false;
    if (static_cast<std::uint64_t>(call_tx_bytes_) > counters_.max_tx_bytes_per_call)
        counters_.max_tx_bytes_per_call = static_cast<std::uint64_t>(call_tx_bytes_);
    if (state_ == LinkState::off && err_[0]) return BaseStatus::fault;
    return out.link_ok ? BaseStatus::ok : BaseStatus::link_down;
}

BaseStatus P2osDriver::command(const BaseCommand& cmd, Micros now_us) {
    refill(now_us);
    last_command_call_us_ = now_us;
    want_.trans_mm_s = clamp(cmd.trans_mm_s, trans_limit_);
    want_.rot_deg_s = clamp(cmd.rot_deg_s, rot_limit_);
    if (state_ == LinkState::running) {
        service_motion(now_us);
        // Keep-alive here rather than in poll(): a resend due this cycle already feeds the
        // watchdog, and an executive that stops commanding should let the watchdog stop the robot.
        if (now_us - last_tx_us_ >= cfg_.pulse_period_us && send_cmd(kPulse)) ++counters_.pulses_sent;
        flush(now_us);
    }
    if (static_cast<std::uint64_t>(call_tx_bytes_) > counters_.max_tx_bytes_per_call)
        counters_.max_tx_bytes_per_call = static_cast<std::uint64_t>(call_tx_bytes_);
    return state_ == LinkState::running ? BaseStatus::ok : BaseStatus::link_down;
}

void P2osDriver::stop(Micros now_us) {
    refill(now_us);
    want_ = BaseCommand{};
    if (state_ == LinkState::running || state_ == LinkState::wait_sip ||
        state_ == LinkState::opening) {
        send_motion(want_, true);
        flush(now_us);
    }
}

void P2osDriver::begin_shutdown(Micros now_us) {
    refill(now_us);
    const bool connected = state_ == LinkState::running || state_ == LinkState::wait_sip ||
                           state_ == LinkState::opening;
    if (!connected || !port_.is_open()) {
        port_.close();
        enter(LinkState::off, now_us);
        return;
    }
    enter(LinkState::shutting_down, now_us);
    pump(now_us);
    flush(now_us);
}

}  // namespace hal::p2os
