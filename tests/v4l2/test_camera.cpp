// The V4L2 grabber against the in-process fake driver: the open sequence and what is refused,
// pixel-exact frames (BGR24, RGB24, YUYV, padded rows, integer downscale), and every runtime
// path (timeout, EINTR, ERROR flag, short frames, sequence gaps, timestamps, EIO restart and
// reopen, POLLERR, unplug with backoff), each with its counter; no allocation after open.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "hal/v4l2/camera.hpp"
#include "tests/alloc/alloc_counter.hpp"
#include "tests/v4l2/fake_v4l2.hpp"

using namespace hal::v4l2;
using fake_v4l2::DeviceConfig;
using fake_v4l2::FakeDriver;
using hal::CaptureStatus;

namespace {

std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

// The documented conversion, written out independently of the grabber's code.
vision::Rgb8 ref_yuv(int y, int u, int v) {
    const int c = 298 * (y - 16), d = u - 128, e = v - 128;
    return {clamp8((c + 409 * e + 128) >> 8), clamp8((c - 100 * d - 208 * e + 128) >> 8),
            clamp8((c + 516 * d + 128) >> 8)};
}

// What output pixel (ox, oy) must be for frame n when the driver delivers kx x ky times 160x120.
vision::Rgb8 expected(std::uint32_t fourcc, std::uint32_t n, int ox, int oy, int kx, int ky) {
    int s[3] = {0, 0, 0};
    for (int dy = 0; dy < ky; ++dy)
        for (int dx = 0; dx < kx; ++dx) {
            const int x = ox * kx + dx, y = oy * ky + dy;
            vision::Rgb8 c;
            if (fourcc == V4L2_PIX_FMT_YUYV)
                c = ref_yuv(fake_v4l2::pattern_y(n, x, y), fake_v4l2::pattern_u(n, x / 2, y),
                            fake_v4l2::pattern_v(n, x / 2, y));
            else
                c = fake_v4l2::pattern_rgb(n, x, y);
            s[0] += c.r; s[1] += c.g; s[2] += c.b;
        }
    const int k = kx * ky;
    return {static_cast<std::uint8_t>((s[0] + k / 2) / k), static_cast<std::uint8_t>((s[1] + k / 2) / k),
            static_cast<std::uint8_t>((s[2] + k / 2) / k)};
}

// Number of output pixels that differ from the expectation (0 = pixel-exact).
int mismatches(const hal::CameraFrame& f, std::uint32_t fourcc, std::uint32_t n, int kx, int ky) {
    if (f.image.width != 160 || f.image.height != 120) return -1;
    int bad = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) {
            const vision::Rgb8 a = f.image.at(x, y), e = expected(fourcc, n, x, y, kx, ky);
            bad += (a.r != e.r || a.g != e.g || a.b != e.b) ? 1 : 0;
        }
    return bad;
}

bool contains(const char* hay, const char* needle) {
    return std::string(hay).find(needle) != std::string::npos;
}

struct Rig {
    explicit Rig(DeviceConfig dc = {}, V4l2Settings st = {})
        : drv(std::move(dc)), s(std::move(st)) {}
    V4l2Camera& make() {
        cam = std::make_unique<V4l2Camera>(s, drv);
        return *cam;
    }
    bool open(hal::Micros now_us = 0) { return make().open(now_us); }
    CaptureStatus grab(hal::Micros now_us = 0) { return cam->capture(*frame, now_us); }

    FakeDriver drv;
    V4l2Settings s;
    std::unique_ptr<V4l2Camera> cam;
    std::unique_ptr<hal::CameraFrame> frame = std::make_unique<hal::CameraFrame>();
};

}  // namespace

// ---- open sequence ---------------------------------------------------------------------------

TEST(V4l2Open, NegotiatesMapsQueuesAndStreams) {
    Rig r;
    ASSERT_TRUE(r.open()) << r.cam->last_error();
    const V4l2Negotiated& n = r.cam->negotiated();
    EXPECT_EQ(n.pixelformat, V4L2_PIX_FMT_BGR24);
    EXPECT_EQ(n.width, 160);
    EXPECT_EQ(n.height, 120);
    EXPECT_EQ(n.bytesperline, 480);
    EXPECT_EQ(n.field, static_cast<std::uint32_t>(V4L2_FIELD_BOTTOM));  // one field at 120 lines
    EXPECT_EQ(n.buffers, 4);
    EXPECT_STREQ(n.driver, "fakegrab");
    EXPECT_STREQ(n.bus_info, "PCI:0000:03:00.0");
    EXPECT_TRUE(r.drv.opened_nonblocking);
    EXPECT_TRUE(r.drv.streaming());
    EXPECT_EQ(r.drv.mapped(), 4);
    EXPECT_EQ(r.drv.queued(), 4);
    EXPECT_EQ(r.cam->counters().opens, 1u);
    EXPECT_STREQ(r.cam->last_error(), "");
}

