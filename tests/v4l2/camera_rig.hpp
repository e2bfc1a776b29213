// What the grabber's tests share (test_camera_*.cpp): Rig, one fake driver and one V4l2Camera
// on it; the expected output pixel for the fake's test pattern (the documented BT.601 conversion
// and box downscale, written out independently of the grabber's code) and a frame's mismatch count.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "hal/v4l2/camera.hpp"
#include "tests/v4l2/fake_v4l2.hpp"

namespace v4l2_test {
using namespace hal::v4l2;
using fake_v4l2::DeviceConfig;
using fake_v4l2::FakeDriver;
using hal::CaptureStatus;

inline std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

// The documented conversion, written out independently of the grabber's code.
inline vision::Rgb8 ref_yuv(int y, int u, int v) {
    const int c = 298 * (y - 16), d = u - 128, e = v - 128;
    return {clamp8((c + 409 * e + 128) >> 8), clamp8((c - 100 * d - 208 * e + 128) >> 8),
            clamp8((c + 516 * d + 128) >> 8)};
}

// What output pixel (ox, oy) must be for frame n when the driver delivers kx x ky times 160x120.
inline vision::Rgb8 expected(std::uint32_t fourcc, std::uint32_t n, int ox, int oy, int kx, int ky) {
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
inline int mismatches(const hal::CameraFrame& f, std::uint32_t fourcc, std::uint32_t n, int kx, int ky) {
    if (f.image.width != 160 || f.image.height != 120) return -1;
    int bad = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) {
            const vision::Rgb8 a = f.image.at(x, y), e = expected(fourcc, n, x, y, kx, ky);
            bad += (a.r != e.r || a.g != e.g || a.b != e.b) ? 1 : 0;
        }
    return bad;
}

inline bool contains(const char* hay, const char* needle) {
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

}  // namespace v4l2_test
