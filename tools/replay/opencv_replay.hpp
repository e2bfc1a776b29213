// Development-build replay: PNG (and JPEG) frame files and video files through OpenCV, added to
// hal/replay's registry. Tools and tests call register_opencv_replay() once at start-up; the
// onboard binary never links this (it replays PPM directories and recorder logs).
#pragma once
#include <string>

#include "vision/image.hpp"

namespace tools {

void register_opencv_replay();

// Writes a capture image as PNG (RGB order kept). false with the reason in error.
bool write_png(const std::string& path, const vision::CaptureImage& im, std::string& error);

}  // namespace tools
