// Pixel conversion of V4L2 buffers into the 160x120 RGB capture image (see convert.hpp).
#include "hal/v4l2/convert.hpp"

#include <linux/videodev2.h>

#include <cstdio>

namespace hal::v4l2 {

bool pixfmt_from_fourcc(std::uint32_t fourcc, PixFmt& out) {
    switch (fourcc) {
        case V4L2_PIX_FMT_BGR24: out = PixFmt::bgr24; return true;
        case V4L2_PIX_FMT_RGB24: out = PixFmt::rgb24; return true;
        case V4L2_PIX_FMT_YUYV: out = PixFmt::yuyv; return true;
        default: return false;
    }
}

std::uint32_t fourcc_of(PixFmt f) {
    switch (f) {
        case PixFmt::bgr24: return V4L2_PIX_FMT_BGR24;
        case PixFmt::rgb24: return V4L2_PIX_FMT_RGB24;
        case PixFmt::yuyv: return V4L2_PIX_FMT_YUYV;
    }
    return 0;
}

int bytes_per_pixel(PixFmt f) { return f == PixFmt::yuyv ? 2 : 3; }

const char* fourcc_str(std::uint32_t fourcc, char buf[5]) {
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((fourcc >> (8 * i)) & 0xff);
        buf[i] = (c >= 32 && c < 127) ? c : '.';
    }
    buf[4] = '\0';
    return buf;
}

bool plan_layout(FrameLayout& l, char* err, std::size_t err_len) {
    constexpr int W = vision::kCaptureWidth, H = vision::kCaptureHeight;
    // The driver's answer is untrusted: bound it before any arithmetic on it (a width of
    // 715828000 overflowed the row size below; found by tests/fuzz/fuzz_v4l2.cpp).
    if (l.width > kMaxFrameSide || l.height > kMaxFrameSide) {
        std::snprintf(err, err_len, "driver delivers %dx%d, larger than %dx%d", l.width, l.height, kMaxFrameSide,
                      kMaxFrameSide);
        return false;
    }
    if (l.width < W || l.height < H || l.width % W != 0 || l.height % H != 0) {
        // Cropping would change the field of view the camera model is calibrated for, and a
        // non-integer resample would blur colour edges the classifier relies on: refuse both.
        std::snprintf(err, err_len,
                      "driver delivers %dx%d, which is not an integer multiple of %dx%d "
                      "(set the camera to 160x120, 320x240, 640x480 or another multiple)",
                      l.width, l.height, W, H);
        return false;
    }
    const int row_bytes = l.width * bytes_per_pixel(l.format);
    if (l.bytesperline < row_bytes) {
        std::snprintf(err, err_len, "bytesperline %d is smaller than a row of %d bytes",
                      l.bytesperline, row_bytes);
        return false;
    }
    l.scale_x = l.width / W;
    l.scale_y = l.height / H;
    return true;
}

std::size_t min_frame_bytes(const FrameLayout& l) {
    return static_cast<std::size_t>(l.bytesperline) * static_cast<std::size_t>(l.height - 1) +
           static_cast<std::size_t>(l.width) * static_cast<std::size_t>(bytes_per_pixel(l.format));
}

namespace {

inline std::uint8_t clamp8(int v) {
    return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
}

// YUYV pair -> two RGB pixels; the chroma terms are shared by both.
inline void yuyv_pair(const std::uint8_t* s, vision::Rgb8& a, vision::Rgb8& b) {
    const int d = s[1] - 128, e = s[3] - 128;
    const int rv = 409 * e + 128, guv = -100 * d - 208 * e + 128, bu = 516 * d + 128;
    const int c0 = 298 * (s[0] - 16), c1 = 298 * (s[2] - 16);
    a = vision::Rgb8{clamp8((c0 + rv) >> 8), clamp8((c0 + guv) >> 8), clamp8((c0 + bu) >> 8)};
    b = vision::Rgb8{clamp8((c1 + rv) >> 8), clamp8((c1 + guv) >> 8), clamp8((c1 + bu) >> 8)};
}

// Scale 1: straight conversion of one row.
void convert_row(const std::uint8_t* s, PixFmt f, vision::Rgb8* o, int width) {
    switch (f) {
        case PixFmt::bgr24:
            for (int x = 0; x < width; ++x, s += 3) o[x] = vision::Rgb8{s[2], s[1], s[0]};
            break;
        case PixFmt::rgb24:
            for (int x = 0; x < width; ++x, s += 3) o[x] = vision::Rgb8{s[0], s[1], s[2]};
            break;
        case PixFmt::yuyv:
            for (int x = 0; x < width; x += 2, s += 4) yuyv_pair(s, o[x], o[x + 1]);
            break;
    }
}

inline void add(std::uint32_t* o, vision::Rgb8 c) {
    o[0] += c.r;
    o[1] += c.g;
    o[2] += c.b;
}

// One source row, converted, accumulated into per-output-pixel sums (sx source pixels each).
// The output index advances by counting, not dividing.
void accumulate_row(const std::uint8_t* s, PixFmt f, int width, int sx, std::uint32_t* sum) {
    std::uint32_t* o = sum;
    int left = sx;  // source pixels still going into o
    auto next = [&] {
        if (--left == 0) {
            left = sx;
            o += 3;
        }
    };
    if (f == PixFmt::yuyv) {
        for (int x = 0; x < width; x += 2, s += 4) {
            vision::Rgb8 a, b;
            yuyv_pair(s, a, b);
            add(o, a);
            next();
            add(o, b);
            next();
        }
        return;
    }
    const bool bgr = f == PixFmt::bgr24;
    for (int x = 0; x < width; ++x, s += 3) {
        add(o, bgr ? vision::Rgb8{s[2], s[1], s[0]} : vision::Rgb8{s[0], s[1], s[2]});
        next();
    }
}

}  // namespace

vision::Rgb8 yuv_to_rgb(int y, int u, int v) {
    const std::uint8_t s[4] = {static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(u),
                               static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(v)};
    vision::Rgb8 a, b;
    yuyv_pair(s, a, b);
    return a;
}

void convert_frame(const std::uint8_t* src, const FrameLayout& l, vision::CaptureImage& out) {
    constexpr int W = vision::kCaptureWidth, H = vision::kCaptureHeight;
    out.set_size(W, H);
    if (l.scale_x == 1 && l.scale_y == 1) {
        for (int y = 0; y < H; ++y)
            convert_row(src + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.bytesperline),
                        l.format, out.row(y), W);
        return;
    }
    const int n = l.scale_x * l.scale_y;
    const std::uint32_t half = static_cast<std::uint32_t>(n / 2);
    std::uint32_t sum[3 * W];
    for (int oy = 0; oy < H; ++oy) {
        for (std::uint32_t& v : sum) v = 0;
        for (int k = 0; k < l.scale_y; ++k) {
            const std::uint8_t* row =
                src + static_cast<std::size_t>(oy * l.scale_y + k) *
                          static_cast<std::size_t>(l.bytesperline);
            accumulate_row(row, l.format, l.width, l.scale_x, sum);
        }
        vision::Rgb8* o = out.row(oy);
        const std::uint32_t un = static_cast<std::uint32_t>(n);
        for (int x = 0; x < W; ++x) {
            o[x].r = static_cast<std::uint8_t>((sum[3 * x] + half) / un);
            o[x].g = static_cast<std::uint8_t>((sum[3 * x + 1] + half) / un);
            o[x].b = static_cast<std::uint8_t>((sum[3 * x + 2] + half) / un);
        }
    }
}

}  // namespace hal::v4l2
