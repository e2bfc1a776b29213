// Firmware configuration: one struct with every setting, read from an INI file with inih.
// Every key is declared once in the table in config.cpp (section, key, type, range, help).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "behaviors/config.hpp"
#include "firmware/rt_setup.hpp"
#include "hal/sim/config.hpp"
#include "vision/camera_model.hpp"
#include "vision/vision_config.hpp"

namespace fw {

struct LoopConfig {
    std::int64_t period_us = 58824;   // 17 Hz
    std::int64_t cycles = 0;          // 0 = run until stopped (or until the job ends)
    bool realtime = false;            // real monotonic clock instead of the simulated one
    std::int64_t telemetry_every = 17;  // telemetry stage rate divider (once a second at 17 Hz)
};

// sim: the simulated field's camera (the simulated robot's view, or the emulated robot's with
// [robot] port=emulator). sim_odometry: hardware in the loop, the field rendered from the serial
// base's odometry placed at the start pose below, with a virtual ball (hal/hil/).
enum class CameraSource : std::int32_t { sim = 0, sim_odometry = 1, v4l2 = 2 };
struct CameraConfig {
    CameraSource source = CameraSource::sim;
    vision::CameraModel model;
    // source=v4l2: the frame grabber (hal/v4l2, docs/v4l2.md)
    std::string device = "/dev/video0";   // a /dev/v4l/by-id name survives re-enumeration
    std::int32_t input = -1;              // VIDIOC_S_INPUT index; -1 leaves the driver's
    std::int32_t standard = 0;            // 0 leave, 1 NTSC, 2 PAL
    std::int32_t poll_timeout_ms = 3;     // longest wait for a frame inside the capture stage
    std::int32_t buffer_count = 4;
    std::int64_t timestamp_offset_us = 0; // added to the driver's stamp (about -16000: mid-exposure)
    // source=sim-odometry: where the robot stands in the field when its odometry is reset (at
    // connect), and where the virtual ball rests. Defaults as the simulator's reset: the field
    // centre facing the goal, the ball 60 cm ahead.
    double start_x_cm = 0, start_y_cm = 0, start_theta_deg = 0;
    double ball_x_cm = 60, ball_y_cm = 0;
};

struct RobotConfig {
    // "sim"; "emulator" (the real serial driver against an in-process Pioneer emulator on a
    // pty, rehearsal); or the serial device of the Pioneer (P2OS), e.g. /dev/ttyS0.
    std::string port = "sim";
    std::int64_t baud = 9600;
    std::int64_t link_timeout_us = 500000;  // no SIP for this long: safe state, reconnect
    bool use_vel2 = false;             // VEL2 wheel speeds instead of VEL + RVEL
    std::int64_t stale_timeout_us = 1000000;  // reports not advancing this long: safe state
    bool simulated() const { return port == "sim"; }
    bool emulated() const { return port == "emulator"; }
};

struct BehaviorsSection {
    behaviors::BehaviorConfig params;
    std::string avoid_model = "models/avoid-thesis.j48";  // Weka J48 text, read at start-up
};

struct Config {
    LoopConfig loop;
    CameraConfig camera;
    RobotConfig robot;
    RtConfig rt;                       // real-time set-up and the software watchdog (--realtime)
    vision::VisionConfig vision;
    BehaviorsSection behaviors;
    hal::sim::SimConfig sim;
    // The one camera model, copied into vision and the simulated camera so they always agree.
    void apply_camera_model() {
        vision.camera = camera.model;
        sim.camera.model = camera.model;
    }
};

// Reads path into cfg (which holds the defaults on entry). On any error returns false and puts
// "FILE:LINE: message" in error; cfg is then unspecified and nothing may be started.
bool load_config(const char* path, Config& cfg, std::string& error);
// Same, from text in memory; name stands for the file in messages.
bool load_config_text(const char* name, const std::string& text, Config& cfg, std::string& error);

// Writes every key with its current value, type, range and help, as a commented INI file.
void print_config_reference(std::FILE* out, const Config& cfg);

}  // namespace fw
