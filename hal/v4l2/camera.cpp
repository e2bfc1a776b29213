// V4L2 streaming grabber (see camera.hpp): settings check, the device's life (open with its
// backoff, close, teardown), ioctls retried on EINTR, failures and the counters line. Opening
// and negotiation: camera_open.cpp; the cycle's capture and its recoveries: camera_stream.cpp.
#include "hal/v4l2/camera.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hal::v4l2 {
namespace {

const char* error_text(int err, char* buf, std::size_t len) {
    // GNU strerror_r: returns a static string or fills buf; never allocates.
    return strerror_r(err, buf, len);
}

}  // namespace

const char* check_settings(const V4l2Settings& s) {
    if (s.device.empty()) return "device: empty path";
    if (s.width <= 0 || s.height <= 0 || s.width > 4096 || s.height > 4096)
        return "width/height: must be 1..4096";
    if (s.formats[0] == 0) return "formats: the preference list is empty";
    for (std::uint32_t f : s.formats) {
        PixFmt p;
        if (f != 0 && !pixfmt_from_fourcc(f, p))
            return "formats: only BGR24, YUYV and RGB24 are decoded";
    }
    if (s.input < -1) return "input: -1 (leave) or an input index";
    if ((s.interval_num == 0) != (s.interval_den == 0))
        return "interval_num/interval_den: both 0 (leave) or both set";
    if (s.poll_timeout_ms < 0 || s.poll_timeout_ms > 10)
        return "poll_timeout_ms: 0..10 (capture must not stall the 17 Hz cycle)";
    if (s.buffer_count < 2 || s.buffer_count > V4l2Camera::kMaxBuffers)
        return "buffer_count: 2..8";
    if (s.eio_reopen_after < 1) return "eio_reopen_after: at least 1";
    if (s.reopen_first_us <= 0 || s.reopen_max_us < s.reopen_first_us)
        return "reopen_first_us/reopen_max_us: 0 < first <= max";
    return "";
}

V4l2Camera::V4l2Camera(const V4l2Settings& s, Sys& sys) : settings_(s), sys_(sys) {
    const char* why = check_settings(s);
    if (*why) throw std::invalid_argument(std::string("v4l2 camera settings: ") + why);
}

V4l2Camera::~V4l2Camera() { teardown(); }

void V4l2Camera::refuse(const char* what) {
    fail(what, 0);
    incompatible_ = true;
}

void V4l2Camera::fail(const char* what, int err) {
    char eb[96];
    if (err != 0)
        std::snprintf(err_, sizeof err_, "%s: %s: %s", settings_.device.c_str(), what,
                      error_text(err, eb, sizeof eb));
    else
        std::snprintf(err_, sizeof err_, "%s: %s", settings_.device.c_str(), what);
}

int V4l2Camera::xioctl(unsigned long request, void* arg) {
    int r = -1;
    for (int i = 0; i <= kEintrRetries; ++i) {
        r = sys_.ioctl(fd_, request, arg);
        if (r >= 0 || errno != EINTR) return r;
        ++counters_.eintr_retries;
    }
    return r;  // still EINTR after the retries: the caller treats it as an error
}

bool V4l2Camera::queue(int index) {
    v4l2_buffer b{};
    b.type = kCapture;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(index);
    return xioctl(VIDIOC_QBUF, &b) == 0;
}

bool V4l2Camera::open(Micros now_us) {
    wanted_ = true;
    backoff_us_ = 0;
    if (try_open(now_us)) return true;
    ++counters_.open_failures;
    backoff_us_ = settings_.reopen_first_us;
    next_open_us_ = now_us + backoff_us_;
    return false;
}

void V4l2Camera::close() {
    wanted_ = false;
    teardown();
}

void V4l2Camera::teardown() {
    if (fd_ >= 0 && streaming_) {
        std::uint32_t t = kCapture;
        xioctl(VIDIOC_STREAMOFF, &t);  // best effort: after an unplug this fails with ENODEV
    }
    streaming_ = false;
    for (int i = 0; i < n_buffers_; ++i) sys_.munmap(buffers_[i].addr, buffers_[i].length);
    n_buffers_ = 0;
    if (fd_ >= 0 && buffers_allocated_) {
        v4l2_requestbuffers rb{};
        rb.count = 0;
        rb.type = kCapture;
        rb.memory = V4L2_MEMORY_MMAP;
        xioctl(VIDIOC_REQBUFS, &rb);
    }
    buffers_allocated_ = false;
    if (fd_ >= 0) sys_.close(fd_);
    fd_ = -1;
}

const char* V4l2Camera::format_counters(char* buf, std::size_t len) const {
    const V4l2Counters& c = counters_;
    std::snprintf(buf, len,
                  "frames_ok=%llu timeouts=%llu stale=%llu dropped=%llu error_flag=%llu "
                  "short=%llu eintr=%llu eio=%llu poll_errors=%llu restarts=%llu lost=%llu "
                  "opens=%llu open_failures=%llu lost_calls=%llu ts_not_monotonic=%llu "
                  "no_signal=%llu",
                  (unsigned long long)c.frames_ok, (unsigned long long)c.timeouts,
                  (unsigned long long)c.frames_stale, (unsigned long long)c.frames_dropped,
                  (unsigned long long)c.error_flag, (unsigned long long)c.short_frames,
                  (unsigned long long)c.eintr_retries, (unsigned long long)c.eio,
                  (unsigned long long)c.poll_errors, (unsigned long long)c.stream_restarts,
                  (unsigned long long)c.device_lost, (unsigned long long)c.opens,
                  (unsigned long long)c.open_failures, (unsigned long long)c.lost_calls,
                  (unsigned long long)c.ts_not_monotonic, (unsigned long long)c.no_signal);
    return buf;
}

}  // namespace hal::v4l2
