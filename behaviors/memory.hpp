// The memory module of thesis section 3.3: the last direction (left / right / centred) in which
// the ball and the goal were seen, and when; plus the ball-in-gripper state. Every behaviour
// reads it; only the controller writes it, once per percept.
#pragma once
#include <cstdint>

#include "vision/percept.hpp"

namespace behaviors {

// What the memory module reads: INI section [behaviors.memory].
struct MemoryConfig {
    float centre_band_deg = 6.0f;      // |bearing| <= this: the object is remembered as centred
    std::int64_t forget_us = 0;        // a side older than this becomes unknown; 0 = never

    // ---- ball in the gripper: the camera is the only sensor, so "held" is read from the image
    // (ball_in_gripper() below). With the default CameraModel (lens 30 cm up, 15 cm ahead of the
    // axle, tilt -25 deg) a 19 cm ball in the sim's fork pocket (centre 36.5 cm ahead of the
    // axle) is a blob of ~1440 px, rows 30..59, columns 9..70; 2 cm further out its top is row
    // 27, 8 cm out row 21 with about the same area, so the top row is what tells "held" from
    // "nearly there" (docs/behaviors.md has the table). Tune these in simulation. ----
    std::int64_t grip_min_area_px = 800;     // at least this (half the held blob: prongs may hide some)
    std::int64_t grip_min_top_row_px = 28;   // top of the blob at or below this row: within ~1.5 cm
    std::int64_t grip_bottom_margin_px = 2;  // bounding box reaches within this of the last row
    float grip_max_offset_px = 8.0f;         // centroid within this of the image's middle column
    std::int64_t grip_hold_us = 400000;      // ball out of view: still held this long after the
                                             // last in-gripper sighting (a frame can miss it)
};

enum class Side : std::uint8_t { unknown, left, centre, right };
const char* side_name(Side s);

// Side of a bearing (+ = left) with a centre band of +-centre_band_deg.
Side side_of(float bearing_deg, float centre_band_deg);

struct Sighting {
    Side side = Side::unknown;     // where it was last seen
    Side lateral = Side::unknown;  // the last left/right side (a centred sighting keeps it)
    bool seen_now = false;         // seen in the newest percept
    std::int64_t last_seen_us = -1;  // cycle time of the last sighting; -1 = never
    float bearing_deg = 0;         // at the last sighting
    float distance_cm = 0;

    // Microseconds since the last sighting; -1 when never seen.
    std::int64_t age_us(std::int64_t now_us) const { return last_seen_us < 0 ? -1 : now_us - last_seen_us; }
};

// The one place that decides from the image whether the ball sits in the gripper: seen, large,
// reaching the bottom rows and horizontally centred (thresholds in MemoryConfig::grip_*).
bool ball_in_gripper(const vision::ObjectObservation& ball, const MemoryConfig& cfg);

// The last wall line seen: its tilt in the image and how low it reaches. The line is the band
// along the bottom of the walls; facing a wall square it is level, and its tilt grows with the
// angle between the robot's heading and the wall's normal (sign: + = the wall's left end is
// nearer, i.e. the robot must turn left to face it square).
struct WallSighting {
    bool seen_now = false;
    std::int64_t last_seen_us = -1;
    float tilt_deg = 0;      // line orientation folded into [-90, 90) deg (+ = counter-clockwise)
    float bottom_row = 0;    // lowest image row of the line region
    bool bearing_known = false;  // the line region's centroid was measured with the last sighting
    float bearing_deg = 0;       // ...its bearing (+ = left): a wall's near end pulls it to its side
};

struct Memory {
    Sighting ball;
    Sighting goal;
    WallSighting wall;
    bool ball_held = false;
    std::int64_t held_since_us = -1;
    std::int64_t held_last_us = -1;  // last cycle ball_in_gripper() was true

    void update(const vision::Percept& p, std::int64_t now_us, const MemoryConfig& cfg);
    // A shot releases the ball: forget the held state at once rather than after grip_hold_us.
    void release();
};

}  // namespace behaviors
