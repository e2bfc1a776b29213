// Every speed, threshold and duration the behaviours use, with documented defaults (Pioneer 2-DX
// limits: 750 mm/s, about 100 deg/s); firmware/config.cpp maps the [behaviors] INI keys onto it.
#pragma once
#include <cstdint>
#include <string>

#include "behaviors/wall_map.hpp"

namespace behaviors {

struct BehaviorConfig {
    // ---- output limits (every command is clamped to these) ----
    float max_trans_mm_s = 750.0f;     // Pioneer 2-DX top speed (MobileSim: 0.75 m/s)
    float max_rot_deg_s = 100.0f;      // about 1.74 rad/s, the base's limit

    // ---- memory ----
    float centre_band_deg = 6.0f;      // |bearing| <= this: the object is remembered as centred
    std::int64_t forget_us = 0;        // a side older than this becomes unknown; 0 = never
    std::int64_t seed = 1;             // random turn side when no side was ever seen

    // ---- ball in the gripper: the camera is the only sensor, so "held" is read from the image
    // (ball_in_gripper() in memory.hpp). With the default CameraModel (lens 30 cm up, 15 cm ahead
    // of the axle, tilt -25 deg) a 19 cm ball in the sim's fork pocket (centre 36.5 cm ahead of
    // the axle) is a blob of ~1440 px, rows 30..59, columns 9..70; 2 cm further out its top is
    // row 27, 8 cm out row 21 with about the same area, so the top row is what tells "held" from
    // "nearly there" (docs/behaviors.md has the table). Tune these in simulation. ----
    std::int64_t grip_min_area_px = 800;     // at least this (half the held blob: prongs may hide some)
    std::int64_t grip_min_top_row_px = 28;   // top of the blob at or below this row: within ~1.5 cm
    std::int64_t grip_bottom_margin_px = 2;  // bounding box reaches within this of the last row
    float grip_max_offset_px = 8.0f;         // centroid within this of the image's middle column
    std::int64_t grip_hold_us = 400000;      // ball out of view: still held this long after the
                                             // last in-gripper sighting (a frame can miss it)

    // ---- finding ball / finding goal: turn on the spot toward the remembered side ----
    float ball_search_rot_deg_s = 50.0f;
    float goal_search_rot_deg_s = 30.0f;   // slower: the ball is only held by a fixed gripper
    // A search that has turned a whole circle (plus search_wander_margin_us) without the target
    // in view drives straight on for search_wander_us, then turns again: from a wall or a far
    // corner the target can be out of the camera's range, or a wall cuts the turn short. The
    // avoid layer still stops the straight leg at a wall. search_wander_us = 0: turn only.
    std::int64_t search_wander_us = 1500000;
    std::int64_t search_wander_margin_us = 1000000;
    float search_wander_mm_s = 250.0f;

    // ---- approaching ball: centre it and drive onto it ----
    float approach_max_mm_s = 400.0f;      // far from the ball
    float approach_min_mm_s = 100.0f;      // at the ball (keeps pushing it into the gripper)
    float approach_slow_cm = 80.0f;        // below this distance the speed ramps down to min
    float approach_gain_deg_s_per_deg = 2.0f;  // turn rate per degree of bearing
    float approach_max_rot_deg_s = 60.0f;
    float approach_turn_only_deg = 20.0f;  // |bearing| beyond this: turn on the spot first

    // A ball at a wall can only be caught with the robot nearly square to that wall: the fork's
    // flared tips reach 4.5 cm beyond the ball's centre and 16.5 cm to the side, so coming in
    // more than ~18 deg off the wall's normal a tip meets the wall first. When the wall line's
    // lowest row is within wall_ball_rows of the ball's top row (the ball is at that wall) and the
    // ball is wall_square_min_cm..wall_square_max_cm away, the approach aims off the ball toward
    // the wall's normal through it (a pursuit of a point in front of the ball): the robot's angle
    // to the normal is read from the line's tilt, about tilt * (distance + 10 cm) / 11 cm for the
    // default camera (a band 10 cm below the lens; measured in the simulator), and the aim is
    // wall_square_gain times that, at most wall_square_max_deg (the ball stays in view;
    // larger aims lost more balls than they caught).
    // 0 = aim at the ball (the thesis).
    // Measured (--random 300, seeds 7 / 11 / 3, thesis): gain 1, at most 12 deg, from 45 cm out.
    float wall_square_gain = 1.0f;
    float wall_square_max_deg = 12.0f;
    float wall_square_min_cm = 45.0f;
    float wall_square_max_cm = 100.0f;
    float wall_ball_rows = 4.0f;
    float wall_tilt_scale_cm = 11.0f;

    // ---- approaching goal: turn with the ball until the goal is centred ----
    float goal_centred_deg = 4.0f;         // |goal bearing| <= this: centred, shoot
    float goal_gain_deg_s_per_deg = 1.5f;
    float goal_max_rot_deg_s = 30.0f;
    float goal_min_rot_deg_s = 8.0f;       // below this the base barely turns (deadband)
    float goal_creep_mm_s = 50.0f;         // forward while turning, keeps the ball in the gripper

