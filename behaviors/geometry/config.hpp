// What the geometric layer reads: the robot's outline and the base's limits, the field, the wall
// map, the wall guard, the safety filter and the way round a ball at a wall. INI sections
// [behaviors.geometry], [behaviors.geometry.wall_map], [behaviors.geometry.guard],
// [behaviors.geometry.safety] and [behaviors.geometry.way_round] (firmware/config.cpp).
#pragma once
#include <cstdint>

#include "behaviors/geometry/wall_map.hpp"

namespace behaviors {

// ---- wall guard: the walls seen so far (WallMap, kept in the odometry frame) checked against
// turns before they go out. A camera-only robot cannot see the walls beside it, but it saw most
// of them on the way there. A search's or avoid manoeuvre's turn (driving forward no faster than
// guard_forward_mm_s) is played forward over guard_horizon_us with the base's acceleration
// limits from the velocity odometry shows; if a bumper corner, fork tip or rear corner would come
// within guard_margin_cm of a known wall, closer than now, and turning the other way keeps clear
// (or, ball not held, clearer), it is turned the other way for guard_hold_us. Measured
// (--random 1000 x 3 seeds): avoided 72% -> 90.3% of wall situations, goals 97.8 -> 98.2%
// (docs/experiments.md). ----
struct GuardConfig {
    float guard_margin_cm = 2.0f;
    std::int64_t guard_horizon_us = 1500000;
    std::int64_t guard_hold_us = 500000;
    // A flipped turn is not flipped back for this long (0: off): two unsafe ways flipped in turn
    // dither, a held ball's goal search near an end wall for good. 1.5 s measured (with the
    // safety filter and the prediction) better than 0 (docs/experiments.md); 2 s before the
    // safety filter was worse.
    std::int64_t guard_commit_us = 1500000;
    float guard_forward_mm_s = 60.0f;
    // What it checks: searches (0 none, 1 only those that never saw their target, 2 all) and the
    // avoid layer's own manoeuvres (back-offs that keep turning, escapes, turns).
    int guard_searches = 2;
    bool guard_manoeuvres = true;
    // Turns within guard_skip_ball_us of seeing the ball closer than guard_skip_ball_cm are not
    // checked (0 = always checked).
    float guard_skip_ball_cm = 50.0f;
    std::int64_t guard_skip_ball_us = 1000000;
    // A ball this close (vision's distance, from the camera's foot point: 50 cm is ~28 cm from the
    // fork pocket) and within guard_ball_deg of straight ahead lets the fork tips (not the bumper)
    // reach the wall: a ball against a wall or in a corner cannot be taken otherwise.
    float guard_ball_cm = 50.0f;
    float guard_ball_deg = 20.0f;
};

// ---- the safety filter, the last word (on with the wall guard): whatever wins but a shot, its
// command is played safety_hold_us (two cycles) and then braked to a stop with the base's limits;
// if on that path the outline (fork tips excepted near a ball about to be taken) would come
// within safety_margin_cm of a known wall (seen or inferred), the command goes out changed: the
// nearest (|dv|/100 mm/s + |dw|/30 deg/s, standing still late) of 41 speeds and turns (the wanted
// ones, half, none, +-safety_back_mm_s and half, reversed, +-safety_turn_deg_s) that keeps clear,
// or the clearest when none does. Inside the margin a command may come safety_creep_cm closer a
// cycle down to safety_floor_cm, below that none closer than now. Measured (--random 1000 x 3
// seeds, against the guard alone): avoided 90.3% -> 97.8% of wall situations, goals 98.2 ->
// 98.8%; 98.2% and 98.5% with the 0.45 s turning back-off (docs/experiments.md). ----
struct SafetyConfig {
    bool safety_filter = true;
    float safety_margin_cm = 6.0f;
    float safety_creep_cm = 0.5f;   // inside the margin: this much closer a cycle is allowed...
    float safety_floor_cm = 2.5f;   // ...down to this
    std::int64_t safety_hold_us = 120000;
    float safety_back_mm_s = 150.0f;
    float safety_turn_deg_s = 40.0f;
    // Until a corner is known (WallMap::corner_known: two walls at an angle, seen or inferred)
    // no command turns faster than this (0 = off). Before that the walls beside and behind the
    // robot are unknown: a robot started 30 cm from its own end wall facing a side wall (robot
    // cells 7-9) sweeps a bumper corner or fork tip into that end wall when it turns toward it on
    // the spot, and at 50 deg/s the wall comes into view too late to stop (12 deg of braking at
    // the base's 100 deg/s^2); slower, the filter stops the turn in time (docs/experiments.md).
    float safety_unplaced_rot_deg_s = 30.0f;
};

// ---- the way round: a ball near a known wall (its centre within via_wall_cm), seen
// via_min_cm..via_max_cm away with the robot more than via_angle_deg off square to that wall: the
// body cannot reach it without a bumper corner meeting the wall (the ball 15 cm from the wall
// leaves no room beside it for a 38 cm body). The approach then first drives to the point
// via_out_cm out from the ball along the wall's normal, turns to face the ball, and hands over to
// the normal approach. A ball in a corner (a second wall within via_wall_cm + 20 cm) is
// approached along the corner's bisector instead (via_corner_angle_deg). Not when that point lies
// within via_clear_cm of a wall; given up after via_timeout_us or when the ball moves. Needs the
// wall map (wall_guard). via_out_cm = 0: off. ----
struct WayRoundConfig {
    float via_out_cm = 50.0f;
    float via_wall_cm = 30.0f;
    float via_angle_deg = 35.0f;
    float via_corner_angle_deg = 10.0f;  // ...off a corner's bisector (0: corners not)
    bool via_back_off = false;  // no room to turn toward the point: back straight off first (else give up)
    float via_min_cm = 40.0f;
    float via_max_cm = 160.0f;
    float via_clear_cm = 30.0f;
    float via_reach_cm = 10.0f;
    float via_speed_mm_s = 300.0f;
    std::int64_t via_timeout_us = 8000000;
};

struct GeometryConfig {
    // The whole layer on (false = the tree and stall rules alone). Needs odometry (step()'s
    // Odometry argument); it also enables the way round.
    bool wall_guard = true;
    // The goal mouth is open: where the goal's bearing meets a known wall, that wall has an
    // opening of goal_mouth_half_cm each side (the field's 60 cm mouth less 5 cm each side for
    // the error of the bearing); 0 = every wall is solid.
    float goal_mouth_half_cm = 25.0f;
    // The mouth is open to the bumper and the fork only: the rear corners count it as wall (no
    // play backs into the goal; a robot there jams sideways between the posts).
    bool goal_mouth_rear_solid = true;
    // The field's size (a rectangle, the goal mouth in the middle of an end wall): the walls not
    // seen yet follow from those seen (WallMap::infer_field), field_slack_cm farther out than
    // they follow. 0 = not known: only walls seen count.
    float field_length_cm = 180.0f;
    float field_width_cm = 120.0f;
    float field_slack_cm = 2.0f;
    // The field also from where the goal is seen (WallMap::set_goal_point), with no wall behind
    // it needed: the point goal_range_beyond_cm short of vision's range along its bearing. Vision
    // ranges the bottom of what it sees inside the goal box: 10 cm beyond the mouth on average at
    // the default camera, sd 7, -5 to +28 cm (docs/behaviors.md); 0 takes the range itself, so
    // the end wall behind is placed at most ~7 cm too far and mostly nearer (measured best of
    // 0, 5, 10: docs/experiments.md). false: only the mouth places the field.
    bool field_from_goal = true;
    float goal_range_beyond_cm = 0.0f;
    float camera_x_cm = 15.0f;         // vision's distances are from this point ahead of the centre of rotation
    // The robot's outline (cm from the centre of rotation, x forward): bumper, fork tips, rear.
    float body_front_cm = 26.0f;       // bumper (Pioneer 2-DX body 44 cm long, centre 4 cm ahead)
    float body_rear_cm = 18.0f;
    float body_half_width_cm = 19.0f;  // 38 cm wide
    float fork_tip_cm = 37.0f;         // tips 11 cm ahead of the bumper
    float fork_tip_half_cm = 14.0f;    // half the distance between the flared tips
    float base_trans_accel_cm_s2 = 30.0f;  // the base's limits, for playing commands forward
    float base_trans_decel_cm_s2 = 60.0f;
    float base_rot_accel_deg_s2 = 100.0f;
    WallMapConfig wall_map;
    GuardConfig guard;
    SafetyConfig safety;
    WayRoundConfig way_round;
};

}  // namespace behaviors
