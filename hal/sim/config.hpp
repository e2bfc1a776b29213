// Settings of the simulated field, robot, ball, camera and base: plain structs with documented
// defaults (docs/sim.md), checked once at start-up by check_config().
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"
#include "vision/camera_model.hpp"

namespace hal::sim {

// Field frame: origin at the centre of the field, x along the 180 cm length toward the goal end,
// y to the left when facing the goal, z up; centimetres, radians CCW from +x.
struct FieldConfig {
    double length_cm = 180.0;
    double width_cm = 120.0;
    double wall_height_cm = 50.0;
    double line_center_cm = 20.0;  // purple band centre height on the walls
    double line_width_cm = 4.0;
    double goal_width_cm = 60.0;   // mouth in the end wall at x = +length/2, centred on y = 0
    double goal_height_cm = 50.0;
    double goal_depth_cm = 25.0;   // shallow box behind the mouth; a goal is the whole ball in it
    double goal_restitution = 0.15; // padded box: a scored ball stays in
};

// Pioneer 2-DX with the fixed fork. Robot frame: x forward, y left, origin on the floor at the
// centre of rotation (the wheel axle).
struct RobotConfig {
    double body_length_cm = 44.0;
    double body_width_cm = 38.0;
    double body_offset_cm = 4.0;       // body centre this far ahead of the centre of rotation
    double track_cm = 33.0;            // wheel separation
    double max_trans_cm_s = 75.0;      // MobileSim P2-DX family limits
    double max_rot_rad_s = 1.74;
    double trans_accel_cm_s2 = 30.0;
    double trans_decel_cm_s2 = 60.0;
    double rot_accel_rad_s2 = 1.74;    // also the rotational deceleration
    double slip_sigma = 0.02;          // stationary std of each wheel's slip fraction
    Micros slip_tau_us = 500000;       // correlation time of the slip
    double odom_error = 0.0075;        // per m and per rad: systematic (per run) and random walk
    Micros command_latency_us = 20000; // radio modem + P2OS: a setpoint acts this much later
    Micros watchdog_us = 2000000;      // P2OS watchdog: no command for this long -> drives stop
    Micros stuck_after_us = 3000000;   // blocked this long while driven -> TrueState::stuck
    // Fixed fork in front of the bumper: a padded backstop, two prongs with flared tips.
    double fork_pad_cm = 1.0;          // backstop face this far ahead of the bumper
    double fork_slot_cm = 21.0;        // clear width between the prongs
    // Prong tips this far ahead of the backstop face: 0.5 cm past the held ball's centre (9.5),
    // so the prongs wrap the ball to just beyond its equator and no further. With 14 cm prongs
    // (4.5 cm past it) a ball in a corner could not be reached at all and a ball at a wall only
    // within ~18 deg of square; docs/sim.md has the measured effect.
    double fork_length_cm = 10.0;
    double fork_flare_cm = 2.0;        // each tip bends outward by this much (a funnel whose
                                       // tips stay inside the body's width)
    double fork_thickness_cm = 1.5;
    double capture_speed_cm_s = 40.0;  // the pad soaks up impacts slower than this: ball held
    double hold_accel_cm_s2 = 50.0;    // pocket lip holds the ball against this much pull-out...
    double release_speed_cm_s = 25.0;  // ...and always when the pocket moves slower than this
    double restitution = 0.2;          // ball against body / fork
};

// Orange ball: a size-3 football (19 cm), which a 21 cm fork slot holds with 1 cm play a side.
struct BallConfig {
    double radius_cm = 9.5;
    double rolling_decel_cm_s2 = 20.0; // rolling friction on the field floor
    double wall_restitution = 0.6;
};

struct WorldConfig {
    FieldConfig field;
    RobotConfig robot;
    BallConfig ball;
    Micros step_us = 1000;             // fixed physics step
    std::uint64_t seed = 1;
};

// Surfaces and lights of the render (albedos as sRGB 0-255; light levels linear).
struct SceneLook {
    std::uint8_t floor_rgb[3] = {62, 118, 58};    // green carpet
    std::uint8_t wall_rgb[3] = {232, 232, 226};   // white walls
    std::uint8_t line_rgb[3] = {118, 42, 148};    // purple band
    std::uint8_t goal_rgb[3] = {0, 178, 214};     // cyan goal
    std::uint8_t ball_rgb[3] = {250, 105, 18};    // orange ball
    std::uint8_t sky_rgb[3] = {120, 118, 126};    // the room above the walls
    double light_height_cm = 260.0;               // 2 x 2 overhead lights
    double ambient = 0.35;
    double floor_texture = 0.05;                  // carpet mottling amplitude
    bool ball_highlight = true;
};

// Simulated EVI-D30 behind an NTSC grabber. Each effect is a switch plus its strength.
struct CameraSimConfig {
    vision::CameraModel model;         // must be 160 x 120 (the capture size)
    SceneLook look;
    Micros frame_period_us = 33367;    // 29.97 frames/s; 0 = a fresh frame at every capture
    Micros latency_us = 40000;         // mid-exposure to delivery
    double gain = 1.0;                 // lighting / exposure gain
    bool gain_drift = true;            // slow lighting drift (sum of three slow sinusoids)
    double gain_drift_amplitude = 0.06;
    bool vignetting = true;
    double vignetting_strength = 0.22; // relative fall-off at the image corners
    bool noise = true;
    double read_noise_dn = 2.0;        // Gaussian read noise, 8-bit units
    double shot_noise_dn = 0.04;       // shot-noise variance per DN of signal
    bool yuyv_chroma = true;           // 4:2:2 chroma shared across pixel pairs
    bool motion_blur = false;
    Micros exposure_us = 16683;        // one NTSC field
    int blur_samples = 3;              // odd: the middle sample is the label image's instant
    // 1: one ray per capture pixel. 2: one ray per 2 x 2 block (the 80 x 60 work size), the
    // sensor chain at that size, pixels doubled: ~4x cheaper, for mass trials.
    int render_scale = 1;
    std::uint64_t seed = 1;
};

// Simulated P2OS base over the World.
struct BaseSimConfig {
    Micros report_period_us = 100000;  // SIP every 100 ms
    std::int32_t max_trans_mm_s = 750; // P2OS clamps setpoints to these
    std::int32_t max_rot_deg_s = 100;
    float battery_v = 12.6f;
};

struct SimConfig {
    WorldConfig world;
    CameraSimConfig camera;
    BaseSimConfig base;
};

// nullptr when the settings are usable; else a message naming the first bad field and value,
// written into buf.
const char* check_config(const SimConfig& c, char* buf, std::size_t n);

}  // namespace hal::sim