    // ---- shooting: an abrupt speed increase for a set time, then a stop ----
    // The base ramps up at ~300 mm/s^2 and brakes at ~600 mm/s^2, more than a fixed fork holds,
    // so the stop can release the ball at the robot's speed. shot_release_fraction > 0 ends the
    // kick early, once the goal looks that fraction of its starting distance away (0.6: ball in
    // for goals >= ~45 cm with the robot short of the wall, by kinematics); 0 kicks for the whole
    // time, pushing the ball in. In today's hal/sim a braking release is recaptured at once, so
    // 0 scores more there (docs/behaviors.md, "In the simulator").
    float short_shot_max_goal_cm = 65.0f;  // goal at most this far: short shot (thesis 3.3.1)
    float short_shot_mm_s = 600.0f;
    std::int64_t short_shot_us = 1400000;  // longest kick
    float long_shot_mm_s = 750.0f;
    std::int64_t long_shot_us = 2400000;
    float shot_release_fraction = 0.0f;    // 0: always kick for the whole kick time (see docs)
    std::int64_t shot_brake_us = 800000;   // stop phase after the kick, still "shooting"
    float shot_brake_mm_s = -150.0f;       // commanded in the stop phase: back away from the ball

    // ---- carrying the ball: a fixed gripper loses it when the robot brakes hard ----
    float hold_decel_mm_s2 = 300.0f;       // with the ball held, commanded speed falls no faster
    // With the ball held, no behaviour (the avoid manoeuvre included) turns faster than this:
    // the base stops a turn at ~1.74 rad/s^2, which at the pocket (36.5 cm out) is more than the
    // fork's lip holds once the pocket moves faster than ~25 cm/s (~39 deg/s).
    float hold_max_rot_deg_s = 35.0f;

