// Pioneer 2-DX base over P2OS: hal::RobotBase for the real robot (or the emulator on a pty).
// Non-blocking, called once per cycle of the executive (poll, then command); all time comes from
// the now_us arguments. Handshake SYNC0/1/2 (a robot already streaming is closed and re-synced),
// OPEN, CONFIG (the robot's limits, falling back to the configured ones), HOSTBAUD to a faster
// line when asked and supported (back to the old speed if the robot is not heard there),
// ENABLE 1, SONAR 0 (+ the arrays asked for), SETO; motion as VEL + RVEL or VEL2; PULSE so the
// robot watchdog never fires; link loss -> zero and reconnect; shutdown ENABLE 0, then CLOSE.
// The handshake and link supervision are in driver_link.cpp. Nothing allocated.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/p2os/config_packet.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/serial_port.hpp"
#include "hal/p2os/sip.hpp"
#include "hal/robot_base.hpp"

namespace hal::p2os {

struct P2osConfig {
    char port[256] = "/dev/ttyS0";      // [robot] port
    int baud = 9600;                    // [robot] baud: 9600 19200 38400 57600 115200
    bool try_other_bauds = false;       // after 2 failed syncs, step through ARIA's baud order
    Micros cycle_us = 58'824;           // executive period (17 Hz): one cycle's byte budget
    Micros link_timeout_us = 500'000;   // no SIP for this long -> safe state and reconnect
    Micros sync_timeout_us = 300'000;   // wait per handshake reply before starting over
    Micros close_settle_us = 100'000;   // after CLOSE / ENABLE 0 before the next step
    Micros resend_period_us = 500'000;  // repeat an unchanged motion command this often
    Micros pulse_period_us = 500'000;   // PULSE when nothing was sent for this long (robot 2 s)
    Micros command_timeout_us = 300'000;  // no command() this long while polled -> zero motion
    bool use_vel2 = false;              // VEL2 (9 bytes, 20 mm/s steps) instead of VEL + RVEL
    bool sonar_off = true;              // SONAR 0 at connect: 16 sonars cost 48 bytes per SIP
    std::uint8_t sonar_arrays = 0;      // then on: bit 0 front (array 1), bit 1 rear (array 2)
    int switch_baud = 0;                // HOSTBAUD to this speed after CONFIG (0: stay at baud)
    Micros config_timeout_us = 500'000; // no 0x20 answer this long: the configured limits hold
    Micros baud_settle_us = 20'000;     // HOSTBAUD, this long, own port switched, PULSE...
    Micros baud_check_us = 900'000;     // ...and any packet within this, else back to the old speed
    bool reset_odometry = true;         // SETO on the first connection (not on reconnects)
    std::int32_t max_trans_mm_s = 750;  // commands are clamped to these
    std::int32_t max_rot_deg_s = 100;
    P2dxParams params;
    SerialPort::Backoff backoff;        // reopen after device loss: 50 ms doubling to 400 ms
};

enum class LinkState : std::uint8_t {
    port_closed, sync0, sync1, sync2, closing, opening, wait_sip, running, shutting_down, off,
};
const char* link_state_name(LinkState s);
// Position of baud in ARIA's retry order 9600, 38400, 115200, 19200, 57600 (0 if absent).
int baud_order_index(int baud);

struct DriverCounters {
    std::uint64_t connects = 0;           // reached running
    std::uint64_t sync_timeouts = 0;
    std::uint64_t streaming_closes = 0;   // robot was already streaming: CLOSE and re-sync
    std::uint64_t link_losses = 0;        // no SIP for link_timeout_us while running
    std::uint64_t command_timeouts = 0;   // the owner stopped calling command(): zeroed
    std::uint64_t port_losses = 0;        // the device went away (read / write error, hangup)
    std::uint64_t resyncs = 0;            // opened but no SIP followed, or not heard after HOSTBAUD
    std::uint64_t config_packets = 0, config_timeouts = 0;
    std::uint64_t baud_switches = 0, baud_reverts = 0;  // HOSTBAUD taken / given up
    std::uint64_t sonar_readings = 0;
    // Every way the link was lost: SIP timeout, port lost, resync.
    std::uint64_t link_loss_total() const { return link_losses + port_losses + resyncs; }
    std::uint64_t sips = 0, bad_sips = 0, other_packets = 0;
    std::uint64_t motion_sent = 0, pulses_sent = 0;
    std::uint64_t budget_deferrals = 0;   // a packet waited for the next cycle's budget
    std::uint64_t tx_bytes = 0;
    std::uint64_t max_tx_bytes_per_call = 0;
};

class P2osDriver final : public RobotBase {
public:
    explicit P2osDriver(const P2osConfig& cfg);
    ~P2osDriver() override;

