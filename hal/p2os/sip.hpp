// Standard SIP (server information packet, types 0x32/0x33) parsing and odometry unwrapping
// (15-bit x/y counters that wrap mod 32768), plus the SYNC2 identity reply.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hal::p2os {

// Pioneer 2-DX conversion factors (ARIA params/p2dx.p).
struct P2dxParams {
    double dist_conv = 0.84;        // mm per xpos/ypos unit
    double angle_conv = 0.001534;   // rad per theta unit (4096 per turn)
    double vel_conv = 1.0;          // mm/s per velocity unit
    double range_conv = 0.268;      // mm per sonar range unit
    std::int32_t vel2_divisor = 20; // mm/s per VEL2 unit
};

constexpr std::size_t kMaxSonars = 32;

struct Sip {
    std::uint8_t type = 0;
    std::uint16_t xpos = 0, ypos = 0;  // 15-bit raw counters
    std::int16_t theta = 0;            // raw units
    std::int16_t left_vel = 0, right_vel = 0;
    std::uint8_t battery_dv = 0;       // 0.1 V
    // Optional tail: a SIP may end early; has_* say what was present.
    bool has_stall = false;
    std::uint16_t stall_bumpers = 0;
    bool has_control = false;
    std::int16_t control = 0;
    bool has_flags = false;
    std::uint16_t flags = 0;
    bool has_compass = false;
    std::uint8_t compass = 0;
    std::uint8_t sonar_count = 0;      // readings stored in sonar_*
    std::uint8_t sonar_number[kMaxSonars] = {};
    std::uint16_t sonar_range[kMaxSonars] = {};
    bool has_timer = false;            // timer, analog, digin, digout
    std::uint16_t timer = 0;
    std::uint8_t analog = 0, digin = 0, digout = 0;

    bool left_stall() const { return stall_bumpers & 0x0001; }
    bool right_stall() const { return stall_bumpers & 0x0100; }
    std::uint8_t rear_bumpers() const { return (stall_bumpers >> 1) & 0x1F; }
    std::uint8_t front_bumpers() const { return (stall_bumpers >> 9) & 0x1F; }
    bool motors_enabled() const { return flags & 0x0001; }
};

enum class SipStatus : std::uint8_t {
    ok,
    not_sip,      // type byte is not 0x32 / 0x33
    too_short,    // ends before the battery byte
    too_many_sonars,  // sonar count above kMaxSonars
};
const char* sip_status_name(SipStatus s);

// body = packet body as delivered by the Receiver (type byte first, checksum stripped).
SipStatus parse_sip(const std::uint8_t* body, std::size_t n, Sip& out);

// Encodes a SIP body (robot side, for the emulator) into body; returns its length or 0 when cap
// is too small. Writes the full standard layout with sip.sonar_count readings.
std::size_t encode_sip_body(const Sip& sip, std::uint8_t* body, std::size_t cap);

// Accumulates the wrapping 15-bit counters into unwrapped millimetres. A step of up to
// +-16383 units (13.7 m) between two SIPs is taken as the short way round.
class OdometryUnwrapper {
public:
    void update(std::uint16_t xpos, std::uint16_t ypos, double dist_conv);
    // Next update() only sets the baseline and keeps the accumulated position.
    void rebase() { have_last_ = false; }
    // Forgets the track: the next update() takes the counters as the position.
    void reset() {
        x_mm_ = y_mm_ = 0;
        have_last_ = false;
        fresh_ = true;
    }
    double x_mm() const { return x_mm_; }
    double y_mm() const { return y_mm_; }
    static std::int32_t delta15(std::uint16_t now, std::uint16_t last);

private:
    bool have_last_ = false;
    bool fresh_ = true;
    std::uint16_t last_x_ = 0, last_y_ = 0;
    double x_mm_ = 0, y_mm_ = 0;
};

// Heading in (-pi, pi] from the raw theta.
double theta_rad(std::int16_t theta_units, double angle_conv);

// SYNC2 reply: three NUL-terminated strings. Copies each (truncated to cap-1) and returns true
// when all three were present.
struct RobotIdentity {
    char name[32] = {};
    char robot_class[32] = {};
    char subclass[32] = {};
};
bool parse_identity(const std::uint8_t* body, std::size_t n, RobotIdentity& out);

}  // namespace hal::p2os
