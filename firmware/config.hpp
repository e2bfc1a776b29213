// Firmware configuration: one struct with every setting, read from an INI file with inih.
// Every key is declared once in the table in config.cpp (section, key, type, range, help).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "behaviors/config.hpp"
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

enum class CameraSource : std::int32_t { sim = 0 };
struct CameraConfig {
    CameraSource source = CameraSource::sim;
    vision::CameraModel model;
};

struct RobotConfig {
    std::string port = "sim";          // "sim", or the serial device of the Pioneer (P2OS)
    std::int64_t baud = 9600;
    std::int64_t link_timeout_us = 500000;  // no SIP for this long: safe state, reconnect
    bool use_vel2 = false;             // VEL2 wheel speeds instead of VEL + RVEL
    bool simulated() const { return port == "sim"; }
};

struct BehaviorsSection {
    behaviors::BehaviorConfig params;
    std::string avoid_model = "models/avoid-thesis.j48";  // Weka J48 text, read at start-up
};

struct Config {
    LoopConfig loop;
    CameraConfig camera;
    RobotConfig robot;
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
