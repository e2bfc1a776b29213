// Frame-source interface: the V4L2 grabber, the simulated camera and fault wrappers implement it.
#pragma once
#include <cstdint>

#include "hal/clock.hpp"
#include "vision/image.hpp"

namespace hal {

struct CameraFrame {
    Micros t_capture_us = 0;   // mid-exposure time on the firmware's clock
    std::uint32_t sequence = 0;
    vision::CaptureImage image;
};

enum class CaptureStatus : std::uint8_t { ok, timeout, dropped, corrupt, device_lost };
const char* capture_status_name(CaptureStatus s);

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // Fills out with the newest frame at time now_us. Anything but ok leaves out unspecified.
    virtual CaptureStatus capture(CameraFrame& out, Micros now_us) = 0;
};

}  // namespace hal