TEST(V4l2Open, CloseUnmapsFreesAndStopsRetrying) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.cam->close();
    EXPECT_EQ(r.drv.mapped(), 0);
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.buffers_allocated(), 0);
    const int opens = r.drv.opens;
    EXPECT_EQ(r.grab(10'000'000), CaptureStatus::device_lost);
    EXPECT_EQ(r.drv.opens, opens);  // closed on purpose: no reopen
}

TEST(V4l2Open, RefusesANonCharacterDevice) {
    DeviceConfig dc;
    dc.regular_file = true;
    Rig r(dc);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "not a character device")) << r.cam->last_error();
    EXPECT_TRUE(r.cam->incompatible());
    EXPECT_EQ(r.drv.open_fds(), 0);
}

TEST(V4l2Open, MissingNodeNamesThePath) {
    V4l2Settings s;
    s.device = "/dev/video7";
    Rig r({}, s);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "/dev/video7: open: No such file"))
        << r.cam->last_error();
    EXPECT_FALSE(r.cam->incompatible());  // may still be plugged in
    EXPECT_EQ(r.cam->counters().open_failures, 1u);
}

TEST(V4l2Open, QuerycapRefusedMeansNotV4l2) {
    Rig r;
    r.drv.fail_next(VIDIOC_QUERYCAP, ENOTTY);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "not a V4L2 device")) << r.cam->last_error();
    EXPECT_EQ(r.drv.open_fds(), 0);
}

TEST(V4l2Open, UsesDeviceCapsWhenFlagged) {
    DeviceConfig dc;  // the physical device streams, this node does not (e.g. a metadata node)
    dc.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
    Rig r(dc);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "STREAMING")) << r.cam->last_error();

    DeviceConfig old;  // an old driver without DEVICE_CAPS: capabilities alone count
    old.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    old.device_caps = 0;
    Rig r2(old);
    EXPECT_TRUE(r2.open()) << r2.cam->last_error();
}

TEST(V4l2Open, FormatPreferenceOrderIsHonoured) {
    V4l2Settings s;
    s.formats[0] = V4L2_PIX_FMT_YUYV;
    s.formats[1] = V4L2_PIX_FMT_BGR24;
    s.formats[2] = 0;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    EXPECT_EQ(r.drv.last_sfmt_fourcc, static_cast<std::uint32_t>(V4L2_PIX_FMT_YUYV));
    EXPECT_EQ(r.cam->negotiated().pixelformat, static_cast<std::uint32_t>(V4L2_PIX_FMT_YUYV));
    EXPECT_EQ(r.cam->negotiated().bytesperline, 320);
}

TEST(V4l2Open, NoDecodableFormatListsWhatTheDriverOffers) {
    DeviceConfig dc;
    dc.formats = {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_H264};
    Rig r(dc);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "MJPG H264")) << r.cam->last_error();
    EXPECT_TRUE(r.cam->incompatible());
    EXPECT_EQ(r.drv.s_fmt_calls, 0);
}

TEST(V4l2Open, NonMultipleSizeIsAClearError) {
    DeviceConfig dc;  // a UVC webcam with QCIF and CIF only
    dc.formats = {V4L2_PIX_FMT_YUYV};
    dc.sizes = {{176, 144}, {352, 288}};
    Rig r(dc);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "176x144")) << r.cam->last_error();
    EXPECT_TRUE(contains(r.cam->last_error(), "integer multiple")) << r.cam->last_error();
    EXPECT_TRUE(r.cam->incompatible());
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
}

TEST(V4l2Open, SfmtBusyWhenAnotherProgramOwnsTheQueue) {
    Rig r;
    r.drv.other_owner = true;
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "VIDIOC_S_FMT")) << r.cam->last_error();
    EXPECT_TRUE(contains(r.cam->last_error(), "busy")) << r.cam->last_error();
    EXPECT_FALSE(r.cam->incompatible());  // the other program may stop
}

