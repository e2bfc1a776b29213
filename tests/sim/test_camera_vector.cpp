// Simulated camera, the same bytes on every code path: the portable sensor chain against the
// SSE2/SSSE3 one, and (where the CPU has it) every AVX-512 combination against SSE2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "hal/sim/rng.hpp"
#include "tests/sim/camera_util.hpp"

using namespace sim_camera_test;

// The sensor chain runs in 16-bit integer lanes (SSE2 on x86-64, packed by SSSE3 shuffles where
// the CPU has them); the plain C++ path that other targets use computes the same integers, so
// all must give the same bytes, for every effect
// combination, at render_scale 1 and 2, on a bright (high gain) and a dark (low gain) scene.
TEST(SimCamera, PortableSensorChainGivesTheSameBytesAsTheVectorOne) {
    World w(WorldConfig{});
    for (int variant = 0; variant < 6; ++variant) {
        CameraSimConfig c;
        c.seed = 5 + variant;
        if (variant == 1) c = clean();
        if (variant == 2) c.render_scale = 2;
        if (variant == 3) c.yuyv_chroma = false;
        if (variant == 4) c.gain = 3.0;  // saturates: the clamps and packing limits
        if (variant == 5) {
            c.gain = 0.05;  // near black: the noise drives values below zero
            c.read_noise_dn = 6.0;
        }
        // vec packs with SSSE3 byte shuffles where the CPU has them, sse2 the SSE2 way.
        SimCamera vec(w, c), plain(w, c), sse2(w, c);
        plain.use_portable_sensor_chain(true);
        sse2.use_sse2_packing(true);
        CameraFrame fv, fp, fs;
        for (int k = 0; k < 4; ++k) {
            SceneState s;
            s.robot = Pose2{-40.0 + 20 * k, 10.0 - 5 * k, 0.3 * k - 0.2};
            s.ball_x_cm = 30 - 10 * k;
            s.ball_y_cm = -5 + 8 * k;
            vec.render_scene(s, k, k * 58'824, fv, nullptr);
            plain.render_scene(s, k, k * 58'824, fp, nullptr);
            sse2.render_scene(s, k, k * 58'824, fs, nullptr);
            ASSERT_EQ(std::memcmp(fv.image.px, fp.image.px, sizeof fv.image.px), 0)
                << "variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(fs.image.px, fp.image.px, sizeof fs.image.px), 0)
                << "SSE2 packing, variant " << variant << " scene " << k;
        }
    }
}

// Where the CPU has AVX-512, rows render 16 rays at a time and run the sensor chain 16 pixels
// at a time; the same float and integer operations as the 4-lane SSE2 code, so every
// combination (AVX-512 render and/or sensor, VBMI or SSSE3 byte packing, SSE2/SSSE3, portable)
// must give the same bytes, and the same labels: over 60 seeded random layouts (walls, band,
// goal box, shadows, the ball anywhere, also inside the goal or behind the lens) per effect
// variant (render_scale 2 among them), and the layouts of the test above.
TEST(SimCamera, Avx512PathsGiveTheSameBytesAsTheSse2Ones) {
    if (!SimCamera::cpu_has_avx512()) GTEST_SKIP() << "this CPU has no AVX-512";
    World w(WorldConfig{});
    hal::sim::Rng rng(2024);
    for (int variant = 0; variant < 8; ++variant) {
        CameraSimConfig c;
        c.seed = 9 + variant;
        if (variant == 7) c.render_scale = 2;  // 16-ray rows of 80; the sensor keeps SSE2 there
        if (variant == 1) c = clean();
        if (variant == 2) c.yuyv_chroma = false;
        if (variant == 3) c.gain = 3.0;
        if (variant == 4) {
            c.gain = 0.05;
            c.read_noise_dn = 6.0;
        }
        if (variant == 5) c.look.ball_highlight = false;
        if (variant == 6) {
            c.model.tilt_deg = 0;  // rows above the horizon: no floor, sky over the walls
            c.model.pan_deg = 20;
        }
        SimCamera both(w, c), render_only(w, c), sensor_only(w, c), sse(w, c), plain(w, c), ssse3_pack(w, c);
        render_only.use_avx512(true, false);
        sensor_only.use_avx512(false, true);
        ssse3_pack.use_avx512(true, true, false);  // AVX-512 rows, bytes packed by SSSE3 shuffles
        sse.use_avx512(false, false);
        plain.use_avx512(false, false);
        plain.use_portable_sensor_chain(true);
        CameraFrame fb, fr, fs, fe, fp, fk;
        for (int k = 0; k < 64; ++k) {
            SceneState s;
            if (k < 4) {
                s.robot = Pose2{-40.0 + 20 * k, 10.0 - 5 * k, 0.3 * k - 0.2};
                s.ball_x_cm = 30 - 10 * k;
                s.ball_y_cm = -5 + 8 * k;
            } else {
                s.robot = Pose2{rng.uniform() * 160 - 80, rng.uniform() * 100 - 50, rng.uniform() * 6.3 - 3.15};
                // Ball near the robot's view most of the time, sometimes in the goal box.
                const double d = 15 + 80 * rng.uniform(), a = s.robot.theta_rad + (rng.uniform() - 0.5) * 1.2;
                s.ball_x_cm = k % 9 == 0 ? 100 : std::max(-85.0, std::min(85.0, s.robot.x_cm + d * std::cos(a)));
                s.ball_y_cm = k % 9 == 0 ? 20 * rng.uniform() - 10 : std::max(-55.0, std::min(55.0, s.robot.y_cm + d * std::sin(a)));
            }
            both.render_scene(s, k, k * 58'824, fb, nullptr);
            render_only.render_scene(s, k, k * 58'824, fr, nullptr);
            sensor_only.render_scene(s, k, k * 58'824, fs, nullptr);
            sse.render_scene(s, k, k * 58'824, fe, nullptr);
            plain.render_scene(s, k, k * 58'824, fp, nullptr);
            ssse3_pack.render_scene(s, k, k * 58'824, fk, nullptr);
            ASSERT_EQ(std::memcmp(fe.image.px, fp.image.px, sizeof fe.image.px), 0)
                << "SSE2 vs portable, variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(fr.image.px, fe.image.px, sizeof fe.image.px), 0)
                << "AVX-512 render, variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(fs.image.px, fe.image.px, sizeof fe.image.px), 0)
                << "AVX-512 sensor, variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(fb.image.px, fe.image.px, sizeof fe.image.px), 0)
                << "AVX-512 render + sensor, variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(fk.image.px, fe.image.px, sizeof fe.image.px), 0)
                << "AVX-512 with SSSE3 packing, variant " << variant << " scene " << k;
            // With labels: the same frame, and the same label image from both row paths.
            LabelImage lb, le;
            both.render_scene(s, k, k * 58'824, fb, &lb);
            sse.render_scene(s, k, k * 58'824, fe, &le);
            ASSERT_EQ(std::memcmp(fb.image.px, fp.image.px, sizeof fb.image.px), 0)
                << "AVX-512 with labels, variant " << variant << " scene " << k;
            ASSERT_EQ(std::memcmp(lb.px, le.px, sizeof lb.px), 0)
                << "AVX-512 labels, variant " << variant << " scene " << k;
        }
    }
}
