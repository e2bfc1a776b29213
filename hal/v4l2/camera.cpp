// V4L2 streaming grabber (see camera.hpp): open and negotiate once, then poll / DQBUF / convert /
// QBUF each cycle; every error path ends in a counted, bounded recovery.
#include "hal/v4l2/camera.hpp"

#include <fcntl.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hal::v4l2 {
namespace {

constexpr int kEintrRetries = 8;  // a signal storm must not turn into an unbounded loop
constexpr std::uint32_t kCapture = V4L2_BUF_TYPE_VIDEO_CAPTURE;

void copy_cstr(char* dst, std::size_t cap, const std::uint8_t* src, std::size_t src_cap) {
    std::size_t i = 0;
    for (; i + 1 < cap && i < src_cap && src[i]; ++i) dst[i] = static_cast<char>(src[i]);
    dst[i] = '\0';
}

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

bool V4l2Camera::try_open(Micros) {
    teardown();
    incompatible_ = false;
    const char* path = settings_.device.c_str();
    const int fd = sys_.open(path, O_RDWR | O_NONBLOCK);
    if (fd < 0) {
        fail("open", errno);
        return false;
    }
    fd_ = fd;
    struct stat st {};
    if (sys_.fstat(fd_, &st) < 0) {
        fail("fstat", errno);
        teardown();
        return false;
    }
    if (!S_ISCHR(st.st_mode)) {
        refuse("not a character device (a V4L2 node is /dev/videoN)");
        teardown();
        return false;
    }

    v4l2_capability cap{};
    if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) {
        const int e = errno;
        if (e == EINVAL || e == ENOTTY)
            refuse("VIDIOC_QUERYCAP refused: not a V4L2 device");
        else
            fail("VIDIOC_QUERYCAP", e);
        teardown();
        return false;
    }
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    neg_ = V4l2Negotiated{};
    neg_.device_caps = caps;
    copy_cstr(neg_.driver, sizeof neg_.driver, cap.driver, sizeof cap.driver);
    copy_cstr(neg_.card, sizeof neg_.card, cap.card, sizeof cap.card);
    copy_cstr(neg_.bus_info, sizeof neg_.bus_info, cap.bus_info, sizeof cap.bus_info);
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
        char m[128];
        std::snprintf(m, sizeof m,
                      "device_caps 0x%08x lack %s (need VIDEO_CAPTURE and STREAMING)", caps,
                      (caps & V4L2_CAP_VIDEO_CAPTURE) ? "STREAMING" : "VIDEO_CAPTURE");
        refuse(m);
        teardown();
        return false;
    }
    if (!settings_.bus_info.empty() && settings_.bus_info != neg_.bus_info) {
        char m[128];
        std::snprintf(m, sizeof m, "bus_info is \"%s\", settings want \"%s\"", neg_.bus_info,
                      settings_.bus_info.c_str());
        refuse(m);
        teardown();
        return false;
    }

    if (settings_.input >= 0) {
        int idx = settings_.input;
        if (xioctl(VIDIOC_S_INPUT, &idx) < 0) {
            fail("VIDIOC_S_INPUT", errno);
            incompatible_ = true;
            teardown();
            return false;
        }
    }
    int cur_input = 0;
    if (xioctl(VIDIOC_G_INPUT, &cur_input) == 0) {
        v4l2_input in{};
        in.index = static_cast<std::uint32_t>(cur_input);
        if (xioctl(VIDIOC_ENUMINPUT, &in) == 0 && (in.status & V4L2_IN_ST_NO_SIGNAL))
            ++counters_.no_signal;  // not fatal: the camera may be switched on after the robot
    }
    if (settings_.standard != TvStandard::none) {
        v4l2_std_id id = settings_.standard == TvStandard::ntsc ? V4L2_STD_NTSC : V4L2_STD_PAL;
        if (xioctl(VIDIOC_S_STD, &id) < 0) {
            fail("VIDIOC_S_STD", errno);
            incompatible_ = true;
            teardown();
            return false;
        }
    }

    if (!negotiate_format() || !setup_buffers() || !start_stream()) {
        teardown();
        return false;
    }
    ++counters_.opens;
    eio_streak_ = 0;
    have_seq_ = false;
    seq_base_ = next_out_seq_;
    backoff_us_ = 0;
    err_[0] = '\0';
    return true;
}

