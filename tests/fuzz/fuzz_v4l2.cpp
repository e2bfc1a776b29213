// libFuzzer target for the V4L2 frame conversion: the input plays a driver's VIDIOC_S_FMT answer
// (fourcc, width, height, bytesperline as the u32s a driver returns) followed by pixel bytes.
// What pixfmt_from_fourcc and plan_layout accept is converted from a buffer of exactly
// min_frame_bytes() (so a read past the frame is an AddressSanitizer report), capped at 256 KiB
// (the camera's own buffer checks are tested in tests/v4l2); a few output pixels are checked against the block mean
// computed here from the definition. Entry point only with -DHARDEN_FUZZ_MAIN (see fuzz_ini.cpp).
#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "hal/v4l2/convert.hpp"

namespace {
void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_v4l2: property broken: %s\n", what);
        std::abort();
    }
}

std::uint32_t u32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// Frames up to 320x240 RGB (the sizes a 160x120 request is answered with, and one step up); the
// same code handles larger scales, which only cost more time per input.
constexpr std::size_t kMaxFrame = 256u << 10;

// The source pixel (x, y) of the frame as RGB, by the definition of each format.
vision::Rgb8 source_pixel(const std::uint8_t* f, const hal::v4l2::FrameLayout& l, int x, int y) {
    const std::uint8_t* row = f + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.bytesperline);
    switch (l.format) {
        case hal::v4l2::PixFmt::bgr24: return {row[3 * x + 2], row[3 * x + 1], row[3 * x]};
        case hal::v4l2::PixFmt::rgb24: return {row[3 * x], row[3 * x + 1], row[3 * x + 2]};
        case hal::v4l2::PixFmt::yuyv: {
            const std::uint8_t* p = row + 4 * (x / 2);
            return hal::v4l2::yuv_to_rgb(p[(x % 2) * 2], p[1], p[3]);
        }
    }
    return {};
}
}  // namespace

extern "C" int v4l2_fuzz_one(const std::uint8_t* data, std::size_t size) {
    using namespace hal::v4l2;
    if (size < 17) return 0;
    static const std::uint32_t kFourccs[] = {V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_RGB24, V4L2_PIX_FMT_YUYV,
                                             V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_GREY};
    const std::uint32_t fourcc = data[0] < 250 ? kFourccs[data[0] % 5] : u32(data + 1) ^ data[0];
    PixFmt pf;
    if (!pixfmt_from_fourcc(fourcc, pf)) return 0;
    check(fourcc_of(pf) == fourcc, "fourcc round trip");
    FrameLayout l;
    l.format = pf;
    // As the camera takes the driver's u32 answer into the layout's ints.
    l.width = static_cast<int>(u32(data + 1));
    l.height = static_cast<int>(u32(data + 5));
    l.bytesperline = static_cast<int>(u32(data + 9));
    char why[200];
    if (!plan_layout(l, why, sizeof why)) {
        check(std::strlen(why) > 0, "refusal without a reason");
        return 0;
    }
    check(l.scale_x >= 1 && l.scale_y >= 1, "scale");
    check(l.width == l.scale_x * vision::kCaptureWidth && l.height == l.scale_y * vision::kCaptureHeight,
          "layout is not the scaled capture size");
    const std::size_t need = min_frame_bytes(l);
    if (need > kMaxFrame) return 0;
    // The pixel bytes: the rest of the input, repeated to fill the frame.
    const std::uint8_t* px = data + 13;
    const std::size_t n = size - 13;
    // Exactly need bytes on the heap, so a read past the frame is an ASan report.
    const std::unique_ptr<std::uint8_t[]> buf(new std::uint8_t[need]);
    std::uint8_t* const fr = buf.get();
    std::memcpy(fr, px, n < need ? n : need);
    for (std::size_t have = n; have < need; have *= 2)  // tile by doubling
        std::memcpy(fr + have, fr, have < need - have ? have : need - have);
    static vision::CaptureImage out;
    convert_frame(fr, l, out);
    check(out.width == vision::kCaptureWidth && out.height == vision::kCaptureHeight, "output size");
    // Four output pixels against the rounded block mean from the definition.
    for (int k = 0; k < 4; ++k) {
        const int ox = px[k % n] % vision::kCaptureWidth, oy = px[(k + 4) % n] % vision::kCaptureHeight;
        unsigned sum[3] = {0, 0, 0};
        for (int y = 0; y < l.scale_y; ++y)
            for (int x = 0; x < l.scale_x; ++x) {
                const vision::Rgb8 c = source_pixel(fr, l, ox * l.scale_x + x, oy * l.scale_y + y);
                sum[0] += c.r;
                sum[1] += c.g;
                sum[2] += c.b;
            }
        const unsigned cnt = static_cast<unsigned>(l.scale_x * l.scale_y);
        const vision::Rgb8 o = out.at(ox, oy);
        check(o.r == (sum[0] + cnt / 2) / cnt && o.g == (sum[1] + cnt / 2) / cnt && o.b == (sum[2] + cnt / 2) / cnt,
              "output pixel is not the block mean");
    }
    return 0;
}

#ifdef HARDEN_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return v4l2_fuzz_one(data, size);
}
#endif
