// Names of HAL status codes, for logs and stats.
#include "hal/frame_source.hpp"
#include "hal/robot_base.hpp"

namespace hal {

const char* capture_status_name(CaptureStatus s) {
    switch (s) {
        case CaptureStatus::ok: return "ok";
        case CaptureStatus::timeout: return "timeout";
        case CaptureStatus::dropped: return "dropped";
        case CaptureStatus::corrupt: return "corrupt";
        case CaptureStatus::device_lost: return "device_lost";
    }
    return "?";
}

const char* base_status_name(BaseStatus s) {
    switch (s) {
        case BaseStatus::ok: return "ok";
        case BaseStatus::link_down: return "link_down";
        case BaseStatus::fault: return "fault";
    }
    return "?";
}

}  // namespace hal
