// Firmware configuration: one struct with every setting, read from an INI file with inih.
// Every key is declared once in the table in config.cpp (section, key, type, range, help).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "vision/camera_model.hpp"

namespace fw {

struct LoopConfig {
    std::int64_t period_us = 58824;   // 17 Hz
    std::int64_t cycles = 0;          // 0 = run until stopped (or until the job ends)
    bool realtime = false;            // real monotonic clock instead of the simulated one
    std::int64_t telemetry_every = 17;  // telemetry stage rate divider (once a second at 17 Hz)
};

enum class CameraSource : std::int32_t { sim = 0, sim_odometry = 1 };
struct CameraConfig {
    CameraSource source = CameraSource::sim;
    vision::CameraModel model;
};

enum class RobotPort : std::int32_t { sim = 0, serial = 1 };
struct RobotConfig {
    RobotPort port = RobotPort::sim;
    std::string device = "/dev/ttyS0";
    std::int64_t baud = 9600;
};

struct Config {
    LoopConfig loop;
    CameraConfig camera;
    RobotConfig robot;
};

// Reads path into cfg (which holds the defaults on entry). On any error returns false and puts
// "FILE:LINE: message" in error; cfg is then unspecified and nothing may be started.
bool load_config(const char* path, Config& cfg, std::string& error);
// Same, from text in memory; name stands for the file in messages.
bool load_config_text(const char* name, const std::string& text, Config& cfg, std::string& error);

// Writes every key with its current value, type, range and help, as a commented INI file.
void print_config_reference(std::FILE* out, const Config& cfg);

}  // namespace fw