bool V4l2Camera::negotiate_format() {
    constexpr int kMaxFormats = 32;
    std::uint32_t offered[kMaxFormats];
    int n_offered = 0;
    for (std::uint32_t i = 0; i < 64; ++i) {
        v4l2_fmtdesc d{};
        d.index = i;
        d.type = kCapture;
        if (xioctl(VIDIOC_ENUM_FMT, &d) < 0) {
            if (errno == EINVAL) break;  // end of the list
            fail("VIDIOC_ENUM_FMT", errno);
            return false;
        }
        if (n_offered < kMaxFormats) offered[n_offered++] = d.pixelformat;
    }
    std::uint32_t chosen = 0;
    for (std::uint32_t want : settings_.formats) {
        for (int i = 0; want != 0 && chosen == 0 && i < n_offered; ++i)
            if (offered[i] == want) chosen = want;
    }
    if (chosen == 0) {
        char m[200];
        int k = std::snprintf(m, sizeof m, "VIDIOC_ENUM_FMT: driver offers");
        char fc[5];
        for (int i = 0; i < n_offered && k < static_cast<int>(sizeof m) - 8; ++i)
            k += std::snprintf(m + k, sizeof m - static_cast<std::size_t>(k), " %s",
                               fourcc_str(offered[i], fc));
        if (n_offered == 0 && k < static_cast<int>(sizeof m))
            std::snprintf(m + k, sizeof m - static_cast<std::size_t>(k), " nothing");
        else if (k < static_cast<int>(sizeof m))
            std::snprintf(m + k, sizeof m - static_cast<std::size_t>(k),
                          "; none is BGR3/YUYV/RGB3 from the settings' list");
        refuse(m);
        return false;
    }

    v4l2_format f{};
    f.type = kCapture;
    f.fmt.pix.width = static_cast<std::uint32_t>(settings_.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(settings_.height);
    f.fmt.pix.pixelformat = chosen;
    f.fmt.pix.field = V4L2_FIELD_ANY;  // <= 240 lines: the driver picks one field, no combing
    if (xioctl(VIDIOC_S_FMT, &f) < 0) {
        const int e = errno;
        fail(e == EBUSY ? "VIDIOC_S_FMT (is another program streaming from it?)" : "VIDIOC_S_FMT",
             e);
        return false;
    }
    // S_FMT adjusts instead of failing: everything below is the driver's answer.
    const v4l2_pix_format& p = f.fmt.pix;
    PixFmt pf;
    char fc[5];
    if (!pixfmt_from_fourcc(p.pixelformat, pf)) {
        char m[128];
        std::snprintf(m, sizeof m, "VIDIOC_S_FMT: driver switched to %s, which is not decoded",
                      fourcc_str(p.pixelformat, fc));
        refuse(m);
        return false;
    }
    layout_ = FrameLayout{};
    layout_.format = pf;
    layout_.width = static_cast<int>(p.width);
    layout_.height = static_cast<int>(p.height);
    layout_.bytesperline = static_cast<int>(p.bytesperline);
    char why[160];
    if (!plan_layout(layout_, why, sizeof why)) {
        char m[200];
        std::snprintf(m, sizeof m, "VIDIOC_S_FMT: %s", why);
        refuse(m);
        return false;
    }
    if (p.sizeimage < min_frame_bytes(layout_)) {
        char m[128];
        std::snprintf(m, sizeof m, "VIDIOC_S_FMT: sizeimage %u is smaller than %zu", p.sizeimage,
                      min_frame_bytes(layout_));
        refuse(m);
        return false;
    }
    neg_.pixelformat = p.pixelformat;
    neg_.width = layout_.width;
    neg_.height = layout_.height;
    neg_.bytesperline = layout_.bytesperline;
    neg_.sizeimage = p.sizeimage;
    neg_.field = p.field;

    v4l2_streamparm sp{};
    sp.type = kCapture;
    if (xioctl(VIDIOC_G_PARM, &sp) == 0 && (sp.parm.capture.capability & V4L2_CAP_TIMEPERFRAME)) {
        if (settings_.interval_den != 0) {
            sp.parm.capture.timeperframe.numerator = settings_.interval_num;
            sp.parm.capture.timeperframe.denominator = settings_.interval_den;
            if (xioctl(VIDIOC_S_PARM, &sp) < 0) {
                fail("VIDIOC_S_PARM", errno);
                return false;
            }
        }
        neg_.interval_num = sp.parm.capture.timeperframe.numerator;
        neg_.interval_den = sp.parm.capture.timeperframe.denominator;
    }
    return true;
}

bool V4l2Camera::setup_buffers() {
    v4l2_requestbuffers rb{};
    rb.count = static_cast<std::uint32_t>(settings_.buffer_count);
    rb.type = kCapture;
    rb.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_REQBUFS, &rb) < 0) {
        const int e = errno;
        fail(e == EINVAL ? "VIDIOC_REQBUFS: no memory-mapped streaming" : "VIDIOC_REQBUFS", e);
        incompatible_ = e == EINVAL;
        return false;
    }
    buffers_allocated_ = rb.count > 0;
    neg_.buffers = static_cast<int>(rb.count);
    if (rb.count < 2) {
        char m[96];
        std::snprintf(m, sizeof m, "VIDIOC_REQBUFS: driver granted %u buffers, 2 needed",
                      rb.count);
        refuse(m);
        return false;
    }
    // Extra buffers the driver insists on stay unmapped and unqueued (allowed by the API).
    const int n = rb.count > static_cast<std::uint32_t>(kMaxBuffers) ? kMaxBuffers
                                                                     : static_cast<int>(rb.count);
    for (int i = 0; i < n; ++i) {
        v4l2_buffer b{};
        b.type = kCapture;
        b.memory = V4L2_MEMORY_MMAP;
        b.index = static_cast<std::uint32_t>(i);
        if (xioctl(VIDIOC_QUERYBUF, &b) < 0) {
            fail("VIDIOC_QUERYBUF", errno);
            return false;
        }
        if (b.length < min_frame_bytes(layout_)) {
            char m[96];
            std::snprintf(m, sizeof m, "VIDIOC_QUERYBUF: buffer %d holds %u bytes, a frame %zu", i,
                          b.length, min_frame_bytes(layout_));
            refuse(m);
            return false;
        }
        void* a = sys_.mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                            static_cast<off_t>(b.m.offset));
        if (a == MAP_FAILED) {
            fail("mmap", errno);
            return false;
        }
        buffers_[i] = Buffer{a, b.length};
        n_buffers_ = i + 1;
    }
    return true;
}

