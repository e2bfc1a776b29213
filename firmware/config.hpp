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
// replay: recorded frames (hal/replay: a directory of PPM files, PNG and video in a development
// build, a recorder log), written source=replay:PATH.
enum class CameraSource : std::int32_t { sim = 0, sim_odometry = 1, v4l2 = 2, replay = 3 };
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
    std::string replay_path;              // source=replay: what to play (docs/replay.md)
};

struct RobotConfig {
    // "sim"; "emulator" (the real serial driver against an in-process Pioneer emulator on a
    // pty, rehearsal); "none" (no base: commands kept, not sent); or the serial device of the
    // Pioneer (P2OS), e.g. /dev/ttyS0.
    std::string port = "sim";
    std::int64_t baud = 9600;
    std::int64_t link_timeout_us = 500000;  // no SIP for this long: safe state, reconnect
    bool use_vel2 = false;             // VEL2 wheel speeds instead of VEL + RVEL
    std::int64_t switch_baud = 38400;  // HOSTBAUD after connect (ARIA's p2dx SwitchToBaudRate), 0 = stay
    std::int32_t sonar = 0;            // off, front, rear, both: the thesis's forward is vision-only
    std::int64_t stale_timeout_us = 1000000;  // reports not advancing this long: safe state
    bool simulated() const { return port == "sim"; }
    bool emulated() const { return port == "emulator"; }
    bool absent() const { return port == "none"; }
};

// The flight recorder (docs/recorder.md): off unless enabled; one binary record a cycle, a frame
// every frame_every cycles, files DIR/soccer-<UTC start>-NNN.log rotated at file_bytes.
struct RecorderConfig {
    bool enabled = false;
    std::string dir = "log";
    std::int64_t file_bytes = 64 << 20;   // a file is closed and the next begun before this size
    std::int64_t ring_bytes = 4 << 20;    // of the fixed ring (hal::log::Recorder::kRingCapacity at most)
    std::int64_t frame_every = 17;        // a 160 x 120 frame every N cycles; 0 = none
    std::int64_t drain_bytes = 256 << 10; // most bytes the telemetry stage writes in one cycle
    std::int64_t flush_every = 17;        // write every N cycles, or...
    std::int64_t flush_bytes = 32 << 10;  // ...as soon as this much waits
};

struct BehaviorsSection {
    behaviors::BehaviorConfig params;
    std::string avoid_model = "models/avoid-thesis.j48";  // Weka J48 text, read at start-up
};

// [viewer] the live view (firmware/live_view.hpp): off, or a UNIX socket path.
struct ViewerConfig {
    std::string socket = "off";
};

struct Config {
    LoopConfig loop;
    CameraConfig camera;
    RobotConfig robot;
    RtConfig rt;                       // real-time set-up and the software watchdog (--realtime)
    vision::VisionConfig vision;
    BehaviorsSection behaviors;
    hal::sim::SimConfig sim;
    RecorderConfig recorder;
    ViewerConfig viewer;
    // The one camera model, copied into vision and the simulated camera so they always agree.
    void apply_camera_model() {
        vision.camera = camera.model;
        sim.camera.model = camera.model;
    }
};

// Reads path into cfg (which holds the defaults on entry). On any error returns false and puts
// "FILE:LINE: message" in error; cfg is then unspecified and nothing may be started. The file
// must be a regular file in the format of firmware/ini_text.hpp (lines up to 4096 bytes, text
// values up to kMaxTextValue); one without a single key = value line is refused unless
// allow_empty (the command line's --defaults).
bool load_config(const char* path, Config& cfg, std::string& error, bool allow_empty = false);
// Same, from text in memory; name stands for the file in messages.
bool load_config_text(const char* name, const std::string& text, Config& cfg, std::string& error,
                      bool allow_empty = false);
constexpr std::size_t kMaxTextValue = 1024;  // bytes of a text value (paths, labels)

// Writes every key with its current value, type, range and help, as a commented INI file that
// load_config reads back to the same values (text values quoted where they need it).
void print_config_reference(std::FILE* out, const Config& cfg);

}  // namespace fw
