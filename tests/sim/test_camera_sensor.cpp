// Simulated camera, each sensor effect switching on and off: noise (spread, independence across
// frames, pixels and channels), YUYV chroma, motion blur, vignetting and gain drift, and the
// material tables against the per-channel level table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "tests/sim/camera_util.hpp"

using namespace sim_camera_test;

TEST(SimCamera, NoiseHasTheConfiguredSpread) {
    World w(WorldConfig{});
    CameraSimConfig cn = clean();
    cn.noise = true;
    SimCamera a(w, clean()), b(w, cn);
    SceneState s;
    s.robot = Pose2{-40, 0, 0};
    s.ball_x_cm = 30;
    CameraFrame fa, fb;
    a.render_scene(s, 3, 0, fa, nullptr);
    b.render_scene(s, 3, 0, fb, nullptr);
    double sum2 = 0;
    int n = 0;
    for (int i = 0; i < 160 * 120; ++i) {
        const double d = double(fb.image.px[i].g) - fa.image.px[i].g;
        sum2 += d * d;
        ++n;
    }
    const double sd = std::sqrt(sum2 / n);
    EXPECT_GT(sd, cn.read_noise_dn * 0.9);
    EXPECT_LT(sd, std::sqrt(cn.read_noise_dn * cn.read_noise_dn + cn.shot_noise_dn * 255) * 1.1);
}

// The noise is counter-based (fixed sample tables, per-frame windows): it must still be
// independent between frames at a pixel, between neighbouring pixels and between channels,
// with zero mean, and at render_scale 2 as well.
TEST(SimCamera, NoiseIsIndependentAcrossFramesPixelsAndChannels) {
    for (int scale : {1, 2}) {
        World w(WorldConfig{});
        CameraSimConfig cn = clean();
        cn.render_scale = scale;
        CameraSimConfig cc = cn;
        cn.noise = true;
        SimCamera a(w, cc), b(w, cn);
        SceneState s;
        s.robot = Pose2{-40, 0, 0};
        s.ball_x_cm = 30;
        CameraFrame ref, f;
        a.render_scene(s, 0, 0, ref, nullptr);
        constexpr int kFrames = 40, kPx = 160 * 120;
        const int step = scale;  // one sample per grid pixel (doubled pixels repeat the noise)
        std::vector<float> prev(kPx * 3, 0.0f);
        double sum = 0, sum2 = 0, lag_frame = 0, lag_px = 0, lag_ch = 0;
        long n = 0;
        for (int k = 0; k < kFrames; ++k) {
            b.render_scene(s, k, 0, f, nullptr);
            for (int v = 0; v < 120; v += step)
                for (int u = 0; u + step < 160; u += step) {
                    const int i = v * 160 + u;
                    auto d = [&](int j, int c) {
                        const vision::Rgb8& p = f.image.px[j];
                        const vision::Rgb8& q = ref.image.px[j];
                        return c == 0 ? double(p.r) - q.r : c == 1 ? double(p.g) - q.g : double(p.b) - q.b;
                    };
                    for (int c = 0; c < 3; ++c) {
                        const double x = d(i, c);
                        sum += x;
                        sum2 += x * x;
                        if (k > 0) lag_frame += x * prev[3 * i + c];
                        lag_px += x * d(i + step, c);
                        prev[3 * i + c] = static_cast<float>(x);
                    }
                    lag_ch += d(i, 0) * d(i, 1);
                    ++n;
                }
        }
        const double var = sum2 / (3.0 * n);
        EXPECT_LT(std::fabs(sum / (3.0 * n)), 0.05) << "scale " << scale;
        EXPECT_GT(var, cn.read_noise_dn * cn.read_noise_dn * 0.8) << "scale " << scale;
        // Correlation coefficients; 0.03 is ~10 standard errors at these sample sizes.
        EXPECT_LT(std::fabs(lag_frame / (3.0 * n * (kFrames - 1) / kFrames) / var), 0.03) << "scale " << scale;
        EXPECT_LT(std::fabs(lag_px / (3.0 * n) / var), 0.03) << "scale " << scale;
        EXPECT_LT(std::fabs(lag_ch / n / var), 0.03) << "scale " << scale;
    }
}

TEST(SimCamera, ChromaSubsamplingKeepsLumaAndFlatAreas) {
    World w(WorldConfig{});
    CameraSimConfig cy = clean();
    cy.yuyv_chroma = true;
    SimCamera a(w, clean()), b(w, cy);
    SceneState s;
    s.robot = Pose2{-40, 0, 0};
    s.ball_x_cm = 30;
    CameraFrame fa, fb;
    a.render_scene(s, 0, 0, fa, nullptr);
    b.render_scene(s, 0, 0, fb, nullptr);
    int changed = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 1; x + 2 < 160; ++x) {
            const vision::Rgb8 p = fa.image.at(x, y), q = fb.image.at(x, y);
            const double ya = 0.299 * p.r + 0.587 * p.g + 0.114 * p.b;
            const double yb = 0.299 * q.r + 0.587 * q.g + 0.114 * q.b;
            EXPECT_NEAR(ya, yb, 2.5);
            bool flat = true;
            for (int dx = -1; dx <= 2; ++dx) {
                const vision::Rgb8 o = fa.image.at(x + dx, y);
                flat = flat && std::abs(o.r - p.r) <= 1 && std::abs(o.g - p.g) <= 1 && std::abs(o.b - p.b) <= 1;
            }
            const int d = std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
            if (flat) {
                EXPECT_LE(d, 4) << x << "," << y;
            }
            if (d > 12) ++changed;
        }
    EXPECT_GT(changed, 20);  // colour fringes at the ball's edges
}