bool V4l2Camera::start_stream() {
    for (int i = 0; i < n_buffers_; ++i) {
        if (!queue(i)) {
            fail("VIDIOC_QBUF", errno);
            return false;
        }
    }
    std::uint32_t t = kCapture;
    if (xioctl(VIDIOC_STREAMON, &t) < 0) {
        fail("VIDIOC_STREAMON", errno);
        return false;
    }
    streaming_ = true;
    return true;
}

CaptureStatus V4l2Camera::lose_device(const char* what, int err, Micros now_us) {
    fail(what, err);
    ++counters_.device_lost;
    teardown();
    backoff_us_ = settings_.reopen_first_us;
    next_open_us_ = now_us + backoff_us_;
    return CaptureStatus::device_lost;
}

CaptureStatus V4l2Camera::recover_stream(Micros now_us) {
    if (++eio_streak_ >= settings_.eio_reopen_after) {
        char m[200];
        std::snprintf(m, sizeof m, "%d stream errors in a row, reopening (last: %.140s)",
                      eio_streak_, err_);
        return lose_device(m, 0, now_us);
    }
    ++counters_.stream_restarts;
    std::uint32_t t = kCapture;
    if (xioctl(VIDIOC_STREAMOFF, &t) < 0) return lose_device("VIDIOC_STREAMOFF", errno, now_us);
    streaming_ = false;
    // STREAMOFF returned every buffer to us and restarts the driver's sequence numbering.
    have_seq_ = false;
    seq_base_ = next_out_seq_;
    if (!start_stream()) return lose_device("restarting the stream", errno, now_us);
    return CaptureStatus::corrupt;
}

