// Simulated base: unit conversion (mm/s, deg/s <-> cm/s, rad/s), clamping and report sampling.
#include "hal/sim/sim_base.hpp"

#include <algorithm>
#include <cmath>

namespace hal::sim {

SimBase::SimBase(World& world, const BaseSimConfig& cfg) : world_(world), cfg_(cfg) {}

BaseStatus SimBase::command(const BaseCommand& cmd, Micros now_us) {
    world_.advance_to(now_us);
    const std::int32_t v = std::clamp(cmd.trans_mm_s, -cfg_.max_trans_mm_s, cfg_.max_trans_mm_s);
    const std::int32_t w = std::clamp(cmd.rot_deg_s, -cfg_.max_rot_deg_s, cfg_.max_rot_deg_s);
    world_.command(v / 10.0, w * M_PI / 180.0, now_us + world_.config().robot.command_latency_us);
    return BaseStatus::ok;
}

BaseStatus SimBase::poll(BaseState& out, Micros now_us) {
    world_.advance_to(now_us);
    Micros t = now_us;
    if (cfg_.report_period_us > 0) {
        t = now_us / cfg_.report_period_us * cfg_.report_period_us;
        if (now_us < 0 && t != now_us) t -= cfg_.report_period_us;
    }
    const WorldSample& s = world_.sample_at(t);
    out.t_us = s.t_us;
    out.x_mm = s.odom.x_cm * 10.0;
    out.y_mm = s.odom.y_cm * 10.0;
    out.theta_rad = s.odom.theta_rad;
    out.left_mm_s = static_cast<std::int32_t>(std::lround(s.left_cm_s * 10.0));
    out.right_mm_s = static_cast<std::int32_t>(std::lround(s.right_cm_s * 10.0));
    out.left_stall = s.left_stall;
    out.right_stall = s.right_stall;
    out.front_bumpers = out.rear_bumpers = 0;
    out.battery_v = cfg_.battery_v;
    out.motors_enabled = true;
    out.link_ok = true;
    return BaseStatus::ok;
}

void SimBase::stop(Micros now_us) { command(BaseCommand{0, 0}, now_us); }

}  // namespace hal::sim