TEST(V4l2Open, FewerThanTwoBuffersIsFatal) {
    DeviceConfig dc;
    dc.grant = 1;
    Rig r(dc);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "granted 1 buffers")) << r.cam->last_error();
    EXPECT_TRUE(r.cam->incompatible());
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
}

TEST(V4l2Open, DriverChosenBufferCountIsUsedUpToTheCapacity) {
    DeviceConfig dc;
    dc.grant = 6;
    Rig r(dc);
    ASSERT_TRUE(r.open());
    EXPECT_EQ(r.drv.mapped(), 6);
    EXPECT_EQ(r.drv.queued(), 6);

    DeviceConfig big;
    big.grant = 12;
    Rig r2(big);
    ASSERT_TRUE(r2.open());
    EXPECT_EQ(r2.cam->negotiated().buffers, 12);
    EXPECT_EQ(r2.drv.mapped(), V4l2Camera::kMaxBuffers);
    EXPECT_EQ(r2.drv.queued(), V4l2Camera::kMaxBuffers);
}

TEST(V4l2Open, FrameIntervalIsReadBack) {
    V4l2Settings s;
    s.interval_num = 1;
    s.interval_den = 15;
    Rig analog({}, s);  // tied to NTSC
    ASSERT_TRUE(analog.open());
    EXPECT_EQ(analog.cam->negotiated().interval_num, 1001u);
    EXPECT_EQ(analog.cam->negotiated().interval_den, 30000u);

    DeviceConfig uvc;
    uvc.fixed_interval = false;
    Rig webcam(uvc, s);
    ASSERT_TRUE(webcam.open());
    EXPECT_EQ(webcam.cam->negotiated().interval_num, 1u);
    EXPECT_EQ(webcam.cam->negotiated().interval_den, 15u);

    DeviceConfig none;
    none.timeperframe = false;
    Rig plain(none, s);
    ASSERT_TRUE(plain.open()) << plain.cam->last_error();
    EXPECT_EQ(plain.cam->negotiated().interval_den, 0u);
}

TEST(V4l2Open, InputAndStandardAreSet) {
    V4l2Settings s;
    s.input = 1;
    s.standard = TvStandard::ntsc;
    Rig r({}, s);
    ASSERT_TRUE(r.open()) << r.cam->last_error();
    EXPECT_EQ(r.drv.input_set, 1);
    EXPECT_EQ(r.drv.std_set, static_cast<v4l2_std_id>(V4L2_STD_NTSC));

    s.input = 5;
    Rig bad({}, s);
    EXPECT_FALSE(bad.open());
    EXPECT_TRUE(contains(bad.cam->last_error(), "VIDIOC_S_INPUT")) << bad.cam->last_error();

    DeviceConfig uvc;
    uvc.has_std = false;
    V4l2Settings pal;
    pal.standard = TvStandard::pal;
    Rig nostd(uvc, pal);
    EXPECT_FALSE(nostd.open());
    EXPECT_TRUE(contains(nostd.cam->last_error(), "VIDIOC_S_STD")) << nostd.cam->last_error();
}

TEST(V4l2Open, NoSignalIsCountedNotFatal) {
    DeviceConfig dc;
    dc.no_signal = true;
    Rig r(dc);
    ASSERT_TRUE(r.open());
    EXPECT_EQ(r.cam->counters().no_signal, 1u);
}

TEST(V4l2Open, BusInfoMismatchIsRefused) {
    V4l2Settings s;
    s.bus_info = "usb-0000:00:14.0-2";
    Rig r({}, s);
    EXPECT_FALSE(r.open());
    EXPECT_TRUE(contains(r.cam->last_error(), "bus_info")) << r.cam->last_error();
}

TEST(V4l2Open, BadSettingsThrowAtConstruction) {
    FakeDriver drv;
    V4l2Settings s;
    s.poll_timeout_ms = 50;
    EXPECT_THROW(V4l2Camera(s, drv), std::invalid_argument);
    s = V4l2Settings{};
    s.buffer_count = 1;
    EXPECT_THROW(V4l2Camera(s, drv), std::invalid_argument);
    s = V4l2Settings{};
    s.formats[0] = V4L2_PIX_FMT_MJPEG;
    EXPECT_THROW(V4l2Camera(s, drv), std::invalid_argument);
    s = V4l2Settings{};
    s.interval_num = 1;
    EXPECT_THROW(V4l2Camera(s, drv), std::invalid_argument);
    EXPECT_STREQ(check_settings(V4l2Settings{}), "");
}

// ---- frames ------------------------------------------------------------------------------------