    // Opens the port (retried with backoff inside poll() if it fails) and starts the handshake.
    // false only for a configuration error (unsupported baud, empty port): see error().
    bool open(Micros now_us);

    BaseStatus command(const BaseCommand& cmd, Micros now_us) override;
    BaseStatus poll(BaseState& out, Micros now_us) override;
    void stop(Micros now_us) override;

    // Exit: zero, ENABLE 0, close_settle_us later CLOSE; keep calling poll() until done().
    void begin_shutdown(Micros now_us);
    bool done() const { return state_ == LinkState::off; }

    LinkState state() const { return state_; }
    int baud() const { return port_.baud(); }  // the line speed in use (after any search)
    const RobotIdentity& identity() const { return identity_; }
    const DriverCounters& counters() const { return counters_; }
    const RxCounters& rx_counters() const { return rx_.counters(); }
    const PortCounters& port_counters() const { return port_.counters(); }
    const char* error() const { return port_.last_error()[0] ? port_.last_error() : err_; }
    // The open port's descriptor while the link is running, else -1: where the firmware's
    // software watchdog writes its pre-encoded stop when the loop stalls.
    int link_fd() const { return state_ == LinkState::running ? port_.fd() : -1; }
    // The setpoint last put on the wire (zero after any fault).
    BaseCommand sent_command() const { return sent_; }
    // Bytes one cycle may carry at the current baud (10 bits per byte on 8N1).
    std::int64_t cycle_budget_bytes() const;
    // The robot's CONFIG answer of the last connection (has_robot_config() false: none came,
    // the configured limits apply) and the limits commands are clamped to now.
    bool has_robot_config() const { return have_config_; }
    const RobotConfigPacket& robot_config() const { return robot_cfg_; }
    std::int32_t trans_limit_mm_s() const { return trans_limit_; }
    std::int32_t rot_limit_deg_s() const { return rot_limit_; }

private:
    void pump(Micros now_us);
    void read_input(Micros now_us);
    void on_packet(const PacketView& p, Micros now_us);
    void enter(LinkState s, Micros now_us);
    void refill(Micros now_us);
    bool send(const std::uint8_t* pkt, std::size_t n, bool force = false);
    bool send_cmd(std::uint8_t cmd);
    bool send_int(std::uint8_t cmd, std::int32_t v);
    bool send_motion(const BaseCommand& c, bool force);
    void service_motion(Micros now_us);
    void go_safe(Micros now_us);
    void flush(Micros now_us);
    void pump_opening(Micros now_us);
    void sync_timeout();
    void lost_port(Micros now_us);
    void take_config(const PacketView& p);
    void take_sonar();

    P2osConfig cfg_;
    SerialPort port_;
    Receiver rx_;
    OdometryUnwrapper odo_;
    RobotIdentity identity_;
    LinkState state_ = LinkState::off;
    Micros state_since_us_ = 0;
    Micros last_sip_us_ = 0;
    Micros last_tx_us_ = 0;
    Micros last_motion_us_ = 0;
    Micros last_command_call_us_ = 0;
    Micros budget_t_us_ = 0;
    std::int64_t budget_ubytes_ = 0;  // micro-bytes, so integer refill loses nothing
    std::int64_t call_tx_bytes_ = 0;
    int sync_failures_ = 0;
    int baud_index_ = 0;
    int open_step_ = 0;
    bool odometry_reset_done_ = false;
    bool have_sip_ = false;
    Sip sip_;
    Micros sip_t_us_ = 0;
    BaseCommand want_;
    BaseCommand sent_;
    bool motion_dirty_ = true;
    RobotConfigPacket robot_cfg_;
    bool have_config_ = false;
    bool heard_ = false;              // any valid packet since the HOSTBAUD switch
    int baud_before_ = 0;             // the speed before HOSTBAUD (0: not switched)
    bool switched_ = false;           // running at the HOSTBAUD speed, baud_before_ the old one
    Micros step_since_us_ = 0;        // when the current opening step started
    std::int32_t trans_limit_ = 0, rot_limit_ = 0;
    std::uint16_t sonar_mm_[BaseState::kSonars] = {};
    std::uint32_t sonar_fresh_ = 0;
    char err_[160] = {};
    DriverCounters counters_;
};

}  // namespace hal::p2os