CaptureStatus V4l2Camera::capture(CameraFrame& out, Micros now_us) {
    if (fd_ < 0) {
        if (!wanted_ || now_us < next_open_us_) {
            ++counters_.lost_calls;
            return CaptureStatus::device_lost;
        }
        if (!try_open(now_us)) {
            ++counters_.open_failures;
            ++counters_.lost_calls;
            backoff_us_ = backoff_us_ == 0 ? settings_.reopen_first_us : 2 * backoff_us_;
            if (backoff_us_ > settings_.reopen_max_us) backoff_us_ = settings_.reopen_max_us;
            next_open_us_ = now_us + backoff_us_;
            return CaptureStatus::device_lost;
        }
    }

    pollfd pfd{fd_, POLLIN, 0};
    int r = -1;
    for (int i = 0; i <= kEintrRetries; ++i) {
        // After a signal, only look again: the wait budget was spent.
        r = sys_.poll(&pfd, 1, i == 0 ? settings_.poll_timeout_ms : 0);
        if (r >= 0 || errno != EINTR) break;
        ++counters_.eintr_retries;
    }
    if (r < 0) return lose_device("poll", errno, now_us);
    if (r == 0) {
        ++counters_.timeouts;
        return CaptureStatus::timeout;
    }
    if (pfd.revents & (POLLHUP | POLLNVAL))
        return lose_device("poll: POLLHUP (unplugged?)", 0, now_us);

    // Take every finished buffer, keep the newest, give the older ones straight back.
    int held = -1;
    v4l2_buffer hb{};
    bool saw_bad = false;
    for (int i = 0; i <= n_buffers_; ++i) {
        v4l2_buffer b{};
        b.type = kCapture;
        b.memory = V4L2_MEMORY_MMAP;
        if (xioctl(VIDIOC_DQBUF, &b) < 0) {
            const int e = errno;
            if (e == EAGAIN) break;
            // A held buffer needs no requeue: STREAMOFF (restart) or close reclaims it.
            if (e == ENODEV) return lose_device("VIDIOC_DQBUF", e, now_us);
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_DQBUF", e);
            return recover_stream(now_us);
        }
        if (have_seq_) {
            const std::uint32_t gap = b.sequence - last_seq_ - 1u;
            if (gap < 0x80000000u) counters_.frames_dropped += gap;
        }
        have_seq_ = true;
        last_seq_ = b.sequence;
        int give_back = -1;
        if (b.index >= static_cast<std::uint32_t>(n_buffers_)) {
            saw_bad = true;  // never queued by us: a driver bug; nothing to requeue
        } else if (b.flags & V4L2_BUF_FLAG_ERROR) {
            ++counters_.error_flag;
            saw_bad = true;
            give_back = static_cast<int>(b.index);
        } else if (b.bytesused < min_frame_bytes(layout_)) {
            ++counters_.short_frames;
            saw_bad = true;
            give_back = static_cast<int>(b.index);
        } else {
            if (held >= 0) {
                ++counters_.frames_stale;
                give_back = held;
            }
            held = static_cast<int>(b.index);
            hb = b;
        }
        if (give_back >= 0 && !queue(give_back)) {
            const int e = errno;
            if (e == ENODEV) return lose_device("VIDIOC_QBUF", e, now_us);
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_QBUF", e);
            return recover_stream(now_us);
        }
    }

    if (held < 0) {
        if (saw_bad) return CaptureStatus::corrupt;
        if (pfd.revents & POLLERR) {
            // POLLERR with the device still there: nothing queued or the stream stopped.
            ++counters_.poll_errors;
            fail("poll: POLLERR", 0);
            return recover_stream(now_us);
        }
        ++counters_.timeouts;
        return CaptureStatus::timeout;
    }

    convert_frame(static_cast<const std::uint8_t*>(buffers_[held].addr), layout_, out.image);
    if ((hb.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
        const Micros ts_us = static_cast<Micros>(hb.timestamp.tv_sec) * 1000000 +
                             static_cast<Micros>(hb.timestamp.tv_usec);
        Micros age_us = sys_.monotonic_us() - ts_us;
        if (age_us < 0) age_us = 0;
        out.t_capture_us = now_us - age_us + settings_.timestamp_offset_us;
    } else {
        ++counters_.ts_not_monotonic;
        out.t_capture_us = now_us + settings_.timestamp_offset_us;
    }
    out.sequence = seq_base_ + hb.sequence;
    next_out_seq_ = out.sequence + 1;
    ++counters_.frames_ok;
    eio_streak_ = 0;
    if (!queue(held)) {
        // The frame itself is good; the queue is repaired now and the next call sees the result.
        const int e = errno;
        if (e == ENODEV) {
            lose_device("VIDIOC_QBUF", e, now_us);
        } else {
            if (e == EIO) ++counters_.eio;
            fail("VIDIOC_QBUF", e);
            recover_stream(now_us);
        }
    }
    return CaptureStatus::ok;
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
