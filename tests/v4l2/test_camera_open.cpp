// The V4L2 grabber's open sequence against the in-process fake driver: capabilities, format
// preference and sizes, buffers, frame interval, input and standard, bus_info, close; and what is
// refused, with the reason in last_error() and whether it is incompatible or may come back.
#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/v4l2/camera_rig.hpp"

using namespace v4l2_test;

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
