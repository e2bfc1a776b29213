// The way round a ball at a wall: with the robot too far off square to that wall to reach the
// ball without a bumper corner meeting it, the approach first drives to a point out from the
// ball along the wall's normal (a corner's bisector), turns to face the ball, and hands over to
// the normal approach (WayRoundConfig in geometry/config.hpp).
#pragma once
#include <cstdint>

#include "behaviors/geometry/playback.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

// Where the approach steers while a way round is on.
struct Waypoint {
    float bearing_deg = 0;  // + = left
    float distance_cm = 0;
    bool drive = false;     // phase 0: drive to the point; else turn to face the ball
    float max_mm_s = 0;
};

enum class WayRoundVet : std::uint8_t { keep, back_off, gave_up };

class WayRound {
public:
    void reset();
    // Starts, advances or gives up the way round from this percept. on: the layer runs (wall
    // guard on, odometry valid); avoid_running: the avoid layer stepped in (face the ball now).
    void update(const Playback& pb, const GeometryConfig& cfg, bool on, const vision::Percept& p, bool ball_held,
                bool avoid_running, std::int64_t now_us);
    bool active() const { return active_; }
    int phase() const { return phase_; }
    Waypoint waypoint(const Playback& pb, const GeometryConfig& cfg, std::int64_t now_us) const;
    // The approach's command toward the waypoint, checked: a way round that would itself bring
    // the outline to a wall (turning on the spot right beside one) backs straight off
    // (via_back_off, at back_mm_s) or is given up (the plain approach is no worse).
    WayRoundVet vet(const Playback& pb, const GeometryConfig& cfg, const vision::Percept& p, std::int64_t now_us,
                    float back_mm_s, MotionCommand& out);

private:
    bool active_ = false;
    int phase_ = 0;
    std::int64_t since_us_ = -1;
    std::int64_t done_us_ = -1;  // last hand-over to the normal approach
    float x_ = 0, y_ = 0, ball_x_ = 0, ball_y_ = 0;  // odometry frame, cm
};

}  // namespace behaviors
