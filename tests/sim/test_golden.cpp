// Pins the simulated camera's output bit for bit: hashes of frames and labels, so a change that
// alters one pixel fails here. Re-recorded when the output changed on purpose (last: the sensor
// chain in 16-bit integers and the material tables, whose rounding differs from the float chain's
// by a DN here and there, and the ball's hit test and shading with fewer divisions and square
// roots, which round differently; the statistics checks are in test_camera_sensor.cpp).
// The hashes are of the x86-64 build (-O2, no FMA contraction); other targets may round
// differently and are not checked against them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "tests/sim/fnv.hpp"

using hal::CameraFrame;
using hal::sim::CameraSimConfig;
using hal::sim::LabelImage;
using hal::sim::Pose2;
using hal::sim::SceneState;
using hal::sim::SimCamera;
using hal::sim::World;
using hal::sim::WorldConfig;

namespace {

CameraSimConfig config(int which, std::uint64_t seed) {
    CameraSimConfig c;
    c.seed = seed;
    switch (which) {
    case 0: break;  // the defaults
    case 1: c.noise = c.gain_drift = c.vignetting = c.yuyv_chroma = false; break;
    case 2: c.render_scale = 2; break;
    case 3: c.yuyv_chroma = false; break;
    case 4: c.noise = false; break;
    case 5: c.look.ball_highlight = false; c.vignetting = false; c.gain = 1.7; break;
    case 6: c.model.tilt_deg = 0; c.model.pan_deg = 20; c.gain = 0.6; break;
    }
    return c;
}

// Posed scenes: ball ahead, in the fork, touching the lens side, in the goal box, behind the
// robot; robot facing a wall corner, the goal, away from it.
SceneState posed(int k) {
    static const double kScenes[][5] = {
        {-40, 10, 0.3, 30, -5},   {-60, 0, 0, -25, 0},      {0, 0, 1.2, 10, 25},
        {40, 10, 0.1, 100, 5},    {0, 0, 3.1, 40, 0},       {70, 45, 0.7, 0, 0},
        {-80, -50, -2.4, -60, 0}, {20, -30, -0.5, 40, -45}, {-30, 0, 0, -20, 0},
        {0, 0, 0, 85, 52},
    };
    const double* p = kScenes[k % 10];
    SceneState s;
    s.robot = Pose2{p[0], p[1], p[2]};
    s.ball_x_cm = p[3];
    s.ball_y_cm = p[4];
    return s;
}

std::uint64_t posed_hash(int which, std::uint64_t seed) {
    World w(WorldConfig{});
    SimCamera cam(w, config(which, seed));
    Fnv h;
    CameraFrame f;
    LabelImage labels;
    for (int k = 0; k < 10; ++k) {
        cam.render_scene(posed(k), k * 7 + 3, k * 1'234'567, f, &labels);
        h.add(f.image.px, sizeof f.image.px);
        h.add(labels.px, sizeof labels.px);
    }
    return h.h;
}

// Frames over the world's history (frame clock, latency, physics), with or without blur.
std::uint64_t run_hash(bool blur, int scale) {
    WorldConfig wc;
    wc.seed = 11;
    World w(wc);
    CameraSimConfig c;
    c.seed = 11;
    c.motion_blur = blur;
    c.render_scale = scale;
    SimCamera cam(w, c);
    w.place_robot(Pose2{-50, 5, 0.1});
    w.place_ball(20, -10, -30, 15);
    Fnv h;
    CameraFrame f;
    for (int k = 1; k <= 30; ++k) {
        w.command(35 * std::sin(k * 0.2), 0.6 * std::cos(k * 0.15), w.now_us());
        cam.capture(f, k * 58'824);
        h.add(f.image.px, sizeof f.image.px);
        h.add(cam.labels().px, sizeof cam.labels().px);
    }
    return h.h;
}

}  // namespace

TEST(SimGolden, PosedFramesMatchTheRecordedHashes) {
    static const std::uint64_t kExpected[7][2] = {
        {0xea65b7be6febcc56ull, 0x435de758f295bde0ull}, {0xe2449ae1453adbc2ull, 0xe2449ae1453adbc2ull},
        {0x3a5ce014bf4b3a1bull, 0x9bd4e1d152659617ull}, {0x21f5ca2402436e1full, 0x738e64bbfff1016aull},
        {0x354f9dc8e1cecc42ull, 0xb39045b34f5dc265ull}, {0x97105dceeabef9c1ull, 0xaab4196e251f8e79ull},
        {0xd8ffa1d9663e941aull, 0xe77d5326c83b6263ull},
    };
    for (int which = 0; which < 7; ++which)
        for (int si = 0; si < 2; ++si) {
            const std::uint64_t got = posed_hash(which, si == 0 ? 1 : 77);
            EXPECT_EQ(got, kExpected[which][si]) << "config " << which << " seed index " << si;
        }
}

TEST(SimGolden, CapturedRunsMatchTheRecordedHashes) {
    static const std::uint64_t kExpected[3] = {0x25e6d9317f0f86d6ull, 0xf7d574be385c8248ull, 0x43dafdaaa3610a97ull};
    const std::uint64_t got[3] = {run_hash(false, 1), run_hash(true, 1), run_hash(true, 2)};
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(got[i], kExpected[i]) << "run " << i;
    }
}