struct FormatCase {
    std::uint32_t fourcc;
    int req_w, req_h;  // what the settings ask for (the fake delivers exactly that)
    int pad;
    int kx, ky;
};

class V4l2Pixels : public ::testing::TestWithParam<FormatCase> {};

TEST_P(V4l2Pixels, FrameIsPixelExact) {
    const FormatCase c = GetParam();
    DeviceConfig dc;
    dc.formats = {V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_RGB24};
    dc.bpl_pad = c.pad;
    V4l2Settings s;
    s.formats[0] = c.fourcc;
    s.width = c.req_w;
    s.height = c.req_h;
    Rig r(dc, s);
    ASSERT_TRUE(r.open()) << r.cam->last_error();
    ASSERT_EQ(r.cam->negotiated().width, c.req_w);
    ASSERT_EQ(r.cam->negotiated().height, c.req_h);
    for (std::uint32_t n = 0; n < 3; ++n) {  // the pattern moves with the frame number
        ASSERT_TRUE(r.drv.deliver());
        ASSERT_EQ(r.grab(), CaptureStatus::ok) << r.cam->last_error();
        EXPECT_EQ(r.frame->sequence, n);
        EXPECT_EQ(mismatches(*r.frame, c.fourcc, n, c.kx, c.ky), 0);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, V4l2Pixels,
    ::testing::Values(FormatCase{V4L2_PIX_FMT_BGR24, 160, 120, 0, 1, 1},
                      FormatCase{V4L2_PIX_FMT_BGR24, 160, 120, 32, 1, 1},
                      FormatCase{V4L2_PIX_FMT_RGB24, 160, 120, 8, 1, 1},
                      FormatCase{V4L2_PIX_FMT_YUYV, 160, 120, 0, 1, 1},
                      FormatCase{V4L2_PIX_FMT_YUYV, 160, 120, 64, 1, 1},
                      FormatCase{V4L2_PIX_FMT_BGR24, 320, 240, 16, 2, 2},
                      FormatCase{V4L2_PIX_FMT_YUYV, 640, 480, 0, 4, 4},
                      FormatCase{V4L2_PIX_FMT_BGR24, 640, 240, 0, 4, 2}));

TEST(V4l2Frames, DriverAdjustedSizeIsDownscaled) {
    DeviceConfig dc;  // a webcam that cannot go below 320x240
    dc.formats = {V4L2_PIX_FMT_YUYV};
    dc.sizes = {{320, 240}, {640, 480}};
    Rig r(dc);
    ASSERT_TRUE(r.open()) << r.cam->last_error();
    EXPECT_EQ(r.drv.last_sfmt_w, 160u);  // asked for the capture size ...
    EXPECT_EQ(r.cam->negotiated().width, 320);  // ... and accepted the driver's answer
    ASSERT_TRUE(r.drv.deliver());
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(mismatches(*r.frame, V4L2_PIX_FMT_YUYV, 0, 2, 2), 0);
}

// ---- runtime paths -----------------------------------------------------------------------------

TEST(V4l2Capture, NoFrameIsATimeoutWithTheConfiguredWait) {
    V4l2Settings s;
    s.poll_timeout_ms = 2;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    EXPECT_EQ(r.grab(), CaptureStatus::timeout);
    EXPECT_EQ(r.drv.last_poll_timeout_ms, 2);
    EXPECT_EQ(r.cam->counters().timeouts, 1u);
}

TEST(V4l2Capture, EagainAfterPollIsATimeoutAndTheFrameComesNextTime) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EAGAIN);
    EXPECT_EQ(r.grab(), CaptureStatus::timeout);
    EXPECT_EQ(r.cam->counters().timeouts, 1u);
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, EintrIsRetried) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EINTR, 2);
    r.drv.fail_next_poll(EINTR);
    EXPECT_EQ(r.grab(), CaptureStatus::ok) << r.cam->last_error();
    EXPECT_EQ(r.cam->counters().eintr_retries, 3u);
    EXPECT_EQ(r.drv.last_poll_timeout_ms, 0);  // the retried poll does not wait again
    EXPECT_LE(r.drv.max_poll_timeout_ms, r.s.poll_timeout_ms);
}

TEST(V4l2Capture, NewestFrameWinsOlderOnesAreRequeued) {
    Rig r;
    ASSERT_TRUE(r.open());
    for (int i = 0; i < 3; ++i) r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 2u);
    EXPECT_EQ(mismatches(*r.frame, V4L2_PIX_FMT_BGR24, 2, 1, 1), 0);
    EXPECT_EQ(r.cam->counters().frames_stale, 2u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 0u);
    EXPECT_EQ(r.drv.queued(), 4);
}

