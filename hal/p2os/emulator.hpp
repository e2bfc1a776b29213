// Robot side of P2OS for rehearsals and tests: a Pioneer 2-DX emulator on a pseudo-terminal
// (openpty) and optionally on TCP 127.0.0.1:8101 as MobileSim does (a fresh robot session per
// client, one client at a time). Answers every command a 2-DX with P2OS answers (emu_commands.cpp):
// sync, motion in velocity and position modes under the acceleration and speed limits
// (emu_motion.cpp), CONFIG (0x20), ENCODER (0x90) and IOREQUEST (0xF0) packets, HOSTBAUD
// (termios switch on the pty), sonar ray cast in the simulated field (sonar.hpp), SIPs every
// 100 ms, the 2 s watchdog. Diagnostics: per-command counts, unsupported or malformed packets
// logged with their bytes (rate-limited), optional decoded log of both directions (emu_log.cpp).
// Faults: drop / corrupt bytes, garbage bursts, mute, vanish and come back, another baud.
// Single-threaded: the owner calls step() often (every few ms). Nothing allocated.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "hal/clock.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"
#include "hal/p2os/sonar.hpp"

namespace hal::sim {
class World;
}

namespace hal::p2os {

struct RobotConfigPacket;

struct EmulatorFaults {
    double drop_fraction = 0;        // of robot->host bytes dropped
    double corrupt_fraction = 0;     // of robot->host bytes with bits flipped
    bool faults_on_input = false;    // apply drop / corrupt to host->robot bytes as well
    Micros garbage_period_us = 0;    // every so often a burst of random bytes (0: never)
    std::size_t garbage_bytes = 32;
    bool mute = false;               // stop answering: nothing sent (commands still obeyed)
    bool deaf = false;               // input is read and thrown away
    int expect_baud = 0;             // the robot's baud; a host at another speed sees garbage
    bool hostbaud_fails = false;     // HOSTBAUD is taken but the robot stays at its speed
    std::uint32_t seed = 12345;
};

struct EmulatorConfig {
    char name[32] = "emu-p2dx";
    Micros sip_period_us = 100'000;
    Micros watchdog_us = 2'000'000;
    // Absolute caps (CONFIG *Top) and the limits at power-up (*Max, SETA / SETRA values):
    // MobileSim's P2-DX values. With a World attached its own limits apply as well.
    double max_trans_mm_s = 750, max_rot_deg_s = 100;
    double accel_mm_s2 = 300, decel_mm_s2 = 600, rot_accel_deg_s2 = 100, rot_decel_deg_s2 = 100;
    bool rear_sonar = true;          // the 8 rear transducers (array 2) are fitted
    bool hostbaud_supported = true;  // CONFIG ResetBaud 2; otherwise HOSTBAUD is ignored
    bool answers_config = true;      // false: firmware older than CONFIG (P2OS < 1.4), ignored
    std::uint8_t battery_dv = 130;
    P2dxParams params;
};

struct EmulatorPose {
    double x_mm = 0, y_mm = 0, theta_rad = 0;  // in the odometry frame (reset by SETO)
    double trans_mm_s = 0, rot_deg_s = 0;      // actual speeds
};

struct EmulatorCounters {
    std::uint64_t packets_in = 0;
    std::uint64_t cmd_count[256] = {};
    std::uint64_t sips_sent = 0;
    std::uint64_t sips_intact = 0;   // SIPs that left with no byte dropped or corrupted
    std::uint64_t watchdog_trips = 0;
    std::uint64_t bytes_out = 0, bytes_dropped = 0, bytes_corrupted = 0, garbage_bytes = 0;
    std::uint64_t ignored_in_wait = 0, unsupported = 0, bad_args = 0;
    std::uint64_t tcp_clients = 0, tcp_refused = 0, sessions = 0;
    std::uint64_t config_packets = 0, encoder_packets = 0, io_packets = 0;
    std::uint64_t hostbaud_switches = 0, sonar_readings = 0;
    std::uint64_t log_suppressed = 0;  // diagnostic lines over the rate limit
};

enum class EmuLink : std::uint8_t { waiting, synced1, synced2, identified, connected };
// Where a session's bytes come from and go to.
enum class EmuChannel : std::uint8_t { none, pty, tcp };

class PioneerEmulator {
public:
    explicit PioneerEmulator(const EmulatorConfig& cfg = EmulatorConfig{});
    ~PioneerEmulator();
    PioneerEmulator(const PioneerEmulator&) = delete;
    PioneerEmulator& operator=(const PioneerEmulator&) = delete;

