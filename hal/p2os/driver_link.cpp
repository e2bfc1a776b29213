// P2OS driver: the link state machine (sync, opening with CONFIG and HOSTBAUD, supervision) and
// what the robot sends (see driver.hpp and docs/p2os.md).
#include <cmath>

#include "hal/p2os/codec.hpp"
#include "hal/p2os/driver.hpp"

namespace hal::p2os {

namespace {
// ARIA's retry order; stepping is modulo its length (the p2os driver indexed past its array).
constexpr int kBaudOrder[] = {9600, 38400, 115200, 19200, 57600};
constexpr int kBaudCount = sizeof kBaudOrder / sizeof kBaudOrder[0];
constexpr int kSyncFailuresPerBaud = 2;
constexpr int kSyncFailuresAtSwitched = 4;  // ~1.4 s of silence before trying the power-up speed

// Opening steps, one packet each unless noted; a step that does not fit this cycle's budget
// waits for the next cycle.
enum Open : int {
    kOpenCmd, kConfigReq, kConfigWait, kHostBaudCmd, kBaudSettle, kBaudCheck, kEnableCmd,
    kSonarOff, kSonarFront, kSonarRear, kSetOCmd, kZeroMotion,
};
}  // namespace

int baud_order_index(int baud) {
    for (int i = 0; i < kBaudCount; ++i)
        if (kBaudOrder[i] == baud) return i;
    return 0;
}

void P2osDriver::lost_port(Micros now_us) {
    ++counters_.port_losses;
    sent_ = BaseCommand{};
    rx_.reset();
    enter(LinkState::port_closed, now_us);
}

void P2osDriver::take_config(const PacketView& p) {
    RobotConfigPacket c;
    if (!parse_config_body(p.data, p.n, c)) {
        ++counters_.other_packets;
        return;
    }
    robot_cfg_ = c;
    have_config_ = true;
    ++counters_.config_packets;
    // The limits the robot holds us to (its *Max), never above what the configuration allows.
    if (c.trans_vel_max > 0 && c.trans_vel_max < trans_limit_) trans_limit_ = c.trans_vel_max;
    if (c.rot_vel_max > 0 && c.rot_vel_max < rot_limit_) rot_limit_ = c.rot_vel_max;
}

void P2osDriver::take_sonar() {
    sonar_fresh_ = 0;
    for (int k = 0; k < sip_.sonar_count; ++k) {
        const int i = sip_.sonar_number[k];
        if (i >= BaseState::kSonars) continue;
        const long mm = std::lround(sip_.sonar_range[k] * cfg_.params.range_conv);
        sonar_mm_[i] = static_cast<std::uint16_t>(mm > 65535 ? 65535 : mm);
        sonar_fresh_ |= 1u << i;
        ++counters_.sonar_readings;
    }
}

void P2osDriver::on_packet(const PacketView& p, Micros now_us) {
    const std::uint8_t type = p.data[0];
    const bool is_sip = type == kSipStopped || type == kSipMoving;
    heard_ = true;
    switch (state_) {
        case LinkState::sync0:
        case LinkState::sync1:
        case LinkState::sync2:
            if (is_sip) {
                // Still connected from an earlier session: CLOSE, let it settle, sync again.
                std::uint8_t b[8];
                send(b, encode_cmd(b, sizeof b, kClose), true);
                ++counters_.streaming_closes;
                enter(LinkState::closing, now_us);
                return;
            }
            if (state_ == LinkState::sync0 && type == kSync0 && open_step_ == 2) {
                enter(LinkState::sync1, now_us);
            } else if (state_ == LinkState::sync1 && type == kSync1 && open_step_ == 2) {
                enter(LinkState::sync2, now_us);
            } else if (state_ == LinkState::sync2 && type == kSync2 && open_step_ == 2) {
                parse_identity(p.data, p.n, identity_);
                sync_failures_ = 0;
                enter(LinkState::opening, now_us);
            } else {
                ++counters_.other_packets;
            }
            return;
        case LinkState::opening:
            if (type == kConfigPacket) take_config(p);
            else if (!is_sip) ++counters_.other_packets;
            return;
        case LinkState::wait_sip:
        case LinkState::running:
        case LinkState::shutting_down:
            if (!is_sip) {
                if (type == kConfigPacket) take_config(p);
                else ++counters_.other_packets;
                return;
            }
            if (parse_sip(p.data, p.n, sip_) != SipStatus::ok) {
                ++counters_.bad_sips;
                return;
            }
            ++counters_.sips;
            have_sip_ = true;
            sip_t_us_ = now_us;
            last_sip_us_ = now_us;
            odo_.update(sip_.xpos, sip_.ypos, cfg_.params.dist_conv);
            take_sonar();
            if (state_ == LinkState::wait_sip) {
                ++counters_.connects;
                enter(LinkState::running, now_us);
            }
            return;
        default:
            ++counters_.other_packets;
            return;
    }
}

void P2osDriver::sync_timeout() {
    ++counters_.sync_timeouts;
    if (switched_) {
        // No echo at the speed HOSTBAUD chose. A robot still in its session (a pulled cable, a
        // mute spell) answers there again; one that restarted listens at its power-up speed. So
        // after kSyncFailuresAtSwitched tries here, kSyncFailuresPerBaud at the old speed, and
        // back: silence cannot tell the two apart.
        const bool at_new = port_.baud() == cfg_.switch_baud;
        if (++sync_failures_ >= (at_new ? kSyncFailuresAtSwitched : kSyncFailuresPerBaud)) {
            sync_failures_ = 0;
            port_.set_baud(at_new ? baud_before_ : cfg_.switch_baud);
            if (at_new) ++counters_.baud_reverts;
        }
    } else if (cfg_.try_other_bauds && ++sync_failures_ >= kSyncFailuresPerBaud) {
        sync_failures_ = 0;
        baud_index_ = (baud_index_ + 1) % kBaudCount;
        port_.set_baud(kBaudOrder[baud_index_]);
    }
    rx_.reset();
}

void P2osDriver::pump_opening(Micros now_us) {
    bool progressed = true;
    while (progressed && state_ == LinkState::opening) {
        progressed = false;
        const Micros in_step = now_us - step_since_us_;
        switch (open_step_) {
            case kOpenCmd:
                have_config_ = false;
                trans_limit_ = cfg_.max_trans_mm_s;
                rot_limit_ = cfg_.max_rot_deg_s;
                progressed = send_cmd(kOpen);
                break;
            case kConfigReq: progressed = send_cmd(kConfig); break;
            case kConfigWait:
                progressed = have_config_ || in_step >= cfg_.config_timeout_us;
                if (progressed && !have_config_) ++counters_.config_timeouts;
                break;
            case kHostBaudCmd: {
                const int code = hostbaud_code(cfg_.switch_baud);
                const bool want = cfg_.switch_baud != 0 && code >= 0 && cfg_.switch_baud != port_.baud() &&
                                  have_config_ && robot_cfg_.reset_baud == 2;
                if (!want) {
                    open_step_ = kEnableCmd - 1;  // skip the switch
                    progressed = true;
                    break;
                }
                port_.drop_input();
                rx_.reset();
                progressed = send_int(kHostBaud, code);
                break;
            }
            case kBaudSettle:
                // The robot changes speed once it has taken the command: wait, then follow.
                if (in_step < cfg_.baud_settle_us) break;
                baud_before_ = port_.baud();
                switched_ = false;
                port_.set_baud(cfg_.switch_baud);
                rx_.reset();
                heard_ = false;
                send_cmd(kPulse);  // anything at the new speed; the SIPs answer it
                progressed = true;
                break;
            case kBaudCheck:
                if (heard_) {
                    ++counters_.baud_switches;
                    switched_ = true;
                    progressed = true;
                } else if (in_step >= cfg_.baud_check_us) {
                    // Not heard at the new speed: back to the old one and carry on there.
                    port_.set_baud(baud_before_);
                    baud_before_ = 0;
                    rx_.reset();
                    ++counters_.baud_reverts;
                    ++counters_.resyncs;
                    progressed = true;
                }
                break;
            case kEnableCmd: progressed = send_int(kEnable, 1); break;
            case kSonarOff: progressed = !cfg_.sonar_off || send_int(kSonar, 0); break;
            case kSonarFront: progressed = !(cfg_.sonar_arrays & 1) || send_int(kSonar, 3); break;
            case kSonarRear: progressed = !(cfg_.sonar_arrays & 2) || send_int(kSonar, 5); break;
            case kSetOCmd:
                progressed = !cfg_.reset_odometry || odometry_reset_done_ || send_cmd(kSetO);
                if (progressed && cfg_.reset_odometry && !odometry_reset_done_) {
                    odometry_reset_done_ = true;
                    odo_.reset();
                }
                break;
            case kZeroMotion:  // a zero command may use the reserve kept for it
                progressed = send_motion(BaseCommand{}, true);
                if (progressed) enter(LinkState::wait_sip, now_us);
                break;
        }
        if (progressed && state_ == LinkState::opening) {
            ++open_step_;
            step_since_us_ = now_us;
        }
    }
}

void P2osDriver::pump(Micros now_us) {
    const Micros in_state = now_us - state_since_us_;
    switch (state_) {
        case LinkState::off:
        case LinkState::running:
            break;
        case LinkState::port_closed:
            if (port_.service(now_us)) {
                rx_.reset();
                enter(LinkState::sync0, now_us);
                pump(now_us);
            }
            break;
        case LinkState::sync0:
        case LinkState::sync1:
        case LinkState::sync2:
            // Steps: 0 nothing sent, 1 zero motion sent (before SYNC0 only), 2 SYNCk sent.
            if (open_step_ == 0) {
                // Before SYNC0 a zero motion command: a robot that is still connected takes
                // SYNC0 as PULSE and would resume its last setpoint after a watchdog stop.
                // Once per attempt, so a SYNC0 waiting for budget is not starved by repeats.
                if (state_ == LinkState::sync0) go_safe(now_us);
                open_step_ = 1;
            }
            if (open_step_ == 1) {
                const std::uint8_t cmd = state_ == LinkState::sync0   ? kSync0
                                         : state_ == LinkState::sync1 ? kSync1
                                                                      : kSync2;
                if (send_cmd(cmd)) {
                    open_step_ = 2;
                    state_since_us_ = now_us;
                }
            } else if (in_state >= cfg_.sync_timeout_us) {  // step 2: waiting for the echo
                sync_timeout();
                enter(LinkState::sync0, now_us);
            }
            break;
        case LinkState::closing:
            if (in_state >= cfg_.close_settle_us) {
                port_.drop_input();
                rx_.reset();
                enter(LinkState::sync0, now_us);
                pump(now_us);
            }
            break;
        case LinkState::opening:
            pump_opening(now_us);
            break;
        case LinkState::wait_sip:
            if (in_state >= cfg_.link_timeout_us) {  // opened, but no SIP: start over
                ++counters_.sync_timeouts;
                ++counters_.resyncs;
                rx_.reset();
                enter(LinkState::sync0, now_us);
            }
            break;
        case LinkState::shutting_down:
            if (open_step_ == 0) {
                want_ = BaseCommand{};
                send_motion(want_, true);
                std::uint8_t b[12];
                send(b, encode_int(b, sizeof b, kEnable, 0), true);
                open_step_ = 1;
            } else if (in_state >= cfg_.close_settle_us) {
                std::uint8_t b[8];
                send(b, encode_cmd(b, sizeof b, kClose), true);
                port_.flush(now_us);
                port_.close();
                enter(LinkState::off, now_us);
            }
            break;
    }
    if (state_ == LinkState::running) {
        if (now_us - last_sip_us_ > cfg_.link_timeout_us) {
            ++counters_.link_losses;
            // sync0 entry sends the zero motion command in this same call.
            rx_.reset();
            enter(LinkState::sync0, now_us);
            pump(now_us);
        } else if (now_us - last_command_call_us_ > cfg_.command_timeout_us &&
                   (want_.trans_mm_s != 0 || want_.rot_deg_s != 0 || sent_.trans_mm_s != 0 ||
                    sent_.rot_deg_s != 0)) {
            // Client-side command timeout (ROS p2os added one): the robot's own watchdog would
            // keep driving on the last setpoint for 2 s, and forever if something still pulses.
            ++counters_.command_timeouts;
            go_safe(now_us);
        }
    }
}


}  // namespace hal::p2os