TEST(V4l2Capture, ErrorFlagDropsAndRequeues) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver(V4L2_BUF_FLAG_ERROR);
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().error_flag, 1u);
    EXPECT_EQ(r.drv.queued(), 4);
    r.drv.deliver(V4L2_BUF_FLAG_ERROR);
    r.drv.deliver();  // a good frame behind a bad one is delivered
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 2u);
    EXPECT_EQ(r.cam->counters().error_flag, 2u);
    EXPECT_EQ(r.cam->counters().frames_ok, 1u);
}

TEST(V4l2Capture, ShortFrameIsCorrupt) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.short_next(1000);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().short_frames, 1u);
    EXPECT_EQ(r.drv.queued(), 4);
}

TEST(V4l2Capture, SequenceGapsCountDroppedFrames) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    r.drv.lose_frames(3);  // lost in the hardware
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 4u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 3u);
    // The program fell behind: 5 frames into 4 buffers, the fifth has nowhere to go.
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(r.drv.deliver());
    EXPECT_FALSE(r.drv.deliver());
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 8u);
    EXPECT_EQ(r.cam->counters().frames_stale, 3u);
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 10u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 4u);
}

TEST(V4l2Capture, TimestampFromTheBufferOnTheFirmwareClock) {
    V4l2Settings s;
    s.timestamp_offset_us = -16'000;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    r.drv.mono_us = 5'000'000;
    r.drv.deliver();
    r.drv.mono_us += 20'000;  // the frame waited 20 ms in the queue
    ASSERT_EQ(r.grab(777'000), CaptureStatus::ok);
    EXPECT_EQ(r.frame->t_capture_us, 777'000 - 20'000 - 16'000);

    r.drv.monotonic_stamps = false;
    r.drv.deliver();
    ASSERT_EQ(r.grab(900'000), CaptureStatus::ok);
    EXPECT_EQ(r.frame->t_capture_us, 900'000 - 16'000);
    EXPECT_EQ(r.cam->counters().ts_not_monotonic, 1u);
}

TEST(V4l2Capture, EioRestartsTheStream) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    const std::uint32_t before = r.frame->sequence;
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EIO);
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().eio, 1u);
    EXPECT_EQ(r.cam->counters().stream_restarts, 1u);
    EXPECT_EQ(r.drv.streamoffs, 1);
    EXPECT_EQ(r.drv.streamons, 2);
    EXPECT_TRUE(r.drv.streaming());
    EXPECT_EQ(r.drv.queued(), 4);
    EXPECT_TRUE(contains(r.cam->last_error(), "VIDIOC_DQBUF: Input/output error"));
    r.drv.deliver();  // the driver numbers from 0 again; the frame sequence keeps rising
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_GT(r.frame->sequence, before);
    EXPECT_EQ(r.cam->counters().frames_dropped, 0u);
}

TEST(V4l2Capture, RepeatedEioClosesAndReopens) {
    V4l2Settings s;
    s.eio_reopen_after = 3;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    for (int i = 0; i < 2; ++i) {
        r.drv.deliver();
        r.drv.fail_next(VIDIOC_DQBUF, EIO);
        EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    }
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EIO);
    EXPECT_EQ(r.grab(1000), CaptureStatus::device_lost);
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
    EXPECT_EQ(r.grab(1000 + s.reopen_first_us - 1), CaptureStatus::device_lost);
    EXPECT_EQ(r.drv.opens, 1);
    EXPECT_EQ(r.grab(1000 + s.reopen_first_us), CaptureStatus::timeout);  // open, streaming
    EXPECT_EQ(r.drv.opens, 2);
    EXPECT_EQ(r.cam->counters().opens, 2u);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, PollErrWithTheDevicePresentRestarts) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.force_revents = POLLERR;
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().poll_errors, 1u);
    EXPECT_EQ(r.cam->counters().stream_restarts, 1u);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, EnodevFromDqbufIsDeviceLost) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, ENODEV);
    EXPECT_EQ(r.grab(), CaptureStatus::device_lost);
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_TRUE(contains(r.cam->last_error(), "No such device")) << r.cam->last_error();
}

