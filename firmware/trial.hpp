// One experiment trial of thesis section 4.3 in the simulated field: place robot and ball from a
// (ball cell, robot cell, orientation) triplet, run the whole firmware on the simulated clock
// until a goal, a stuck robot, the ball out of play or the 120 s timeout, and account for it.
#pragma once
#include <cstdint>

#include "behaviors/motion.hpp"
#include "firmware/config.hpp"
#include "hal/frame_source.hpp"
#include "hal/sim/cells.hpp"

namespace fw {

enum class Outcome : std::uint8_t { goal, stuck, timeout, ball_out, setup_error };
const char* outcome_name(Outcome o);

struct TrialSpec {
    int index = 0;                    // 1-based trial number in its run
    hal::sim::Triplet triplet;
    std::uint64_t seed = 1;           // world, camera and behaviour seeds derive from it
    double gain = 1.0;                // lighting gain of the simulated camera
    double read_noise_dn = -1;        // sensor noise sigma; < 0 keeps the config's
    std::int64_t latency_us = -1;     // frame latency; < 0 keeps the config's
    int blur = -1;                    // motion blur: 1 on, 0 off, < 0 the config's
    double slip_sigma = -1;           // wheel slip fraction sigma; < 0 keeps the config's
    std::int64_t timeout_us = 120000000;
    int render_scale = 0;             // simulated camera's rays per pixel block; 0 keeps the config's
    bool trace = false;               // one line per cycle on stderr (truth, percept, command)
    const char* record_dir = nullptr; // flight recorder on, log in this directory, the truth in it
    // The firmware's camera in place of the simulated one, given the simulated camera (which
    // still moves the field): e.g. its frames through the V4L2 grabber and a fake device
    // (tests/v4l2, tools/sim_v4l2). Null: the simulated camera itself.
    hal::FrameSource* (*camera_hook)(hal::FrameSource& sim_camera, void* ctx) = nullptr;
    void* camera_ctx = nullptr;
};

struct PathPoint {
    float t_s;
    float robot_x_cm, robot_y_cm, robot_theta_rad;
    float ball_x_cm, ball_y_cm;
    behaviors::Behaviour active;
};

// Where an avoiding situation was lost: the first touch (front within 0.75 cm of a wall) of a
// situation, with what the robot was doing then.
struct Touch {
    float t_s;             // trial time of the touch
    float opened_s;        // ...and of the situation's start (front within 10 cm)
    std::int8_t part;      // 0 left bumper corner, 1 right bumper corner, 2 left fork tip, 3 right fork tip
    std::int8_t kind;      // 0 the wall alone, 1 the ball at the fork (TrialResult's split)
    bool escape;           // an avoid manoeuvre started by the stall rules was running
    behaviors::Behaviour active;  // the winner of that cycle
    std::int16_t trans_mm_s, rot_deg_s;  // its command
    float robot_x_cm, robot_y_cm, robot_theta_rad;
    float ball_x_cm, ball_y_cm;
    float map_clear_cm;    // the controller's clearance to the walls it knew (1e9: none known)
    std::int8_t walls;     // how many walls it had seen...
    std::int8_t inferred;  // ...and inferred from the field's size
    std::int8_t via;       // the way round: -1 off, else its phase
};

struct TrialResult {
    static constexpr int kMaxPath = 2600;  // one point every 3 cycles over 120 s at 17 Hz
    static constexpr int kMaxTouches = 16;

    TrialSpec spec;
    Outcome outcome = Outcome::setup_error;
    double duration_s = 0;
    double behaviour_s[static_cast<int>(behaviors::Behaviour::count)] = {};
    // Avoiding situations: the robot's front came within 10 cm of a wall (the goal mouth
    // excepted) while not shooting; avoided = it got 18 cm clear again without touching (0.75 cm).
    // Split by what brought it there: the wall alone (avoid_situations / avoided, the run line's
    // figure), or the ball within 30 cm of the fork pocket (a ball at the wall: going there is
    // the job; ball_situations / ball_avoided). A robot placed against a wall at the start is
    // neither (placed_against_wall).
    int avoid_situations = 0;
    int avoided = 0;
    int ball_situations = 0;
    int ball_avoided = 0;
    bool placed_against_wall = false;
    bool corner = false;              // the ball started in a corner cell
    bool regained = false;            // corner trial: the robot got the ball into its gripper
    bool ball_ever_held = false;
    std::uint64_t cycles = 0;
    double max_turn_deg = 0;          // largest heading change from the start heading
    std::uint64_t avoid_triggers = 0;  // avoid manoeuvres the tree started
    std::uint64_t stall_escapes = 0;   // ... and the stall rules (wheel or camera)
    std::uint64_t safe_states = 0;
    double start_robot_x_cm = 0, start_robot_y_cm = 0, start_robot_theta_rad = 0;
    double start_ball_x_cm = 0, start_ball_y_cm = 0;
    int touch_n = 0;                  // touches recorded (at most kMaxTouches) ...
    int touches_dropped = 0;          // ... and those beyond the capacity, counted
    Touch touches[kMaxTouches];
    int path_n = 0;
    PathPoint path[kMaxPath];
    char error[160] = {};
};

// Corner cells of the 6 x 4 ball grid (docs/sim.md numbering).
bool is_corner_cell(int ball_cell);

// Runs one trial with cfg (the simulated field must be selected). Deterministic for a spec.
void run_trial(const Config& cfg, const TrialSpec& spec, TrialResult& out);

}  // namespace fw
