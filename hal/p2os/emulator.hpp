// Robot side of P2OS for rehearsals and tests: a Pioneer 2-DX emulator on a pseudo-terminal
// (openpty) and optionally on TCP 127.0.0.1:8101 as MobileSim does. Answers the sync handshake,
// OPEN / CLOSE / ENABLE / motion / SETO / SONAR, runs the 2 s watchdog, streams SIPs every
// 100 ms and moves a kinematic differential-drive robot with the P2-DX limits. Fault options
// drop / corrupt bytes, inject garbage bursts, go mute, vanish and come back, or insist on
// another baud. Single-threaded: the owner calls step() often (every few ms).
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/p2os/receiver.hpp"
#include "hal/p2os/sip.hpp"

namespace hal::sim {
class World;
}

namespace hal::p2os {

struct EmulatorFaults {
    double drop_fraction = 0;        // of robot->host bytes dropped
    double corrupt_fraction = 0;     // of robot->host bytes with bits flipped
    bool faults_on_input = false;    // apply drop / corrupt to host->robot bytes as well
    Micros garbage_period_us = 0;    // every so often a burst of random bytes (0: never)
    std::size_t garbage_bytes = 32;
    bool mute = false;               // stop answering: nothing sent (commands still obeyed)
    bool deaf = false;               // input is read and thrown away
    int expect_baud = 0;             // the robot's baud; a host at another speed sees garbage
    std::uint32_t seed = 12345;
};

struct EmulatorConfig {
    char name[32] = "emu-p2dx";
    Micros sip_period_us = 100'000;
    Micros watchdog_us = 2'000'000;
    double max_trans_mm_s = 750, max_rot_deg_s = 100;  // MobileSim P2-DX values
    double accel_mm_s2 = 300, decel_mm_s2 = 600, rot_accel_deg_s2 = 100;
    int sonar_count = 16;            // readings per SIP while sonar is on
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
    std::uint64_t tcp_clients = 0;
};

enum class EmuLink : std::uint8_t { waiting, synced1, synced2, identified, connected };

class PioneerEmulator {
public:
    explicit PioneerEmulator(const EmulatorConfig& cfg = EmulatorConfig{});
    ~PioneerEmulator();
    PioneerEmulator(const PioneerEmulator&) = delete;
    PioneerEmulator& operator=(const PioneerEmulator&) = delete;

    // Creates the pty; slave_path() names it. link_path (optional) is a symlink kept pointing at
    // the current slave, so a host can reopen the same path after vanish() / come_back().
    bool open_pty(const char* link_path = nullptr);
    // Listens on 127.0.0.1:port for one client at a time.
    bool listen_tcp(int port);
    const char* slave_path() const { return slave_path_; }
    const char* error() const { return err_; }

    void step(Micros now_us);

    // Moves the robot in the simulated field instead of the built-in kinematic model: the
    // world's dynamics (accel limits, slip, walls, odometry error) and its encoders' odometry
    // go into the SIPs. The emulator keeps its own P2OS watchdog, so give the world a long
    // watchdog and no command latency (the serial line is the latency). Not owned.
    void attach_world(hal::sim::World* world) { world_ = world; }

    // Fault: the device disappears (pty closed, link removed) and returns on a new pty. The
    // robot keeps its state, as when a USB adapter is pulled out and plugged back in.
    void vanish();
    bool come_back();
    bool present() const { return master_ >= 0; }

    EmulatorFaults& faults() { return faults_; }
    const EmulatorCounters& counters() const { return counters_; }
    const RxCounters& rx_counters() const { return rx_.counters(); }
    const EmulatorPose& pose() const { return pose_; }
    EmuLink link() const { return link_; }
    bool motors_enabled() const { return motors_enabled_; }
    bool sonar_on() const { return sonar_on_; }
    bool watchdog_tripped() const { return watchdog_tripped_; }
    double trans_setpoint_mm_s() const { return set_trans_; }
    double rot_setpoint_deg_s() const { return set_rot_; }
    Micros last_command_us() const { return last_cmd_us_; }
    // Time the last motion command that set both speeds to zero arrived (-1: never).
    Micros last_zero_command_us() const { return last_zero_us_; }
    // The last kHistory command numbers received while connected or syncing, oldest first.
    static constexpr std::size_t kHistory = 64;
    std::size_t history(std::uint8_t* out, std::size_t cap) const;

private:
    void handle(const PacketView& p, Micros now_us);
    // Both return true when every byte left unaltered.
    bool send_packet(const std::uint8_t* body, std::size_t n);
    bool write_out(const std::uint8_t* bytes, std::size_t n);
    void read_fd(int fd, Receiver& rx, Micros now_us, bool is_tcp);
    void move(Micros now_us);
    void send_sip();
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
    EmuLink link_ = EmuLink::waiting;
    bool motors_enabled_ = false, sonar_on_ = false, watchdog_tripped_ = false;
    double set_trans_ = 0, set_rot_ = 0;
    double max_trans_, max_rot_;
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

}  // namespace hal::p2os
