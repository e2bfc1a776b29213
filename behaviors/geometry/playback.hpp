// The robot's pose from odometry, and commands played forward from it with the base's limits
// against the walls known: the clearance of the robot's outline along the way.
#pragma once
#include <cstdint>

#include "behaviors/geometry/config.hpp"
#include "behaviors/geometry/wall_map.hpp"

namespace behaviors {

// The base's odometry as the behaviours need it (the caller converts from its HAL type).
struct Odometry {
    bool valid = false;
    std::int64_t t_us = 0;   // time of the report
    float x_cm = 0, y_cm = 0, th_rad = 0;
};

// Footprint points checked: all, or without the fork tips (a ball about to be taken).
constexpr unsigned kAllPoints = 0x3fu, kNoTips = 0x33u;

// The newest odometry report and the velocity from the last two.
class Track {
public:
    void reset();
    // Takes a report; returns true when it starts over (the first report, or one from before the
    // last: a restarted base), so what was kept in the odometry frame must go.
    bool update(const Odometry& odo);
    bool valid() const { return odo_.valid; }
    // The pose played forward to t_us with the velocity odometry shows (a stale report not far).
    Pose2f pose_at(std::int64_t t_us) const;
    float v_cm_s() const { return v_cm_s_; }
    float w_rad_s() const { return w_rad_s_; }

private:
    Odometry odo_;
    float v_cm_s_ = 0, w_rad_s_ = 0;
};

// Commands played forward from the track's pose against the wall map.
class Playback {
public:
    Playback(const GeometryConfig& cfg, const Footprint& fp, const Track& track, const WallMap& map)
        : cfg_(cfg), fp_(fp), track_(track), map_(map) {}
    // One dt of the base: the speeds (cm/s, rad/s) toward the targets within its acceleration
    // limits, then the pose at the midpoint heading.
    void advance(Pose2f& q, float& v, float& w, float vt, float wt, float dt) const;
    // Smallest clearance over the command played for guard_horizon_us from now.
    float command_clearance(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, bool tips) const;
    // The outline's clearance to the known walls now (tips: the fork tips count).
    float clearance_now(std::int64_t now_us, bool tips) const;
    // Played forward it comes within guard_margin_cm, and closer than now.
    bool command_unsafe(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, float clear_now,
                        bool tips) const;
    // Smallest clearance while the command runs for safety_hold_us and the base then brakes to a
    // stop (given up, the result below it, once it falls below stop_below).
    float braking_clearance(float trans_mm_s, float rot_deg_s, std::int64_t now_us, unsigned mask,
                            float stop_below = -1e9f) const;
    const WallMap& map() const { return map_; }
    const Track& track() const { return track_; }
    const Footprint& footprint() const { return fp_; }

private:
    const GeometryConfig& cfg_;
    const Footprint& fp_;
    const Track& track_;
    const WallMap& map_;
};

}  // namespace behaviors
