// Pixel conversion of V4L2 buffers: BT.601 YUV -> RGB against the float definition, layout
// planning (integer multiples only), and stride-indexed BGR24 / YUYV rows with a box downscale.
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hal/v4l2/convert.hpp"

using namespace hal::v4l2;

namespace {
int float_601(double v) {
    const long r = std::lround(v);
    return r < 0 ? 0 : (r > 255 ? 255 : static_cast<int>(r));
}
}  // namespace

TEST(V4l2Convert, YuvAnchorsAreExact) {
    const vision::Rgb8 white = yuv_to_rgb(235, 128, 128);
    EXPECT_EQ(white.r, 255); EXPECT_EQ(white.g, 255); EXPECT_EQ(white.b, 255);
    const vision::Rgb8 black = yuv_to_rgb(16, 128, 128);
    EXPECT_EQ(black.r, 0); EXPECT_EQ(black.g, 0); EXPECT_EQ(black.b, 0);
    const vision::Rgb8 red = yuv_to_rgb(81, 90, 240);  // BT.601 studio-range red
    EXPECT_EQ(red.r, 255); EXPECT_EQ(red.g, 0); EXPECT_EQ(red.b, 0);
    const vision::Rgb8 blue = yuv_to_rgb(41, 240, 110);
    EXPECT_EQ(blue.r, 0); EXPECT_EQ(blue.g, 0); EXPECT_EQ(blue.b, 255);
    const vision::Rgb8 grey = yuv_to_rgb(126, 128, 128);
    EXPECT_EQ(grey.r, 128); EXPECT_EQ(grey.g, 128); EXPECT_EQ(grey.b, 128);
}

TEST(V4l2Convert, FixedPointWithinOneOfFloatBt601) {
    int worst = 0;
    for (int y = 16; y <= 235; y += 3)
        for (int u = 16; u <= 240; u += 4)
            for (int v = 16; v <= 240; v += 4) {
                const vision::Rgb8 c = yuv_to_rgb(y, u, v);
                const double l = 1.164383 * (y - 16);
                const int r = float_601(l + 1.596027 * (v - 128));
                const int g = float_601(l - 0.391762 * (u - 128) - 0.812968 * (v - 128));
                const int b = float_601(l + 2.017232 * (u - 128));
                worst = std::max({worst, std::abs(c.r - r), std::abs(c.g - g), std::abs(c.b - b)});
            }
    EXPECT_LE(worst, 1);
}

TEST(V4l2Convert, PlanAcceptsIntegerMultiplesPerAxis) {
    char err[200];
    FrameLayout l{PixFmt::bgr24, 160, 120, 480};
    ASSERT_TRUE(plan_layout(l, err, sizeof err));
    EXPECT_EQ(l.scale_x, 1); EXPECT_EQ(l.scale_y, 1);
    l = FrameLayout{PixFmt::yuyv, 640, 480, 1280};
    ASSERT_TRUE(plan_layout(l, err, sizeof err));
    EXPECT_EQ(l.scale_x, 4); EXPECT_EQ(l.scale_y, 4);
    l = FrameLayout{PixFmt::bgr24, 640, 240, 1920};  // one NTSC field at full width
    ASSERT_TRUE(plan_layout(l, err, sizeof err));
    EXPECT_EQ(l.scale_x, 4); EXPECT_EQ(l.scale_y, 2);
}

TEST(V4l2Convert, PlanRefusesOtherSizesWithTheSizeInTheMessage) {
    char err[200];
    FrameLayout l{PixFmt::yuyv, 176, 144, 352};
    EXPECT_FALSE(plan_layout(l, err, sizeof err));
    EXPECT_NE(std::string(err).find("176x144"), std::string::npos) << err;
    l = FrameLayout{PixFmt::bgr24, 80, 60, 240};
    EXPECT_FALSE(plan_layout(l, err, sizeof err));
    l = FrameLayout{PixFmt::bgr24, 160, 120, 479};  // pitch shorter than a row
    EXPECT_FALSE(plan_layout(l, err, sizeof err));
    EXPECT_NE(std::string(err).find("bytesperline"), std::string::npos) << err;
}

TEST(V4l2Convert, Bgr24RowsByPitchWith2x2Mean) {
    const int w = 320, h = 240, pitch = w * 3 + 40;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(pitch) * h, 0xEE);
    auto px = [&](int x, int y) { return &buf[static_cast<std::size_t>(y) * pitch + 3 * x]; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            px(x, y)[0] = static_cast<std::uint8_t>(x & 255);        // B
            px(x, y)[1] = static_cast<std::uint8_t>(y);              // G
            px(x, y)[2] = static_cast<std::uint8_t>((x + y) & 255);  // R
        }
    FrameLayout l{PixFmt::bgr24, w, h, pitch};
    char err[200];
    ASSERT_TRUE(plan_layout(l, err, sizeof err));
    auto out = std::make_unique<vision::CaptureImage>();
    convert_frame(buf.data(), l, *out);
    ASSERT_EQ(out->width, 160);
    ASSERT_EQ(out->height, 120);
    for (int oy = 0; oy < 120; ++oy)
        for (int ox = 0; ox < 160; ++ox) {
            int s[3] = {0, 0, 0};
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const std::uint8_t* p = px(2 * ox + dx, 2 * oy + dy);
                    s[0] += p[2]; s[1] += p[1]; s[2] += p[0];
                }
            const vision::Rgb8 c = out->at(ox, oy);
            ASSERT_EQ(c.r, (s[0] + 2) / 4) << ox << "," << oy;
            ASSERT_EQ(c.g, (s[1] + 2) / 4) << ox << "," << oy;
            ASSERT_EQ(c.b, (s[2] + 2) / 4) << ox << "," << oy;
        }
}

TEST(V4l2Convert, YuyvPairsShareChroma) {
    const int w = 160, h = 120, pitch = w * 2 + 16;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(pitch) * h, 0xEE);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; x += 2) {
            std::uint8_t* p = &buf[static_cast<std::size_t>(y) * pitch + 2 * x];
            p[0] = 235; p[1] = 90; p[2] = 16; p[3] = 240;  // white-ish then black, red chroma
        }
    FrameLayout l{PixFmt::yuyv, w, h, pitch};
    char err[200];
    ASSERT_TRUE(plan_layout(l, err, sizeof err));
    auto out = std::make_unique<vision::CaptureImage>();
    convert_frame(buf.data(), l, *out);
    const vision::Rgb8 a = yuv_to_rgb(235, 90, 240), b = yuv_to_rgb(16, 90, 240);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const vision::Rgb8 want = (x % 2 == 0) ? a : b;
            ASSERT_EQ(out->at(x, y).r, want.r);
            ASSERT_EQ(out->at(x, y).g, want.g);
            ASSERT_EQ(out->at(x, y).b, want.b);
        }
}

TEST(V4l2Convert, FourccNames) {
    char b[5];
    EXPECT_STREQ(fourcc_str(V4L2_PIX_FMT_BGR24, b), "BGR3");
    EXPECT_STREQ(fourcc_str(V4L2_PIX_FMT_YUYV, b), "YUYV");
    EXPECT_STREQ(fourcc_str(V4L2_PIX_FMT_MJPEG, b), "MJPG");
    PixFmt f;
    EXPECT_FALSE(pixfmt_from_fourcc(V4L2_PIX_FMT_MJPEG, f));
    ASSERT_TRUE(pixfmt_from_fourcc(V4L2_PIX_FMT_RGB24, f));
    EXPECT_EQ(f, PixFmt::rgb24);
}
