// The V4L2 grabber's frames, pixel-exact against the fake's pattern: BGR24, RGB24, YUYV, padded
// rows, integer downscale of the size asked for and of a driver-adjusted size.
#include <gtest/gtest.h>

#include "tests/v4l2/camera_rig.hpp"

using namespace v4l2_test;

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