    // Creates the pty; slave_path() names it. link_path (optional) is a symlink kept pointing at
    // the current slave, so a host can reopen the same path after vanish() / come_back().
    bool open_pty(const char* link_path = nullptr);
    // Listens on 127.0.0.1:port: one client at a time, each a fresh session; others refused.
    bool listen_tcp(int port);
    const char* slave_path() const { return slave_path_; }
    const char* error() const { return err_; }

    void step(Micros now_us);

    // Bytes as if read from the pty (tests, fuzzing); replies go to the pty and the sink.
    void feed(const std::uint8_t* bytes, std::size_t n, Micros now_us);
    // Every byte sent (after faults) is also passed here; nullptr: none.
    using Sink = void (*)(void* ctx, const std::uint8_t* bytes, std::size_t n);
    void set_output_sink(Sink sink, void* ctx) {
        sink_ = sink;
        sink_ctx_ = ctx;
    }
    // Diagnostics to log (nullptr: none): refused clients, sessions, unsupported and malformed
    // packets with their bytes (at most kLogPerSecond lines a second); with packets = true every
    // packet both ways, decoded. Times are printed in seconds since t0_us.
    static constexpr int kLogPerSecond = 20;
    void set_log(std::FILE* log, bool packets, Micros t0_us = 0) {
        log_ = log;
        log_packets_ = packets;
        log_t0_us_ = t0_us;
    }

    // Moves the robot in the simulated field instead of the built-in kinematic model: the
    // world's dynamics (accel limits, slip, walls, odometry error) and its encoders' odometry
    // go into the SIPs, and the sonar sees its walls and ball. The emulator keeps its own P2OS
    // watchdog, so give the world a long watchdog and no command latency. Not owned.
    void attach_world(hal::sim::World* world);

    // Fault: the device disappears (pty closed, link removed) and returns on a new pty. The
    // robot keeps its state, as when a USB adapter is pulled out and plugged back in.
    void vanish();
    bool come_back();
    // The robot restarts (reset button, power): session over, odometry and limits as at power-up,
    // the host port back at its power-up speed.
    void power_cycle(Micros now_us);
    bool present() const { return master_ >= 0; }

    EmulatorFaults& faults() { return faults_; }
    const EmulatorCounters& counters() const { return counters_; }
    const RxCounters& rx_counters() const { return rx_.counters(); }
    const EmulatorPose& pose() const { return pose_; }
    EmuLink link() const { return link_; }
    EmuChannel session_channel() const { return channel_; }
    bool motors_enabled() const { return motors_enabled_; }
    bool sonar_on() const { return sonar_.enabled() != 0; }
    std::uint8_t sonar_arrays() const { return sonar_.enabled(); }
    bool watchdog_tripped() const { return watchdog_tripped_; }
    double trans_setpoint_mm_s() const { return set_trans_; }
    double rot_setpoint_deg_s() const { return set_rot_; }
    // Position modes: MOVE active / HEAD-DHEAD-DCHEAD active, and their goals.
    bool move_active() const { return trans_pos_mode_; }
    bool heading_active() const { return rot_pos_mode_; }
    double heading_goal_rad() const { return head_goal_; }
    double max_trans_mm_s() const { return max_trans_; }
    double max_rot_deg_s() const { return max_rot_; }
    double trans_accel_mm_s2() const { return accel_; }
    double trans_decel_mm_s2() const { return decel_; }
    double rot_accel_deg_s2() const { return rot_accel_; }
    double rot_decel_deg_s2() const { return rot_decel_; }
    std::uint8_t digout() const { return digout_; }
    int bumpstall() const { return bumpstall_; }
    int line_baud() const { return hostbaud_ ? hostbaud_ : faults_.expect_baud; }
    Micros last_command_us() const { return last_cmd_us_; }
    // Time the last motion command that set both speeds to zero arrived (-1: never).
    Micros last_zero_command_us() const { return last_zero_us_; }
    // The last kHistory command numbers received while connected or syncing, oldest first.
    static constexpr std::size_t kHistory = 64;
    std::size_t history(std::uint8_t* out, std::size_t cap) const;
    // The CONFIG packet this robot would send now.
    void config_packet(RobotConfigPacket& out) const;

private:
    // emu_commands.cpp
    void handle(const PacketView& p, Micros now_us, EmuChannel from);
    bool handle_sync(std::uint8_t cmd, Micros now_us, EmuChannel from);
    bool handle_motion(const PacketView& p, std::int32_t v, bool has_int, Micros now_us);
    bool handle_limits(std::uint8_t cmd, std::int32_t v);
    bool handle_other(const PacketView& p, std::int32_t v, bool has_int, Micros now_us);
    void send_config();
    void send_encoder();
    void send_io();
    void switch_baud(int code);
    void start_session(EmuChannel ch, Micros now_us);
    void end_session(const char* why, Micros now_us);
    void reset_odometry(Micros now_us);
    // emu_motion.cpp
    void move(Micros now_us);
    void profile(double dt, double& v_target, double& w_target) const;
    void send_sip(Micros now_us);
    void fire_sonar(Micros now_us);
    // emu_log.cpp
    bool log_allowed(Micros now_us);
    void log_packet(const char* dir, const std::uint8_t* body, std::size_t n, Micros now_us);
    void log_bad(const char* what, const PacketView& p, Micros now_us);
    // emulator.cpp
    bool send_packet(const std::uint8_t* body, std::size_t n);  // true: every byte unaltered
    bool write_out(const std::uint8_t* bytes, std::size_t n);
    void read_fd(int fd, Receiver& rx, Micros now_us, EmuChannel ch);
    void feed_from(const std::uint8_t* bytes, std::size_t n, Receiver& rx, Micros now_us,
                   EmuChannel ch);
    void accept_clients(Micros now_us);
    void drop_client(Micros now_us);
    bool baud_mismatch() const;
    std::uint32_t rnd();
    double rnd01();
    void set_link();