TEST(V4l2Capture, UnplugReopensWithBackoffAtTheSamePath) {
    V4l2Settings s;
    s.reopen_first_us = 100'000;
    s.reopen_max_us = 400'000;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(0), CaptureStatus::ok);

    r.drv.unplug();
    EXPECT_EQ(r.grab(10'000), CaptureStatus::device_lost);  // POLLERR|POLLHUP
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
    const int opens = r.drv.opens;
    // Retries at +100 ms, then +200, +400, +400 (capped) while the node is gone.
    hal::Micros t = 10'000;
    const hal::Micros waits[] = {100'000, 200'000, 400'000, 400'000};
    for (std::uint64_t i = 0; i < 4; ++i) {
        EXPECT_EQ(r.grab(t + waits[i] - 1), CaptureStatus::device_lost);
        EXPECT_EQ(r.cam->counters().open_failures, i);
        t += waits[i];
        EXPECT_EQ(r.grab(t), CaptureStatus::device_lost);
        EXPECT_EQ(r.cam->counters().open_failures, i + 1);
    }
    EXPECT_EQ(r.drv.opens, opens);
    r.drv.replug();
    EXPECT_EQ(r.grab(t + 399'999), CaptureStatus::device_lost);
    EXPECT_EQ(r.grab(t + 400'000), CaptureStatus::timeout);
    EXPECT_TRUE(r.cam->is_open());
    EXPECT_EQ(r.cam->counters().opens, 2u);
    r.drv.deliver();
    ASSERT_EQ(r.grab(t + 450'000), CaptureStatus::ok);
    EXPECT_EQ(mismatches(*r.frame, V4L2_PIX_FMT_BGR24, 0, 1, 1), 0);
    EXPECT_EQ(r.frame->sequence, 1u);  // continues after the frame before the unplug
    // A new loss starts from the first backoff again.
    r.drv.unplug();
    const hal::Micros t2 = t + 500'000;
    EXPECT_EQ(r.grab(t2), CaptureStatus::device_lost);
    r.drv.replug();
    EXPECT_EQ(r.grab(t2 + 100'000), CaptureStatus::timeout);
}

TEST(V4l2Capture, CameraAbsentAtStartIsPickedUpLater) {
    Rig r;
    r.drv.unplug();
    EXPECT_FALSE(r.open(0));
    EXPECT_EQ(r.grab(50'000), CaptureStatus::device_lost);
    r.drv.replug();
    EXPECT_EQ(r.grab(100'000), CaptureStatus::timeout);
    r.drv.deliver();
    EXPECT_EQ(r.grab(150'000), CaptureStatus::ok);
}

TEST(V4l2Capture, CountersFormatAsOneLine) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.grab();
    r.grab();
    char buf[512];
    const std::string line = r.cam->format_counters(buf, sizeof buf);
    EXPECT_TRUE(contains(line.c_str(), "frames_ok=1 timeouts=1 ")) << line;
    EXPECT_TRUE(contains(line.c_str(), "opens=1 ")) << line;
}

// Static memory: once open, capture() - frames, timeouts, errors, restarts, even an unplug and a
// reopen - allocates nothing.
TEST(V4l2Capture, NoAllocationAfterOpen) {
    {
        alloc_counter::Scope probe;  // the counter must see allocations at all
        auto p = std::make_unique<int>(1);
        ASSERT_GT(probe.count(), 0);
    }
    DeviceConfig dc;
    dc.formats = {V4L2_PIX_FMT_YUYV};
    V4l2Settings s;
    s.width = 320;
    s.height = 240;
    s.eio_reopen_after = 2;
    Rig r(dc, s);
    ASSERT_TRUE(r.open());
    long allocations = -1;
    int oks = 0;
    {
        alloc_counter::Scope scope;
        hal::Micros t = 0;
        for (int i = 0; i < 200; ++i, t += 58'000) {
            switch (i % 10) {
                case 3: break;  // timeout
                case 4: r.drv.deliver(V4L2_BUF_FLAG_ERROR); break;
                case 5: r.drv.deliver(); r.drv.fail_next(VIDIOC_DQBUF, EIO); break;
                case 6: r.drv.deliver(); r.drv.fail_next(VIDIOC_DQBUF, EINTR); break;
                default: r.drv.deliver(); r.drv.deliver(); break;
            }
            if (i == 100) r.drv.unplug();
            if (i == 104) r.drv.replug();
            if (r.grab(t) == CaptureStatus::ok) ++oks;
        }
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(oks, 100);
    EXPECT_GE(r.cam->counters().opens, 2u);
}
