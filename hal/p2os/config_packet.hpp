// The P2OS configuration packet (type 0x20, the answer to CONFIG #18): the robot's identity,
// absolute caps (*Top), the limits it currently holds the client to (*Max, accelerations as set
// by SETA / SETRA), PID gains, baud state and sonar fit. Encoded by the emulator, parsed by the
// driver. The layout is the prefix a P2OS client reads, up to the firmware version string; a
// parser stops where the packet ends (older firmware sends less) and says how far it got.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hal::p2os {

struct RobotConfigPacket {
    char robot_type[16] = "Pioneer";
    char subtype[16] = "p2dx";
    char serial[16] = "SIM";          // MobileSim answers "SIM": clients tell a simulator by it
    std::uint8_t four_mots = 0;
    std::uint16_t rot_vel_top = 0, trans_vel_top = 0, rot_acc_top = 0, trans_acc_top = 0;
    std::uint16_t pwm_max = 1000;
    char name[32] = "";
    std::uint8_t sip_cycle_ms = 100;
    std::uint8_t host_baud = 0;       // 0 = 9600 1 = 19200 2 = 38400 3 = 57600 4 = 115200
    std::uint8_t aux_baud = 0;
    std::uint16_t has_gripper = 0, front_sonar = 1;
    std::uint8_t rear_sonar = 1;
    std::uint16_t low_battery_dv = 110, rev_count = 16200, watchdog_ms = 2000;
    std::uint8_t normal_mpacs = 0;
    std::uint16_t stall_val = 200, stall_count = 100, joy_vel = 300, joy_rvel = 60;
    std::uint16_t rot_vel_max = 0, trans_vel_max = 0;
    std::uint16_t rot_acc = 0, rot_decel = 0, rot_kp = 40, rot_kv = 20, rot_ki = 0;
    std::uint16_t trans_acc = 0, trans_decel = 0, trans_kp = 40, trans_kv = 20, trans_ki = 0;
    std::uint8_t front_bumps = 5, rear_bumps = 5, charger = 0, sonar_cycle_ms = 40;
    std::uint8_t reset_baud = 2;      // 2: the client may switch speed with HOSTBAUD
    std::uint8_t has_gyro = 0;
    std::int16_t drift_factor = 0;
    std::uint8_t aux2_baud = 0, aux3_baud = 0;
    std::uint16_t ticks_mm = 128, shutdown_volts_dv = 100;
    char firmware_version[16] = "1.M";
    // Parsing: how many of the fields above were present, in order (kConfigFields = all).
    int fields = 0;
};
constexpr int kConfigFields = 48;

// Body (type byte 0x20 first) into out; returns its length, 0 if cap is too small.
std::size_t encode_config_body(const RobotConfigPacket& c, std::uint8_t* out, std::size_t cap);
// Parses a body as far as it goes; false when it is not a config packet or ends before the
// velocity and acceleration limits (fields < 33, through TransDecel: nothing a client can use).
bool parse_config_body(const std::uint8_t* body, std::size_t n, RobotConfigPacket& out);

// HOSTBAUD argument <-> line speed; -1 / 0 for anything else.
int hostbaud_code(int baud);
int hostbaud_speed(int code);

}  // namespace hal::p2os
