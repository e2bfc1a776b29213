// INI configuration: the key table (every setting once, with type, range and help) and the
// reader (firmware/ini_text.hpp) that turns any bad input into "FILE:LINE: message".
#include "firmware/config.hpp"
#include "firmware/config_paths.hpp"

#include "vision/config_text.hpp"

#include "firmware/ini_text.hpp"
#include "util/read_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

namespace fw {
namespace {

enum class Type { i64, i32, u64, f32, f64, boolean, text, choice };

struct Key {
    const char* section;
    const char* name;
    Type type;
    void* (*field)(Config&);
    double min, max;        // numbers: inclusive range
    const char* choices;    // choice: names separated by '|', stored as their index (int32)
    const char* help;
};

#define FIELD(member) [](Config& c) -> void* { return &c.member; }
#define I64(sec, key, member, lo, hi, help) {sec, key, Type::i64, FIELD(member), lo, hi, nullptr, help}
#define I32(sec, key, member, lo, hi, help) {sec, key, Type::i32, FIELD(member), lo, hi, nullptr, help}
#define U64(sec, key, member, lo, hi, help) {sec, key, Type::u64, FIELD(member), lo, hi, nullptr, help}
#define F32(sec, key, member, lo, hi, help) {sec, key, Type::f32, FIELD(member), lo, hi, nullptr, help}
#define F64(sec, key, member, lo, hi, help) {sec, key, Type::f64, FIELD(member), lo, hi, nullptr, help}
#define BOOL(sec, key, member, help) {sec, key, Type::boolean, FIELD(member), 0, 1, nullptr, help}
#define TEXT(sec, key, member, help) {sec, key, Type::text, FIELD(member), 0, 0, nullptr, help}
#define CHOICE(sec, key, member, names, help) {sec, key, Type::choice, FIELD(member), 0, 0, names, help}

const Key kKeys[] = {
    // [loop] the cyclic executive
    I64("loop", "period_us", loop.period_us, 1000, 1000000, "cycle period; 58824 = 17 Hz"),
    I64("loop", "cycles", loop.cycles, 0, 1e12, "cycles to run, 0 = until stopped"),
    BOOL("loop", "realtime", loop.realtime, "true: real monotonic clock; false: simulated clock"),
    I64("loop", "telemetry_every", loop.telemetry_every, 1, 100000, "telemetry stage rate divider"),
    // [camera] frame source and the camera's model and mount
    CHOICE("camera", "source", camera.source, "sim|sim-odometry|v4l2|replay:PATH",
           "frame source: simulated field, field rendered from the real base's odometry, a V4L2 grabber, or recorded frames"),
    TEXT("camera", "device", camera.device, "v4l2: the capture device"),
    I32("camera", "input", camera.input, -1, 63, "v4l2: grabber input index, -1 = leave"),
    CHOICE("camera", "standard", camera.standard, "none|ntsc|pal", "v4l2: TV standard of an analog grabber"),
    I32("camera", "poll_timeout_ms", camera.poll_timeout_ms, 0, 10, "v4l2: longest wait for a frame per cycle"),
    I32("camera", "buffer_count", camera.buffer_count, 2, 8, "v4l2: mmap buffers"),
    I64("camera", "timestamp_offset_us", camera.timestamp_offset_us, -1000000, 1000000,
        "v4l2: added to the driver's frame time"),
    F32("camera", "hfov_deg", camera.model.hfov_deg, 1, 170, "horizontal field of view"),
    F32("camera", "mount_x_cm", camera.model.mount_x_cm, -50, 50, "lens ahead of the rotation centre"),
    F32("camera", "mount_y_cm", camera.model.mount_y_cm, -50, 50, "lens to the left of the centre"),
    F32("camera", "mount_height_cm", camera.model.mount_height_cm, 1, 200, "lens above the floor"),
    F32("camera", "tilt_deg", camera.model.tilt_deg, -90, 45, "tilt, negative = looking down"),
    F32("camera", "pan_deg", camera.model.pan_deg, -100, 100, "pan, positive = to the left"),
    F64("camera", "start_x_cm", camera.start_x_cm, -90, 90, "sim-odometry: robot start in the field, x"),
    F64("camera", "start_y_cm", camera.start_y_cm, -60, 60, "sim-odometry: robot start in the field, y"),
    F64("camera", "start_theta_deg", camera.start_theta_deg, -180, 180, "sim-odometry: start heading, 0 = at the goal"),
    F64("camera", "ball_x_cm", camera.ball_x_cm, -90, 90, "sim-odometry: virtual ball at rest, x"),
    F64("camera", "ball_y_cm", camera.ball_y_cm, -60, 60, "sim-odometry: virtual ball at rest, y"),
    // [robot] the base
    TEXT("robot", "port", robot.port,
         "sim, emulator (real driver, in-process emulator on a pty), none (no base), or the Pioneer's serial device, e.g. /dev/ttyS0"),
    I64("robot", "baud", robot.baud, 9600, 115200, "9600, 19200, 38400, 57600 or 115200"),
    I64("robot", "link_timeout_us", robot.link_timeout_us, 100000, 10000000, "no SIP this long: safe state"),
    BOOL("robot", "use_vel2", robot.use_vel2, "VEL2 wheel speeds instead of VEL + RVEL"),
    I64("robot", "switch_baud", robot.switch_baud, 0, 115200,
        "after CONFIG, HOSTBAUD to this speed if the robot offers it (0 = stay; back to baud if not heard)"),
    CHOICE("robot", "sonar", robot.sonar, "off|front|rear|both", "sonar arrays fired (ranges in the base state)"),
    I64("robot", "stale_timeout_us", robot.stale_timeout_us, 100000, 10000000,
        "link up but reports not advancing (SIP time repeating, odometry frozen while the wheels turn) this long: safe state"),
    // [rt] real-time set-up and the software watchdog (real clock only)
    I32("rt", "priority", rt.priority, 0, 99, "SCHED_FIFO priority; 0 = SCHED_OTHER"),
    I32("rt", "cpu", rt.cpu, -1, 1023, "pin the loop to this CPU; -1 = any"),
    BOOL("rt", "lock_memory", rt.lock_memory, "mlockall: no page faults in the loop"),
    I32("rt", "watchdog_periods", rt.watchdog_periods, 0, 100,
        "no completed cycle for this many periods: the watchdog stops the motors; 0 = off"),
    // [behaviors] the control system: the avoid model, the output stage (limits, carrying the ball), the random side
    TEXT("behaviors", "avoid_model", behaviors.avoid_model, "avoid tree, Weka J48 text format"),
    I64("behaviors", "seed", behaviors.params.seed, 0, 1e15, "random turn side when nothing was seen"),
    F32("behaviors", "max_trans_mm_s", behaviors.params.max_trans_mm_s, 0, 2200, "forward speed limit"),
    F32("behaviors", "max_rot_deg_s", behaviors.params.max_rot_deg_s, 0, 500, "turn rate limit"),
    F32("behaviors", "hold_decel_mm_s2", behaviors.params.hold_decel_mm_s2, 1, 100000,
        "ball held: speed falls no faster than this"),
    F32("behaviors", "hold_max_rot_deg_s", behaviors.params.hold_max_rot_deg_s, 0, 500,
        "ball held: turn rate limit (faster turns throw the ball)"),
    // [behaviors.prediction] ball and goal predicted over the latency
    BOOL("behaviors.prediction", "predict", behaviors.params.prediction.predict,
         "ball and goal moved over the frame's latency by the robot's motion (odometry, else the last command)"),
    // [behaviors.memory] the memory module and the ball-in-gripper decision
    F32("behaviors.memory", "centre_band_deg", behaviors.params.memory.centre_band_deg, 0, 90,
        "memory: |bearing| <= this is centred"),
    I64("behaviors.memory", "forget_us", behaviors.params.memory.forget_us, 0, 1e12,
        "memory: a side older than this is unknown; 0 = never"),
    I64("behaviors.memory", "grip_min_area_px", behaviors.params.memory.grip_min_area_px, 0, 19200,
        "ball in gripper: blob area at least"),
    I64("behaviors.memory", "grip_min_top_row_px", behaviors.params.memory.grip_min_top_row_px, 0, 119,
        "ball in gripper: blob top row at or below"),
    I64("behaviors.memory", "grip_bottom_margin_px", behaviors.params.memory.grip_bottom_margin_px, 0, 119,
        "ball in gripper: blob reaches within this of the last row"),
    F32("behaviors.memory", "grip_max_offset_px", behaviors.params.memory.grip_max_offset_px, 0, 160,
        "ball in gripper: centroid within this of the middle column"),
    I64("behaviors.memory", "grip_hold_us", behaviors.params.memory.grip_hold_us, 0, 10000000,
        "ball out of view: still held this long"),
    // [behaviors.finding_ball] finding ball and its search module (also finding goal's)
    F32("behaviors.finding_ball", "ball_search_rot_deg_s", behaviors.params.finding_ball.ball_search_rot_deg_s, 0, 500, "finding ball turn"),
    I64("behaviors.finding_ball", "search_wander_us", behaviors.params.finding_ball.search_wander_us, 0, 100000000,
        "search: straight leg after a full circle without the target; 0 = turn only"),
    I64("behaviors.finding_ball", "search_wander_margin_us", behaviors.params.finding_ball.search_wander_margin_us, 0, 100000000,
        "search: extra turning time before the straight leg"),
    F32("behaviors.finding_ball", "search_wander_mm_s", behaviors.params.finding_ball.search_wander_mm_s, 0, 2200, "search: straight leg speed"),
    BOOL("behaviors.finding_ball", "search_away_from_wall", behaviors.params.finding_ball.search_away_from_wall,
        "search: a random turn side is drawn away from the side the wall line in view leans to"),
    // [behaviors.approaching_ball] approaching ball and its servo, the wall-square aim
    F32("behaviors.approaching_ball", "approach_max_mm_s", behaviors.params.approaching_ball.approach_max_mm_s, 0, 2200, "approaching ball, far"),
    F32("behaviors.approaching_ball", "approach_min_mm_s", behaviors.params.approaching_ball.approach_min_mm_s, 0, 2200, "approaching ball, at it"),
    F32("behaviors.approaching_ball", "approach_slow_cm", behaviors.params.approaching_ball.approach_slow_cm, 0, 1000,
        "approaching ball: ramp down below this distance"),
    F32("behaviors.approaching_ball", "approach_gain_deg_s_per_deg", behaviors.params.approaching_ball.approach_gain_deg_s_per_deg, 0, 100,
        "approaching ball: turn rate per degree of bearing"),
    F32("behaviors.approaching_ball", "approach_max_rot_deg_s", behaviors.params.approaching_ball.approach_max_rot_deg_s, 0, 500,
        "approaching ball: turn rate limit"),
    F32("behaviors.approaching_ball", "approach_turn_only_deg", behaviors.params.approaching_ball.approach_turn_only_deg, 0, 180,
        "approaching ball: turn on the spot beyond this bearing"),
    F32("behaviors.approaching_ball", "wall_square_gain", behaviors.params.approaching_ball.wall_square_gain, 0, 10,
        "ball at a wall: aim off it toward the wall's normal, times the angle read from the line; 0 = off"),
    F32("behaviors.approaching_ball", "wall_square_max_deg", behaviors.params.approaching_ball.wall_square_max_deg, 0, 90,
        "ball at a wall: largest aim off the ball"),
    F32("behaviors.approaching_ball", "wall_square_min_cm", behaviors.params.approaching_ball.wall_square_min_cm, 0, 1000,
        "ball at a wall: aim off it only from this far"),
    F32("behaviors.approaching_ball", "wall_square_max_cm", behaviors.params.approaching_ball.wall_square_max_cm, 0, 1000,
        "ball at a wall: ...up to this far"),
    F32("behaviors.approaching_ball", "wall_ball_rows", behaviors.params.approaching_ball.wall_ball_rows, 0, 120,
        "ball at a wall: the line's lowest row within this many rows above the ball's top"),
    F32("behaviors.approaching_ball", "wall_tilt_scale_cm", behaviors.params.approaching_ball.wall_tilt_scale_cm, 0.1, 1000,
        "ball at a wall: angle to the wall = line tilt x (distance + 10 cm) / this"),
    // [behaviors.finding_goal] finding goal
    F32("behaviors.finding_goal", "goal_search_rot_deg_s", behaviors.params.finding_goal.goal_search_rot_deg_s, 0, 500, "finding goal turn"),
    // [behaviors.approaching_goal] approaching goal
    F32("behaviors.approaching_goal", "goal_centred_deg", behaviors.params.approaching_goal.goal_centred_deg, 0, 90,
        "approaching goal: centred (shoot) within this bearing"),
    F32("behaviors.approaching_goal", "goal_aim_half_cm", behaviors.params.approaching_goal.goal_aim_half_cm, 0, 100,
        "approaching goal: its turn held by the safety filter, also centred when the heading passes this close to the goal's centre (0 = off)"),
    F32("behaviors.approaching_goal", "goal_gain_deg_s_per_deg", behaviors.params.approaching_goal.goal_gain_deg_s_per_deg, 0, 100,
        "approaching goal: turn rate per degree of bearing"),
    F32("behaviors.approaching_goal", "goal_max_rot_deg_s", behaviors.params.approaching_goal.goal_max_rot_deg_s, 0, 500,
        "approaching goal: turn rate limit"),
    F32("behaviors.approaching_goal", "goal_min_rot_deg_s", behaviors.params.approaching_goal.goal_min_rot_deg_s, 0, 500,
        "approaching goal: least turn rate (deadband)"),
    F32("behaviors.approaching_goal", "goal_creep_mm_s", behaviors.params.approaching_goal.goal_creep_mm_s, -2200, 2200,
        "approaching goal: forward speed while turning"),
    // [behaviors.shooting] shooting
    F32("behaviors.shooting", "short_shot_max_goal_cm", behaviors.params.shooting.short_shot_max_goal_cm, 0, 500,
        "goal at most this far: short shot (thesis: 65)"),
    F32("behaviors.shooting", "short_shot_mm_s", behaviors.params.shooting.short_shot_mm_s, 0, 2200, "short shot speed"),
    I64("behaviors.shooting", "short_shot_us", behaviors.params.shooting.short_shot_us, 0, 10000000, "short shot duration"),
    F32("behaviors.shooting", "long_shot_mm_s", behaviors.params.shooting.long_shot_mm_s, 0, 2200, "long shot speed"),
    I64("behaviors.shooting", "long_shot_us", behaviors.params.shooting.long_shot_us, 0, 10000000, "long shot duration"),
    F32("behaviors.shooting", "shot_release_fraction", behaviors.params.shooting.shot_release_fraction, 0, 1,
        "shooting: end the kick at this fraction of the start goal distance; 0 = never"),
    I64("behaviors.shooting", "shot_brake_us", behaviors.params.shooting.shot_brake_us, 0, 10000000,
        "shooting: stop phase after the kick"),
    F32("behaviors.shooting", "shot_brake_mm_s", behaviors.params.shooting.shot_brake_mm_s, -2200, 2200,
        "shooting: speed in the stop phase"),
    // [behaviors.avoiding] avoiding: the tree's collision answer and the manoeuvre
    F32("behaviors.avoiding", "avoid_back_mm_s", behaviors.params.avoiding.avoid_back_mm_s, 0, 2200, "avoiding: reverse speed"),
    I64("behaviors.avoiding", "avoid_back_us", behaviors.params.avoiding.avoid_back_us, 0, 10000000, "avoiding: reverse time"),
    F32("behaviors.avoiding", "avoid_turn_deg_s", behaviors.params.avoiding.avoid_turn_deg_s, 0, 500, "avoiding: turn rate"),
    I64("behaviors.avoiding", "avoid_turn_us", behaviors.params.avoiding.avoid_turn_us, 0, 10000000, "avoiding: turn time"),
    F32("behaviors.avoiding", "avoid_line_side_deg", behaviors.params.avoiding.avoid_line_side_deg, 0, 90,
        "avoiding: turn away from a line centroid beyond this bearing"),
    TEXT("behaviors.avoiding", "avoid_collision_label", behaviors.params.avoiding.avoid_collision_label,
         "the avoid tree's class meaning collision"),
    F32("behaviors.avoiding", "avoid_near_side_px", behaviors.params.avoiding.avoid_near_side_px, 0, 80,
        "avoiding: near-side turn rule threshold; 0 = off"),
    F32("behaviors.avoiding", "avoid_ball_ahead_cm", behaviors.params.avoiding.avoid_ball_ahead_cm, 0, 1000,
        "ball first: no avoid while a ball this close is straight ahead"),
    F32("behaviors.avoiding", "avoid_ball_ahead_deg", behaviors.params.avoiding.avoid_ball_ahead_deg, 0, 90,
        "ball first: how straight ahead"),
    F32("behaviors.avoiding", "avoid_arc_deg_s", behaviors.params.avoiding.avoid_arc_deg_s, -500, 500,
        "avoiding: turn rate of an escape that drives forward"),
    F32("behaviors.avoiding", "avoid_min_forward_mm_s", behaviors.params.avoiding.avoid_min_forward_mm_s, 0, 2200,
        "avoiding: the tree takes over only when the level below drives forward this fast; 0 = always"),
    I64("behaviors.avoiding", "avoid_turning_back_us", behaviors.params.avoiding.avoid_turning_back_us, 0, 10000000,
        "avoiding: collision while turning: back off this long, still turning; 0 = nothing"),
    I32("behaviors.avoiding", "avoid_toward_wall_back", behaviors.params.avoiding.avoid_toward_wall_back, 0, 2,
        "avoiding: that back-off when turning toward the wall line's side: 0 keep turning, 1 straight, 2 the other way"),
    // [behaviors.stall] the stall rules (wheel and visual)
    I64("behaviors.stall", "stall_escape_after_us", behaviors.params.stall.stall_escape_after_us, 0, 10000000,
        "wheels stalled this long while driven: escape; 0 = off"),
    I64("behaviors.stall", "visual_stall_us", behaviors.params.stall.visual_stall_us, 0, 10000000,
        "image unchanged this long while driven: escape; 0 = off"),
    F32("behaviors.stall", "visual_stall_px", behaviors.params.stall.visual_stall_px, 0, 80,
        "visual stall: centroid moves at most this per frame"),
    F32("behaviors.stall", "visual_stall_area_frac", behaviors.params.stall.visual_stall_area_frac, 0, 1,
        "visual stall: area changes at most this fraction per frame"),
    // [behaviors.geometry] the geometric layer: on/off, the robot's outline, the base's limits, the field
    BOOL("behaviors.geometry", "wall_guard", behaviors.params.geometry.wall_guard,
        "wall guard: turn the other way when a turn would bring the robot's outline near a wall seen before"),
    F32("behaviors.geometry", "goal_mouth_half_cm", behaviors.params.geometry.goal_mouth_half_cm, 0, 500,
        "the goal mouth in a known wall is open this far each side of the goal's bearing; 0 = walls solid"),
    BOOL("behaviors.geometry", "goal_mouth_rear_solid", behaviors.params.geometry.goal_mouth_rear_solid,
         "the mouth is open to the bumper and the fork only: to the rear corners it is wall"),
    F32("behaviors.geometry", "field_length_cm", behaviors.params.geometry.field_length_cm, 0, 10000,
        "the field's length (goal end to end wall); with field_width_cm the walls not seen follow from those seen; 0 = unknown"),
    F32("behaviors.geometry", "field_width_cm", behaviors.params.geometry.field_width_cm, 0, 10000, "the field's width; 0 = unknown"),
    F32("behaviors.geometry", "field_slack_cm", behaviors.params.geometry.field_slack_cm, 0, 100,
        "walls that follow from the field's size are taken this much farther out"),
    BOOL("behaviors.geometry", "field_from_goal", behaviors.params.geometry.field_from_goal,
         "the field's walls also follow from where the goal is seen (no wall behind it needed)"),
    F32("behaviors.geometry", "goal_range_beyond_cm", behaviors.params.geometry.goal_range_beyond_cm, -100, 100,
        "the goal point is this far short of vision's goal range (0: the range itself, the safe side)"),
    F32("behaviors.geometry", "camera_x_cm", behaviors.params.geometry.camera_x_cm, -100, 100,
        "vision's ranges are from this point ahead of the centre of rotation"),
    F32("behaviors.geometry", "body_front_cm", behaviors.params.geometry.body_front_cm, 0, 200, "outline: bumper ahead of the centre of rotation"),
    F32("behaviors.geometry", "body_rear_cm", behaviors.params.geometry.body_rear_cm, 0, 200, "outline: rear behind the centre of rotation"),
    F32("behaviors.geometry", "body_half_width_cm", behaviors.params.geometry.body_half_width_cm, 0, 200, "outline: half the body's width"),
    F32("behaviors.geometry", "fork_tip_cm", behaviors.params.geometry.fork_tip_cm, 0, 200, "outline: fork tips ahead of the centre of rotation"),
    F32("behaviors.geometry", "fork_tip_half_cm", behaviors.params.geometry.fork_tip_half_cm, 0, 200, "outline: half the span of the tips"),
    F32("behaviors.geometry", "base_trans_accel_cm_s2", behaviors.params.geometry.base_trans_accel_cm_s2, 0.1, 1000,
        "wall guard: the base's acceleration, for playing a command forward"),
    F32("behaviors.geometry", "base_trans_decel_cm_s2", behaviors.params.geometry.base_trans_decel_cm_s2, 0.1, 1000,
        "wall guard: the base's deceleration"),
    F32("behaviors.geometry", "base_rot_accel_deg_s2", behaviors.params.geometry.base_rot_accel_deg_s2, 0.1, 10000,
        "wall guard: the base's rotational acceleration"),
    // [behaviors.geometry.wall_map] the walls seen, in the odometry frame
    F32("behaviors.geometry.wall_map", "wall_map_max_range_cm", behaviors.params.geometry.wall_map.max_range_cm, 1, 1000,
        "wall map: profile points farther than this are left out"),
    F32("behaviors.geometry.wall_map", "wall_map_split_tol_cm", behaviors.params.geometry.wall_map.split_tol_cm, 0.1, 100,
        "wall map: a stretch straying this far from its chord is split (a corner)"),
    I32("behaviors.geometry.wall_map", "wall_map_corner_trim", behaviors.params.geometry.wall_map.corner_trim, 0, 40,
        "wall map: profile points left out each side of a corner"),
    I32("behaviors.geometry.wall_map", "wall_map_min_points", behaviors.params.geometry.wall_map.min_points, 2, 80, "wall map: points a wall needs"),
    F32("behaviors.geometry.wall_map", "wall_map_min_length_cm", behaviors.params.geometry.wall_map.min_length_cm, 0, 1000, "wall map: length a wall needs"),
    F32("behaviors.geometry.wall_map", "wall_map_max_rms_cm", behaviors.params.geometry.wall_map.max_rms_cm, 0.01, 100, "wall map: fit residual allowed"),
    F32("behaviors.geometry.wall_map", "wall_map_merge_deg", behaviors.params.geometry.wall_map.merge_deg, 0, 90, "wall map: same wall within this angle"),
    F32("behaviors.geometry.wall_map", "wall_map_merge_cm", behaviors.params.geometry.wall_map.merge_cm, 0, 1000, "wall map: ...and this offset"),
    I64("behaviors.geometry.wall_map", "wall_map_forget_us", behaviors.params.geometry.wall_map.forget_us, 0, 3600000000LL,
        "wall map: a wall not seen again for this long is dropped"),
    // [behaviors.geometry.guard] the wall guard
    F32("behaviors.geometry.guard", "guard_margin_cm", behaviors.params.geometry.guard.guard_margin_cm, 0, 100, "wall guard: clearance kept"),
    I64("behaviors.geometry.guard", "guard_horizon_us", behaviors.params.geometry.guard.guard_horizon_us, 0, 5000000,
        "wall guard: how far ahead a turn is played"),
    I64("behaviors.geometry.guard", "guard_hold_us", behaviors.params.geometry.guard.guard_hold_us, 0, 10000000, "wall guard: a flip holds this long"),
    I64("behaviors.geometry.guard", "guard_commit_us", behaviors.params.geometry.guard.guard_commit_us, 0, 100000000,
        "wall guard: a flipped turn is not flipped back for this long"),
    F32("behaviors.geometry.guard", "guard_forward_mm_s", behaviors.params.geometry.guard.guard_forward_mm_s, -2200, 2200,
        "wall guard: turns driving forward faster than this are not checked"),
    I32("behaviors.geometry.guard", "guard_searches", behaviors.params.geometry.guard.guard_searches, 0, 2,
        "wall guard: searches checked: 0 none, 1 those that never saw their target, 2 all"),
    BOOL("behaviors.geometry.guard", "guard_manoeuvres", behaviors.params.geometry.guard.guard_manoeuvres,
        "wall guard: the avoid layer's own turns are checked"),
    F32("behaviors.geometry.guard", "guard_skip_ball_cm", behaviors.params.geometry.guard.guard_skip_ball_cm, 0, 1000,
        "wall guard: turns soon after seeing the ball this close are not checked; 0 = always checked"),
    I64("behaviors.geometry.guard", "guard_skip_ball_us", behaviors.params.geometry.guard.guard_skip_ball_us, 0, 100000000,
        "wall guard: ...this soon"),
    F32("behaviors.geometry.guard", "guard_ball_cm", behaviors.params.geometry.guard.guard_ball_cm, 0, 1000,
        "wall guard: a ball this close ahead lets the fork tips reach the wall"),
    F32("behaviors.geometry.guard", "guard_ball_deg", behaviors.params.geometry.guard.guard_ball_deg, 0, 90, "wall guard: how straight ahead"),
    // [behaviors.geometry.safety] the safety filter
    BOOL("behaviors.geometry.safety", "safety_filter", behaviors.params.geometry.safety.safety_filter,
        "with the wall guard: a command that could no longer stop short of a known wall goes out changed"),
    F32("behaviors.geometry.safety", "safety_margin_cm", behaviors.params.geometry.safety.safety_margin_cm, 0, 100,
        "safety filter: clearance kept on the braking path"),
    F32("behaviors.geometry.safety", "safety_creep_cm", behaviors.params.geometry.safety.safety_creep_cm, 0, 100,
        "safety filter: inside the margin a command may bring the outline this much closer a cycle..."),
    F32("behaviors.geometry.safety", "safety_floor_cm", behaviors.params.geometry.safety.safety_floor_cm, 0, 100, "safety filter: ...down to this"),
    I64("behaviors.geometry.safety", "safety_hold_us", behaviors.params.geometry.safety.safety_hold_us, 0, 2000000,
        "safety filter: the command runs this long before the braking"),
    F32("behaviors.geometry.safety", "safety_back_mm_s", behaviors.params.geometry.safety.safety_back_mm_s, 0, 2200,
        "safety filter: backing speed among its candidates"),
    F32("behaviors.geometry.safety", "safety_turn_deg_s", behaviors.params.geometry.safety.safety_turn_deg_s, 0, 400,
        "safety filter: turn rate among its candidates"),
    F32("behaviors.geometry.safety", "safety_unplaced_rot_deg_s", behaviors.params.geometry.safety.safety_unplaced_rot_deg_s,
        0, 400, "safety filter: until two walls at an angle are known no turn is faster than this (0 = off)"),
    // [behaviors.geometry.way_round] the way round a ball at a wall
    F32("behaviors.geometry.way_round", "via_out_cm", behaviors.params.geometry.way_round.via_out_cm, 0, 200,
        "ball at a known wall, robot off square: approach through a point this far out from it; 0 = off"),
    F32("behaviors.geometry.way_round", "via_wall_cm", behaviors.params.geometry.way_round.via_wall_cm, 0, 200, "via approach: ball centre this close to the wall"),
    F32("behaviors.geometry.way_round", "via_angle_deg", behaviors.params.geometry.way_round.via_angle_deg, 0, 180, "via approach: robot this far off square"),
    F32("behaviors.geometry.way_round", "via_corner_angle_deg", behaviors.params.geometry.way_round.via_corner_angle_deg, 0, 180,
        "via approach: a corner ball, robot this far off the bisector; 0 = not for corners"),
    BOOL("behaviors.geometry.way_round", "via_back_off", behaviors.params.geometry.way_round.via_back_off,
        "via approach: no room to turn toward the point: back straight off first (else give up)"),
    F32("behaviors.geometry.way_round", "via_min_cm", behaviors.params.geometry.way_round.via_min_cm, 0, 1000, "via approach: ball at least this far"),
    F32("behaviors.geometry.way_round", "via_max_cm", behaviors.params.geometry.way_round.via_max_cm, 0, 1000, "via approach: ...at most this far"),
    F32("behaviors.geometry.way_round", "via_clear_cm", behaviors.params.geometry.way_round.via_clear_cm, 0, 200, "via approach: the point this far from every wall"),
    F32("behaviors.geometry.way_round", "via_reach_cm", behaviors.params.geometry.way_round.via_reach_cm, 0.1, 200, "via approach: the point is reached this close"),
    F32("behaviors.geometry.way_round", "via_speed_mm_s", behaviors.params.geometry.way_round.via_speed_mm_s, 0, 2200, "via approach: top speed"),
    I64("behaviors.geometry.way_round", "via_timeout_us", behaviors.params.geometry.way_round.via_timeout_us, 0, 100000000, "via approach: given up after this long"),
    // [viewer] the live view
    TEXT("viewer", "socket", viewer.socket, "off, or a UNIX socket the telemetry stage serves its newest cycle on (tools/viewer --connect)"),
    // [sim] the simulated field (camera effects, robot and world)
    U64("sim", "seed", sim.world.seed, 0, 1e18, "world seed (slip, odometry noise)"),
    U64("sim", "camera_seed", sim.camera.seed, 0, 1e18, "camera noise seed"),
    F64("sim", "gain", sim.camera.gain, 0.05, 20, "lighting / exposure gain"),
    BOOL("sim", "gain_drift", sim.camera.gain_drift, "slow lighting drift"),
    BOOL("sim", "vignetting", sim.camera.vignetting, "lens fall-off"),
    BOOL("sim", "noise", sim.camera.noise, "sensor noise"),
    F64("sim", "read_noise_dn", sim.camera.read_noise_dn, 0, 100, "Gaussian read noise sigma, 8-bit units"),
    BOOL("sim", "yuyv_chroma", sim.camera.yuyv_chroma, "4:2:2 chroma artefact"),
    BOOL("sim", "motion_blur", sim.camera.motion_blur, "average sub-frames over the exposure"),
    I64("sim", "latency_us", sim.camera.latency_us, 0, 1000000, "frame latency, mid-exposure to delivery"),
    I64("sim", "command_latency_us", sim.world.robot.command_latency_us, 0, 1000000, "setpoint latency"),
    F64("sim", "slip_sigma", sim.world.robot.slip_sigma, 0, 1, "wheel slip fraction sigma"),
    F64("sim", "odom_error", sim.world.robot.odom_error, 0, 1, "odometry error per m and per rad"),
    I32("sim", "render_scale", sim.camera.render_scale, 1, 2, "1: a ray per pixel; 2: a ray per 2x2 block (mass trials)"),
    I64("sim", "frame_period_us", sim.camera.frame_period_us, 0, 1000000, "camera frame period (33367 = NTSC); 0 = a frame per capture"),
    I64("sim", "exposure_us", sim.camera.exposure_us, 0, 100000, "exposure the motion blur averages over"),
    I32("sim", "blur_samples", sim.camera.blur_samples, 1, 9, "sub-frames of the motion blur (odd)"),
    F64("sim", "vignetting_strength", sim.camera.vignetting_strength, 0, 0.9, "relative fall-off at the corners"),
    F64("sim", "gain_drift_amplitude", sim.camera.gain_drift_amplitude, 0, 0.5, "std of the lighting drift"),
    F64("sim", "shot_noise_dn", sim.camera.shot_noise_dn, 0, 10, "shot-noise variance per DN of signal"),
    I64("sim", "step_us", sim.world.step_us, 100, 20000, "physics step"),
    I64("sim", "stuck_after_us", sim.world.robot.stuck_after_us, 0, 60000000, "blocked this long: the robot is stuck"),
    // [recorder] the flight recorder (docs/recorder.md)
    BOOL("recorder", "enabled", recorder.enabled, "write the flight recorder's log"),
    TEXT("recorder", "dir", recorder.dir, "directory of the log files (created if missing)"),
    I64("recorder", "file_bytes", recorder.file_bytes, 1 << 18, 1LL << 40, "a log file rotates before this size"),
    I64("recorder", "ring_bytes", recorder.ring_bytes, 1 << 16, 4 << 20, "ring buffer between the stages and the disk"),
    I64("recorder", "frame_every", recorder.frame_every, 0, 1000000, "record the camera frame every N cycles; 0 = never"),
    I64("recorder", "drain_bytes", recorder.drain_bytes, 4096, 4 << 20, "most bytes written to disk per cycle"),
    I64("recorder", "flush_every", recorder.flush_every, 1, 1000,
        "write to disk every N cycles (a kill -9 loses at most these records)..."),
    I64("recorder", "flush_bytes", recorder.flush_bytes, 512, 4 << 20, "...or as soon as this many bytes wait"),
};

#undef FIELD
#undef I64
#undef I32
#undef U64
#undef F32
#undef F64
#undef BOOL
#undef TEXT
#undef CHOICE

bool valid_baud(std::int64_t b) {
    return b == 9600 || b == 19200 || b == 38400 || b == 57600 || b == 115200;
}

struct Parse final : IniHandler {
    Config* cfg = nullptr;
    std::string error;
    std::set<std::string> seen;