    // ---- avoiding: when the tree says collision, back off then turn, for set times ----
    std::string avoid_collision_label = "1";  // the tree's class meaning "collision" (Fig. 4.1)
    float avoid_back_mm_s = 200.0f;            // reversing speed (commanded negative)
    std::int64_t avoid_back_us = 1200000;      // ~20 cm at the base's 300 mm/s^2
    float avoid_turn_deg_s = 60.0f;
    std::int64_t avoid_turn_us = 900000;
    float avoid_line_side_deg = 8.0f;  // line centroid beyond this bearing: turn away from it
    // Tried first: the line band's inner circle (its thickest part, the nearest wall) more than
    // this many pixels off the middle column: turn away from that side (ball not held). 0 = off:
    // with 8, --random 300 --seed 7 avoided 440/557 wall situations (264/382 without) but scored
    // 250 goals (268 without); docs/experiments.md.
    float avoid_near_side_px = 0.0f;
    // The tree's label means "driving straight on meets a wall within ~22 cm". With this > 0 a
    // collision answer only starts the manoeuvre when the level below commands at least this
    // forward speed (or a shot is due): turning on the spot is left to the stall rules. 0 = the
    // thesis: a collision answer always overrides.
    float avoid_min_forward_mm_s = 100.0f;
    // ...and when the level below turns (slower than that) a collision answer only backs off for
    // this long, still turning the way it was (measured: better than backing straight), and the
    // level below carries on; 0 = it does nothing (the stall rules remain). 0.45 s with the
    // safety filter (0.6 s before it): the longer back-off, keeping the turn, swung the robot into
    // walls it had not seen (docs/experiments.md).
    std::int64_t avoid_turning_back_us = 450000;
    // ...unless the wall line's centroid lies more than avoid_line_side_deg toward the side the
    // turn goes: reversing while turning toward a wall swings the fork tips into it (the rear and
    // sides are blind). 0 = keep turning anyway (default: 1 and 2 measured, not better for
    // avoiding, docs/experiments.md), 1 = back off straight, 2 = turn the other way.
    int avoid_toward_wall_back = 0;
    // A search that must draw a random side (nothing ever seen of its target) turns away from the
    // side the wall line in view leans to (its centroid beyond avoid_line_side_deg), if it is in
    // view now: a robot started next to a wall sees the corner ahead on that wall's side, and
    // turning toward it on the spot sweeps a fork tip into a wall the camera cannot see.
    // false = a random side (before).
    bool search_away_from_wall = true;
    // Ball first: approaching a ball seen within avoid_ball_ahead_deg of straight ahead and
    // closer than avoid_ball_ahead_cm, the tree is not asked. The ball is between the fork and
    // whatever wall is behind it, so the fork meets the ball first; a ball against a wall would
    // otherwise never be caught (the wall line below it looks like a collision). A fork that
    // does meet the wall is the stall escape's. 0 = always ask the tree (the thesis).
    float avoid_ball_ahead_cm = 90.0f;
    float avoid_ball_ahead_deg = 15.0f;
    // The same manoeuvre when the base reports its wheels stalled (P2OS stall bits) for this
    // long while commanded to move: the fork or a body corner is against a wall the camera
    // cannot see (e.g. turning on the spot next to it). Its turn goes against the blocked one.
    // 0 = ignore stalls (the thesis's camera-only robot).
    std::int64_t stall_escape_after_us = 300000;
    // Camera-only stall sign: commanded to move, yet every object in view (a held ball aside)
    // stays put in the image, frame after frame, for this long: same escape. 0 = off.
    std::int64_t visual_stall_us = 1000000;
    // An escape that drives forward curves toward its turn side at this rate (a radius of about
    // 1.4 m at avoid_back_mm_s): the rear corner of a robot alongside a wall then clears it.
    float avoid_arc_deg_s = 8.0f;
    // ---- wall guard (on; false = the tree and stall rules alone): the walls seen so far
    // (WallMap, kept in the odometry frame) checked against turns before they go out. A
    // camera-only robot cannot see the walls beside it, but it saw most of them on the way there.
    // A search's or avoid manoeuvre's turn (driving forward no faster than guard_forward_mm_s) is
    // played forward over guard_horizon_us with the base's acceleration limits from the velocity
    // odometry shows; if a bumper corner, fork tip or rear corner would come within
    // guard_margin_cm of a known wall, closer than now, and turning the other way keeps clear (or,
    // ball not held, clearer), it is turned the other way for guard_hold_us. Needs odometry
    // (step()'s Odometry argument); it also enables the way round (via_*, below). Measured
    // (--random 1000 x 3 seeds): avoided 72% -> 90.3% of wall situations, goals 97.8 -> 98.2%
    // (docs/experiments.md). ----
    bool wall_guard = true;
    float guard_margin_cm = 2.0f;
    std::int64_t guard_horizon_us = 1500000;
    std::int64_t guard_hold_us = 500000;
    std::int64_t guard_commit_us = 0;  // a flipped turn is not flipped back for this long (0: off)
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
    // ---- the safety filter, the last word (on with the wall guard): whatever wins but a shot,
    // its command is played safety_hold_us (two cycles) and then braked to a stop with the base's
    // limits; if on that path the outline (fork tips excepted near a ball about to be taken)
    // would come within safety_margin_cm of a known wall (seen or inferred), the command goes out
    // changed: the nearest (|dv|/100 mm/s + |dw|/30 deg/s, standing still late) of 41 speeds and
    // turns (the wanted ones, half, none, +-safety_back_mm_s and half, reversed, +-safety_turn_deg_s)
    // that keeps clear, or the clearest when none does. Inside the margin a command may come
    // safety_creep_cm closer a cycle down to safety_floor_cm, below that none closer than now.
    // Measured (--random 1000 x 3 seeds, against the guard alone): avoided 90.3% -> 97.8% of wall
    // situations, goals 98.2 -> 98.8%; 98.2% and 98.5% with the 0.45 s turning back-off
    // (docs/experiments.md). ----
    bool safety_filter = true;
    // The goal mouth is open: where the goal's bearing meets a known wall, that wall has an
    // opening of goal_mouth_half_cm each side (the field's 60 cm mouth less 5 cm each side for
    // the error of the bearing); 0 = every wall is solid.
    float goal_mouth_half_cm = 25.0f;
    // The field's size (a rectangle, the goal mouth in the middle of an end wall): the walls not
    // seen yet follow from those seen (WallMap::infer_field), field_slack_cm farther out than
    // they follow. 0 = not known: only walls seen count.
    float field_length_cm = 180.0f;
    float field_width_cm = 120.0f;
    float field_slack_cm = 2.0f;
    float safety_margin_cm = 6.0f;
    float safety_creep_cm = 0.5f;   // inside the margin: this much closer a cycle is allowed...
    float safety_floor_cm = 2.5f;   // ...down to this
    std::int64_t safety_hold_us = 120000;
    float safety_back_mm_s = 150.0f;
    float safety_turn_deg_s = 40.0f;
    // A ball near a known wall (its centre within via_wall_cm), seen via_min_cm..via_max_cm away
    // with the robot more than via_angle_deg off square to that wall: the body cannot reach it
    // without a bumper corner meeting the wall (the ball 15 cm from the wall leaves no room beside
    // it for a 38 cm body). The approach then first drives to the point via_out_cm out from the
    // ball along the wall's normal, turns to face the ball, and hands over to the normal approach.
    // A ball in a corner (a second wall within via_wall_cm + 20 cm) is approached along the
    // corner's bisector instead (via_corner_angle_deg). Not when that point lies within
    // via_clear_cm of a wall; given up after via_timeout_us or when the ball moves.
    // Needs the wall map (wall_guard). via_out_cm = 0: off.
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

    float visual_stall_px = 1.0f;          // centroid moves no more than this per frame
    float visual_stall_area_frac = 0.03f;  // area changes no more than this fraction per frame
};

}  // namespace behaviors
