// Binary PPM (P6, maxval 255) frames: read and written without any image library, so the
// onboard build can replay and save frames. A frame is 160 x 120, or an integer multiple of it
// per axis (box-filtered down, as the V4L2 grabber does).
#pragma once
#include <string>

#include "vision/image.hpp"

namespace hal::replay {

// false with "PATH: byte N: what" in error. Reads the file into a static buffer of at most
// 640 x 480 pixels, through open/read (no allocation unless it fails).
bool read_ppm(const char* path, vision::CaptureImage& out, std::string& error);
bool write_ppm(const char* path, const vision::CaptureImage& im, std::string& error);

}  // namespace hal::replay
