// Robot-base interface: the P2OS serial driver, the simulated base and fault wrappers implement it.
#pragma once
#include <cstdint>

#include "hal/clock.hpp"

namespace hal {

// Motion setpoint in the Pioneer's own terms (VEL mm/s, RVEL deg/s, CCW positive).
struct BaseCommand {
    std::int32_t trans_mm_s = 0;
    std::int32_t rot_deg_s = 0;
};

struct BaseState {
    Micros t_us = 0;             // time of the newest report (SIP) used
    double x_mm = 0, y_mm = 0;   // odometry, unwrapped
    double theta_rad = 0;        // odometry heading, CCW
    std::int32_t left_mm_s = 0, right_mm_s = 0;
    bool left_stall = false, right_stall = false;
    std::uint8_t front_bumpers = 0, rear_bumpers = 0;
    float battery_v = 0;
    bool motors_enabled = false;
    bool link_ok = false;
    // Sonar (P2OS SIP, off unless configured): the latest range of transducer i in mm (0: none
    // yet); bit i of sonar_fresh: read in the newest report.
    static constexpr int kSonars = 16;
    std::uint16_t sonar_mm[kSonars] = {};
    std::uint32_t sonar_fresh = 0;
};

enum class BaseStatus : std::uint8_t { ok, link_down, fault };
const char* base_status_name(BaseStatus s);

class RobotBase {
public:
    virtual ~RobotBase() = default;
    // Sends (or queues for this cycle) the setpoint.
    virtual BaseStatus command(const BaseCommand& cmd, Micros now_us) = 0;
    // Reads what the base reported up to now_us.
    virtual BaseStatus poll(BaseState& out, Micros now_us) = 0;
    // Safe state: motors to zero now. Must be callable at any time, from any state.
    virtual void stop(Micros now_us) = 0;
};

}  // namespace hal
