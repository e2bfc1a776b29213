// Pixel conversion of one mapped V4L2 buffer (BGR24, RGB24, YUYV; rows by bytesperline) into the
// firmware's 160x120 RGB capture image, with an integer box-filter downscale when the driver
// delivered an integer multiple of that size.
#pragma once
#include <cstddef>
#include <cstdint>

#include "vision/image.hpp"

namespace hal::v4l2 {

enum class PixFmt : std::uint8_t { bgr24, rgb24, yuyv };

// The fourccs this grabber decodes; false for any other.
bool pixfmt_from_fourcc(std::uint32_t fourcc, PixFmt& out);
std::uint32_t fourcc_of(PixFmt f);
int bytes_per_pixel(PixFmt f);  // yuyv: 2 (4 bytes per pixel pair)
// "BGR3" etc. into buf (5 bytes incl. NUL); non-printable bytes become '.'.
const char* fourcc_str(std::uint32_t fourcc, char buf[5]);

struct FrameLayout {
    PixFmt format = PixFmt::bgr24;
    int width = 0;         // pixels as the driver delivers them
    int height = 0;
    int bytesperline = 0;  // row pitch in bytes (>= width * bytes_per_pixel)
    // width / 160 and height / 120; set by plan_layout().
    int scale_x = 1;
    int scale_y = 1;
};

// Largest width or height plan_layout accepts (V4L2 drivers report up to 8192).
constexpr int kMaxFrameSide = 8192;

// Checks that width x height is an integer multiple (per axis) of the capture size, at most
// kMaxFrameSide per side, and that the pitch holds a row; fills scale_x/scale_y. false: err says why.
bool plan_layout(FrameLayout& l, char* err, std::size_t err_len);
// Bytes a frame must occupy: every row's pitch except the last row, which needs only its pixels.
std::size_t min_frame_bytes(const FrameLayout& l);

// BT.601 limited-range YCbCr -> RGB in 8.8 fixed point (the same formula libv4l uses).
vision::Rgb8 yuv_to_rgb(int y, int u, int v);

// Converts a frame laid out as l (see plan_layout) into out, sized 160x120. Each output pixel is
// the rounded mean of its scale_x x scale_y source block (converted to RGB first).
void convert_frame(const std::uint8_t* src, const FrameLayout& l, vision::CaptureImage& out);

}  // namespace hal::v4l2