    void fail(const std::string& msg) {
        if (error.empty()) error = msg;  // the first error wins
    }
    bool on_value(const std::string& section, const std::string& key, const std::string& value,
                  std::string& why) override;
};

std::string where(const Key& k) { return std::string("[") + k.section + "] " + k.name; }

bool set_value(Parse& p, const Key& k, const char* value) {
    void* f = k.field(*p.cfg);
    const std::string v = value;
    auto bad = [&](const std::string& why) {
        p.fail(where(k) + " = \"" + v + "\": " + why);
        return false;
    };
    switch (k.type) {
        case Type::i64:
        case Type::i32:
        case Type::u64: {
            errno = 0;
            char* end = nullptr;
            const long long x = std::strtoll(value, &end, 10);
            if (v.empty() || *end != '\0' || errno == ERANGE) return bad("not an integer");
            if (x < k.min || x > k.max) {
                std::ostringstream os;
                os << "out of range [" << static_cast<long long>(k.min) << ", "
                   << static_cast<long long>(k.max) << "]";
                return bad(os.str());
            }
            if (std::strcmp(k.name, "baud") == 0 && !valid_baud(x))
                return bad("not a supported baud rate (9600, 19200, 38400, 57600, 115200)");
            if (k.type == Type::i64)
                *static_cast<std::int64_t*>(f) = x;
            else if (k.type == Type::i32)
                *static_cast<std::int32_t*>(f) = static_cast<std::int32_t>(x);
            else
                *static_cast<std::uint64_t*>(f) = static_cast<std::uint64_t>(x);
            return true;
        }
        case Type::f64:
        case Type::f32: {
            errno = 0;
            char* end = nullptr;
            const double x = std::strtod(value, &end);
            if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
                return bad("not a number");
            if (x < k.min || x > k.max) {
                std::ostringstream os;
                os << "out of range [" << k.min << ", " << k.max << "]";
                return bad(os.str());
            }
            if (k.type == Type::f32)
                *static_cast<float*>(f) = static_cast<float>(x);
            else
                *static_cast<double*>(f) = x;
            return true;
        }
        case Type::boolean:
            if (v == "true" || v == "1" || v == "yes" || v == "on") {
                *static_cast<bool*>(f) = true;
                return true;
            }
            if (v == "false" || v == "0" || v == "no" || v == "off") {
                *static_cast<bool*>(f) = false;
                return true;
            }
            return bad("not a boolean (true/false, 1/0, yes/no, on/off)");
        case Type::text:
            if (v.empty()) return bad("empty");
            if (v.size() > kMaxTextValue) return bad("longer than " + std::to_string(kMaxTextValue) + " bytes");
            *static_cast<std::string*>(f) = v;
            return true;
        case Type::choice: {
            std::int32_t idx = 0;
            const char* c = k.choices;
            while (*c) {
                const char* bar = std::strchr(c, '|');
                const std::size_t len = bar ? static_cast<std::size_t>(bar - c) : std::strlen(c);
                if (v.size() == len && std::strncmp(c, value, len) == 0) {
                    *static_cast<std::int32_t*>(f) = idx;
                    return true;
                }
                ++idx;
                if (!bar) break;
                c = bar + 1;
            }
            return bad(std::string("not one of ") + k.choices);
        }
    }
    return bad("internal: unknown key type");
}

int on_key(Parse& p, const char* section, const char* name, const char* value) {
    // [camera] source=replay:PATH is source=replay plus replay_path=PATH in one value.
    if (std::strcmp(section, "camera") == 0 && std::strcmp(name, "source") == 0 &&
        std::strncmp(value, "replay:", 7) == 0) {
        if (!p.seen.insert("camera.source").second) {
            p.fail("[camera] source given twice");
            return 0;
        }
        if (!value[7]) {
            p.fail("[camera] source = \"replay:\": no path after replay:");
            return 0;
        }
        p.cfg->camera.source = CameraSource::replay;
        p.cfg->camera.replay_path = value + 7;
        return 1;
    }
    if (std::strcmp(section, "vision") == 0) {
        // The vision layer owns its keys (vision/config_text.hpp); this reader only routes them.
        if (!p.seen.insert(std::string("vision.") + name).second) {
            p.fail(std::string("[vision] ") + name + " given twice");
            return 0;
        }
        const char* verr = nullptr;
        if (vision::set_vision_key(p.cfg->vision, name, value, &verr)) return 1;
        p.fail(std::string("[vision] ") + name + " = \"" + value + "\": " + (verr ? verr : "rejected"));
        return 0;
    }
    // The behaviours' keys stood all in [behaviors] before they were grouped by the module that
    // reads them ([behaviors.<module>]): an old file's key is read as its module's.
    if (std::strcmp(section, "behaviors") == 0) {
        bool here = false;
        for (const Key& k : kKeys) here = here || (std::strcmp(k.section, section) == 0 && std::strcmp(k.name, name) == 0);
        for (const Key& k : kKeys) {
            if (here || std::strncmp(k.section, "behaviors.", 10) != 0 || std::strcmp(k.name, name) != 0) continue;
            section = k.section;
            break;
        }
    }
    bool section_known = false;
    for (const Key& k : kKeys) {
        if (std::strcmp(k.section, section) != 0) continue;
        section_known = true;
        if (std::strcmp(k.name, name) != 0) continue;
        const std::string id = std::string(section) + "." + name;
        if (!p.seen.insert(id).second) {
            p.fail(where(k) + " given twice");
            return 0;
        }
        return set_value(p, k, value) ? 1 : 0;
    }
    if (!section_known)
        p.fail(section[0] ? std::string("unknown section [") + section + "]"
                          : std::string("key \"") + name + "\" outside any section");
    else
        p.fail(std::string("unknown key \"") + name + "\" in section [" + section + "]");
    return 0;
}

bool Parse::on_value(const std::string& section, const std::string& key, const std::string& value,
                     std::string& why) {
    if (on_key(*this, section.c_str(), key.c_str(), value.c_str())) return true;
    why = error;
    return false;
}

}  // namespace

bool load_config_text(const char* name, const std::string& text, Config& cfg, std::string& error,
                      bool allow_empty) {
    Parse p;
    p.cfg = &cfg;
    int keys = 0;
    if (!parse_ini(name, text, p, error, &keys)) return false;
    if (keys == 0 && !allow_empty) {
        error = std::string(name) + ": empty config (no key = value line); give --defaults to run on the "
                "built-in defaults";
        return false;
    }
    return true;
}

bool load_config(const char* path, Config& cfg, std::string& error, bool allow_empty) {
    std::string text;
    if (!util::read_regular_file(path, kMaxIniBytes, text, error)) return false;
    const ConfigPaths defaults = take_paths(cfg);  // relative paths: from the file's directory
    const bool ok = load_config_text(path, text, cfg, error, allow_empty);
    resolve_paths(cfg, defaults, path);
    return ok;
}

void print_config_reference(std::FILE* out, const Config& defaults) {
    Config c = defaults;
    const char* section = "";
    std::fprintf(out, "\n");
    vision::write_vision_section(out, c.vision);
    for (const Key& k : kKeys) {
        if (std::strcmp(section, k.section) != 0) {
            section = k.section;
            std::fprintf(out, "\n[%s]\n", section);
        }
        void* f = k.field(c);
        switch (k.type) {
            case Type::i64:
                std::fprintf(out, "%s = %lld", k.name, static_cast<long long>(*static_cast<std::int64_t*>(f)));
                std::fprintf(out, "   ; %s [%g, %g]\n", k.help, k.min, k.max);
                break;
            case Type::i32:
                std::fprintf(out, "%s = %d   ; %s [%g, %g]\n", k.name, *static_cast<std::int32_t*>(f), k.help, k.min, k.max);
                break;
            case Type::u64:
                std::fprintf(out, "%s = %llu   ; %s [%g, %g]\n", k.name,
                             static_cast<unsigned long long>(*static_cast<std::uint64_t*>(f)), k.help, k.min, k.max);
                break;
            case Type::f32:
                std::fprintf(out, "%s = %.9g   ; %s [%g, %g]\n", k.name, *static_cast<float*>(f), k.help, k.min, k.max);
                break;
            case Type::f64:
                std::fprintf(out, "%s = %.17g   ; %s [%g, %g]\n", k.name, *static_cast<double*>(f), k.help, k.min, k.max);
                break;
            case Type::boolean:
                std::fprintf(out, "%s = %s   ; %s\n", k.name, *static_cast<bool*>(f) ? "true" : "false", k.help);
                break;
            case Type::text:
                std::fprintf(out, "%s = %s   ; %s\n", k.name, ini_quote(*static_cast<std::string*>(f)).c_str(), k.help);
                break;
            case Type::choice: {
                const std::int32_t idx = *static_cast<std::int32_t*>(f);
                std::string names = k.choices, chosen;
                std::int32_t i = 0;
                std::size_t start = 0;
                while (true) {
                    const std::size_t bar = names.find('|', start);
                    if (i == idx) chosen = names.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
                    if (bar == std::string::npos) break;
                    start = bar + 1;
                    ++i;
                }
                if (f == &c.camera.source && c.camera.source == CameraSource::replay)
                    chosen = "replay:" + c.camera.replay_path;  // the form it is read back in
                std::fprintf(out, "%s = %s   ; %s (%s)\n", k.name, chosen.c_str(), k.help, k.choices);
                break;
            }
        }
    }
}

}  // namespace fw
