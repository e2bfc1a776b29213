// V4L2 grabber, opening: capabilities, input and standard, the format and frame interval the
// driver agrees to (read back), the mmap buffers and STREAMON. Done once per (re)open, never in
// a cycle's capture.
#include "hal/v4l2/camera.hpp"

#include <fcntl.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::v4l2 {
namespace {

void copy_cstr(char* dst, std::size_t cap, const std::uint8_t* src, std::size_t src_cap) {
    std::size_t i = 0;
    for (; i + 1 < cap && i < src_cap && src[i]; ++i) dst[i] = static_cast<char>(src[i]);
    dst[i] = '\0';
}

}  // namespace

// The open node is a V4L2 capture device with streaming (and the bus_info asked for); its
// identity into neg_. false after fail() or refuse(); the caller tears down.
bool V4l2Camera::check_device() {
    struct stat st {};
    if (sys_.fstat(fd_, &st) < 0) {
        fail("fstat", errno);
        return false;
    }
    if (!S_ISCHR(st.st_mode)) {
        refuse("not a character device (a V4L2 node is /dev/videoN)");
        return false;
    }

    v4l2_capability cap{};
    if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) {
        const int e = errno;
        if (e == EINVAL || e == ENOTTY)
            refuse("VIDIOC_QUERYCAP refused: not a V4L2 device");
        else
            fail("VIDIOC_QUERYCAP", e);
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
        return false;
    }
    if (!settings_.bus_info.empty() && settings_.bus_info != neg_.bus_info) {
        char m[128];
        std::snprintf(m, sizeof m, "bus_info is \"%s\", settings want \"%s\"", neg_.bus_info,
                      settings_.bus_info.c_str());
        refuse(m);
        return false;
    }
    return true;
}

// The input and TV standard the settings ask for (a missing signal is counted, not fatal).
// false (incompatible) when the driver refuses them; the caller tears down.
bool V4l2Camera::select_input() {
    if (settings_.input >= 0) {
        int idx = settings_.input;
        if (xioctl(VIDIOC_S_INPUT, &idx) < 0) {
            fail("VIDIOC_S_INPUT", errno);
            incompatible_ = true;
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
            return false;
        }
    }
    return true;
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
    if (!check_device() || !select_input() || !negotiate_format() || !setup_buffers() || !start_stream()) {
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

// The first of the settings' formats that the driver offers (ENUM_FMT): false (refused, naming
// what it offers) when none is.
bool V4l2Camera::choose_format(std::uint32_t& chosen) {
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
    chosen = 0;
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
    return true;
}

// The frame interval the settings ask for, where the driver has TIMEPERFRAME; what it agreed
// to into neg_.
bool V4l2Camera::set_interval() {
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

bool V4l2Camera::negotiate_format() {
    std::uint32_t chosen = 0;
    if (!choose_format(chosen)) return false;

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
    return set_interval();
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

}  // namespace hal::v4l2