    EmulatorConfig cfg_;
    EmulatorFaults faults_;
    int master_ = -1, slave_ = -1;
    int listen_fd_ = -1, client_fd_ = -1;
    char slave_path_[128] = {};
    char link_path_[256] = {};
    char err_[400] = {};
    Receiver rx_, rx_tcp_;
    Sink sink_ = nullptr;
    void* sink_ctx_ = nullptr;
    std::FILE* log_ = nullptr;
    bool log_packets_ = false;
    Micros log_window_us_ = 0, log_t0_us_ = 0;
    int log_lines_ = 0;
    Micros now_us_ = 0;
    EmuLink link_ = EmuLink::waiting;
    EmuChannel channel_ = EmuChannel::none;  // the session's (or the syncing host's) channel
    EmuChannel out_ = EmuChannel::pty;       // where send_packet goes
    int hostbaud_ = 0;                       // speed set by HOSTBAUD, 0: never switched
    bool motors_enabled_ = false, watchdog_tripped_ = false;
    // Motion: velocity setpoints, position modes, limits as set.
    double set_trans_ = 0, set_rot_ = 0;
    bool trans_pos_mode_ = false, rot_pos_mode_ = false;
    double move_goal_mm_ = 0;     // on path_mm_
    double path_mm_ = 0;          // signed distance travelled (odometry)
    double head_goal_ = 0;        // odometry frame, rad
    double max_trans_, max_rot_, accel_, decel_, rot_accel_, rot_decel_;
    double cmd_v_ = 0, cmd_w_ = 0;  // ramped command (mm/s, deg/s)
    bool estop_ = false;
    std::uint8_t digout_ = 0;
    int bumpstall_ = 0;
    bool encoder_stream_ = false;
    int io_requests_ = 0;         // 0 none, 1 one, 2 continuous
    double enc_l_ = 0, enc_r_ = 0;  // wheel travel, mm
    SonarSchedule sonar_;
    EmulatorPose pose_;
    hal::sim::World* world_ = nullptr;
    double world_v_ = 0, world_w_ = 0;
    Micros world_cmd_us_ = -1;
    double origin_x_cm_ = 0, origin_y_cm_ = 0, origin_th_ = 0;  // world odometry at SETO
    bool stall_l_ = false, stall_r_ = false;
    double wheel_l_mm_s_ = 0, wheel_r_mm_s_ = 0;
    Micros last_step_us_ = -1, next_sip_us_ = 0, last_cmd_us_ = 0, last_zero_us_ = -1;
    Micros next_garbage_us_ = 0;
    std::uint32_t rng_;
    std::uint8_t history_[kHistory] = {};
    std::size_t history_len_ = 0;  // total ever recorded
    EmulatorCounters counters_;
};

const char* emu_command_name(std::uint8_t cmd);

}  // namespace hal::p2os