TEST(SimCamera, MotionBlurSmearsOnlyWhatMoves) {
    auto frame = [](bool blur, double rot, CameraFrame& f) {
        World w(WorldConfig{});
        CameraSimConfig c = clean();
        c.motion_blur = blur;
        SimCamera cam(w, c);
        w.place_robot(Pose2{-40, 0, 0});
        w.place_ball(20, 0);
        w.command(0, rot, 0);
        cam.capture(f, 1'000'000);
    };
    CameraFrame still, still_blur, turn, turn_blur;
    frame(false, 0, still);
    frame(true, 0, still_blur);
    frame(false, 1.5, turn);
    frame(true, 1.5, turn_blur);
    int d_still = 0, d_turn = 0;
    for (int i = 0; i < 160 * 120; ++i) {
        d_still = std::max(d_still, std::abs(still.image.px[i].r - still_blur.image.px[i].r));
        d_turn += std::abs(turn.image.px[i].r - turn_blur.image.px[i].r) > 20;
    }
    EXPECT_LE(d_still, 1);
    EXPECT_GT(d_turn, 50);
}

TEST(SimCamera, VignettingDarkensCornersAndGainDriftStaysInBounds) {
    World w(WorldConfig{});
    CameraSimConfig cv = clean();
    cv.vignetting = true;
    SimCamera a(w, clean()), b(w, cv);
    SceneState s;
    s.robot = Pose2{-60, 0, 0};
    s.ball_x_cm = -60;
    s.ball_y_cm = 40;  // out of view: floor and walls only
    CameraFrame fa, fb;
    a.render_scene(s, 0, 0, fa, nullptr);
    b.render_scene(s, 0, 0, fb, nullptr);
    EXPECT_LT(fb.image.at(0, 119).g, fa.image.at(0, 119).g * 0.95);
    EXPECT_NEAR(fb.image.at(80, 60).g, fa.image.at(80, 60).g, 1);

    CameraSimConfig cd = clean();
    cd.gain_drift = true;
    SimCamera d(w, cd);
    double lo = 10, hi = 0, sum = 0, sum2 = 0;
    const int n = 3000;
    for (int k = 0; k < n; ++k) {
        const double g = d.gain_at(static_cast<hal::Micros>(k) * 100'000);
        lo = std::min(lo, g);
        hi = std::max(hi, g);
        sum += g;
        sum2 += g * g;
    }
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    EXPECT_GT(hi - lo, cd.gain_drift_amplitude);
    EXPECT_LT(hi, 1 + 2.5 * cd.gain_drift_amplitude);
    EXPECT_GT(lo, 1 - 2.5 * cd.gain_drift_amplitude);
    EXPECT_NEAR(sd, cd.gain_drift_amplitude, 0.5 * cd.gain_drift_amplitude);
}

// Pixels off the ball go through the material tables (light x gain x vignetting -> R, G, B of
// floor, wall, band, goal or sky in one look-up); the motion-blur path averages radiance and
// takes the per-channel level table for every pixel. On a scene at rest (floor, walls, band,
// goal and ball in view) both must give the same picture up to the tables' rounding: no value
// off by more than 1 DN, and almost all identical.
TEST(SimCamera, MaterialTablesAgreeWithThePerChannelLevelTable) {
    auto frame = [](bool blur, CameraFrame& f) {
        World w(WorldConfig{});
        w.place_robot(Pose2{-40, 10, 0.3});
        w.place_ball(30, -5, 0, 0);
        CameraSimConfig c;
        c.motion_blur = blur;
        c.blur_samples = 3;
        SimCamera cam(w, c);
        cam.capture(f, 10 * 58'824);
    };
    CameraFrame a, b;
    frame(false, a);
    frame(true, b);
    ASSERT_EQ(a.sequence, b.sequence);
    int max_diff = 0;
    long differ = 0;
    for (int i = 0; i < 160 * 120; ++i) {
        const std::uint8_t* p = &a.image.px[i].r;
        const std::uint8_t* q = &b.image.px[i].r;
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int(p[c]) - int(q[c]));
            max_diff = std::max(max_diff, d);
            differ += d != 0;
        }
    }
    EXPECT_LE(max_diff, 1);
    EXPECT_LT(differ, 160 * 120 * 3 / 20);  // under 5 % of the values (rounding at half a DN)
}
