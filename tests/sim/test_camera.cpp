// Simulated camera: projection against the pinhole model, labels vs render, frame clock and
// latency, determinism, and each sensor effect switching on and off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hal/sim/rng.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/classifier.hpp"

using hal::CameraFrame;
using hal::sim::CameraSimConfig;
using hal::sim::LabelImage;
using hal::sim::Pose2;
using hal::sim::SceneState;
using hal::sim::SimCamera;
using hal::sim::World;
using hal::sim::WorldConfig;

namespace {

CameraSimConfig clean() {
    CameraSimConfig c;
    c.noise = c.gain_drift = c.vignetting = c.yuyv_chroma = c.motion_blur = false;
    return c;
}

struct Blob {
    double area = 0, cx = 0, cy = 0;
};

Blob blob(const LabelImage& l, std::uint8_t bit) {
    Blob b;
    for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x)
            if (l.at(x, y) & bit) {
                b.area += 1;
                b.cx += x + 0.5;
                b.cy += y + 0.5;
            }
    if (b.area > 0) {
        b.cx /= b.area;
        b.cy /= b.area;
    }
    return b;
}

// Independent pinhole projection of a sphere (robot at the origin facing +x, no pan): the
// silhouette cone of half-angle asin(r / D) cut by the image plane is an ellipse whose major
// axis points away from the principal point.
struct Ellipse {
    double u, v, area;
};
Ellipse expected_ball(const vision::CameraModel& m, double bx, double by, double r) {
    const double f = 80.0 / std::tan(m.hfov_deg * M_PI / 360);
    const double t = m.tilt_deg * M_PI / 180;
    const double dx = bx - m.mount_x_cm, dy = by - m.mount_y_cm, dz = r - m.mount_height_cm;
    const double F = std::cos(t) * dx + std::sin(t) * dz, U = -std::sin(t) * dx + std::cos(t) * dz;
    const double L = dy;
    const double D = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double alpha = std::asin(r / D);
    const double theta = std::acos(F / D);           // off-axis angle of the centre
    const double rho0 = std::hypot(L, U);
    const double ex = rho0 > 0 ? -L / rho0 : 1, ey = rho0 > 0 ? -U / rho0 : 0;  // image direction
    const double rc = f * 0.5 * (std::tan(theta + alpha) + std::tan(theta - alpha));
    const double a = f * 0.5 * (std::tan(theta + alpha) - std::tan(theta - alpha));
    const double b = f * std::sin(alpha) / std::sqrt(std::cos(theta) * std::cos(theta) -
                                                     std::sin(alpha) * std::sin(alpha));
    return Ellipse{80 + rc * ex, 60 + rc * ey, M_PI * a * b};
}

}  // namespace

TEST(SimCamera, BallOnTheOpticalAxisLandsAtTheCentreWithThePinholeRadius) {
    World w(WorldConfig{});
    SimCamera cam(w, clean());
    const vision::CameraModel m = clean().model;
    const double r = w.config().ball.radius_cm;
    // Horizontal distance at which the ball centre lies on the optical axis.
    const double d = (m.mount_height_cm - r) / std::tan(-m.tilt_deg * M_PI / 180);
    SceneState s;
    s.robot = Pose2{-50, 0, 0};
    s.ball_x_cm = -50 + m.mount_x_cm + d;
    s.ball_y_cm = 0;
    CameraFrame f;
    LabelImage l;
    cam.render_scene(s, 0, 0, f, &l);
    const Blob b = blob(l, vision::kBall);
    const Ellipse e = expected_ball(m, s.ball_x_cm + 50, 0, r);
    EXPECT_NEAR(e.u, 80.0, 1e-9);
    EXPECT_NEAR(e.v, 60.0, 1e-9);
    EXPECT_NEAR(b.cx, e.u, 0.1);
    EXPECT_NEAR(b.cy, e.v, 0.1);
    const double fpx = 80.0 / std::tan(m.hfov_deg * M_PI / 360);
    const double D = std::hypot(d, m.mount_height_cm - r);
    EXPECT_NEAR(std::sqrt(b.area / M_PI), fpx * std::tan(std::asin(r / D)), 0.3);
}

TEST(SimCamera, OffAxisBallLandsAtTheProjectedPixel) {
    World w(WorldConfig{});
    SimCamera cam(w, clean());
    const vision::CameraModel m = clean().model;
    const double r = w.config().ball.radius_cm;
    const double poses[4][2] = {{70, 12}, {80, -9}, {85, 4}, {62, 5}};
    for (const auto& p : poses) {
        SceneState s;
        s.robot = Pose2{-70, 0, 0};
        s.ball_x_cm = -70 + p[0];
        s.ball_y_cm = p[1];
        CameraFrame f;
        LabelImage l;
        cam.render_scene(s, 0, 0, f, &l);
        const Blob b = blob(l, vision::kBall);
        const Ellipse e = expected_ball(m, p[0], p[1], r);
        const double rad = std::sqrt(e.area / M_PI);
        ASSERT_TRUE(e.u - 1.2 * rad > 0 && e.u + 1.2 * rad < 160 && e.v - 1.2 * rad > 0 && e.v + 1.2 * rad < 120)
            << "test pose must keep the ball inside the image: " << e.u << "," << e.v << " r " << rad;
        EXPECT_NEAR(b.cx, e.u, 0.25) << p[0] << "," << p[1];
        EXPECT_NEAR(b.cy, e.v, 0.25) << p[0] << "," << p[1];
        EXPECT_NEAR(std::sqrt(b.area / M_PI), rad, 0.3) << p[0] << "," << p[1];
    }
}

TEST(SimCamera, HeldBallIsStillInView) {
    World w(WorldConfig{});
    SimCamera cam(w, clean());
    SceneState s;
    s.robot = Pose2{0, 0, 0};
    s.ball_x_cm = World::pocket_x_cm(w.config());
    CameraFrame f;
    LabelImage l;
    cam.render_scene(s, 0, 0, f, &l);
    const Blob b = blob(l, vision::kBall);
    EXPECT_GT(b.area, 500);
    EXPECT_NEAR(b.cx, 80, 1.0);
}

TEST(SimCamera, LabelsAgreeWithTheRenderedColours) {
    World w(WorldConfig{});
    SimCamera cam(w, clean());
    hal::sim::Rng rng(3);
    int seen[3] = {0, 0, 0};
    for (int k = 0; k < 40; ++k) {
        SceneState s;
        s.robot = Pose2{-70 + 120 * rng.uniform(), -40 + 80 * rng.uniform(), 2 * M_PI * rng.uniform()};
        s.ball_x_cm = -80 + 160 * rng.uniform();
        s.ball_y_cm = -50 + 100 * rng.uniform();
        CameraFrame f;
        LabelImage l;
        cam.render_scene(s, k, 0, f, &l);
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x) {
                const vision::Rgb8 p = f.image.at(x, y);
                const int r = p.r, g = p.g, b = p.b;
                const std::uint8_t lab = l.at(x, y);
                const bool orange = r > g + 40 && g > b;
                if (lab & vision::kBall) {
                    ++seen[0];
                    ASSERT_TRUE(orange) << k << " " << x << "," << y;
                } else {
                    ASSERT_FALSE(orange) << k << " " << x << "," << y;
                }
                if (lab & vision::kGoal) {
                    ++seen[1];
                    ASSERT_TRUE(b > r + 40 && g > r + 40) << k << " " << x << "," << y;
                }
                if (lab & vision::kLine) {
                    ++seen[2];
                    ASSERT_TRUE(r > g + 20 && b > g + 30) << k << " " << x << "," << y;
                }
                if (lab == 0) {
                    ASSERT_FALSE(b > r + 40 && g > r + 40) << "unlabelled cyan " << k;
                }
            }
    }
    EXPECT_GT(seen[0], 1000);
    EXPECT_GT(seen[1], 1000);
    EXPECT_GT(seen[2], 200);
}

TEST(SimCamera, FramesFollowTheFrameClockAndLatency) {
    World w(WorldConfig{});
    CameraSimConfig c = clean();
    SimCamera cam(w, c);
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(40, 40, 0, -60));  // rolling across the view
    CameraFrame f, g;
    ASSERT_EQ(cam.capture(f, 500'000), hal::CaptureStatus::ok);
    const long k = (500'000 - c.latency_us) / c.frame_period_us;
    EXPECT_EQ(f.sequence, static_cast<std::uint32_t>(k));
    EXPECT_EQ(f.t_capture_us, k * c.frame_period_us);
    // The picture is the world at the stamped instant, not at the capture call.
    CameraFrame ref;
    LabelImage lref;
    cam.render_scene(w.sample_at(f.t_capture_us).scene, k, f.t_capture_us, ref, &lref);
    EXPECT_EQ(std::memcmp(ref.image.px, f.image.px, sizeof f.image.px), 0);
    EXPECT_EQ(std::memcmp(lref.px, cam.labels().px, sizeof lref.px), 0);
    LabelImage lnow;
    cam.render_scene(w.sample_at(500'000).scene, k, 0, ref, &lnow);
    ASSERT_GT(blob(lref, vision::kBall).area, 50);
    EXPECT_GT(blob(lnow, vision::kBall).cx - blob(lref, vision::kBall).cx, 1.0);
    // No newer frame yet: the same one again.
    ASSERT_EQ(cam.capture(g, 500'000 + 1000), hal::CaptureStatus::ok);
    EXPECT_EQ(g.sequence, f.sequence);
    ASSERT_EQ(cam.capture(g, 500'000 + c.frame_period_us), hal::CaptureStatus::ok);
    EXPECT_EQ(g.sequence, f.sequence + 1);
}

// The firmware turns labels off: the frames must not change, and no old ground truth remains.
TEST(SimCamera, LabelsOffGivesTheSameFramesAndNoLabels) {
    for (bool blur : {false, true}) {
        World w1(WorldConfig{}), w2(WorldConfig{});
        CameraSimConfig c;
        c.motion_blur = blur;
        SimCamera on(w1, c), off(w2, c);
        for (World* w : {&w1, &w2}) {
            ASSERT_TRUE(w->place_robot(Pose2{-60, 0, 0}));
            ASSERT_TRUE(w->place_ball(40, 10, 0, -30));
        }
        CameraFrame f1, f2;
        ASSERT_EQ(off.capture(f2, 100'000), hal::CaptureStatus::ok);  // labels made while on
        ASSERT_GT(blob(off.labels(), vision::kBall).area, 20);
        off.set_labels(false);
        EXPECT_FALSE(off.labels_on());
        for (int k = 2; k <= 6; ++k) {
            ASSERT_EQ(on.capture(f1, k * 100'000), hal::CaptureStatus::ok);
            ASSERT_EQ(off.capture(f2, k * 100'000), hal::CaptureStatus::ok);
            EXPECT_EQ(std::memcmp(f1.image.px, f2.image.px, sizeof f1.image.px), 0) << k;
            EXPECT_GT(blob(on.labels(), vision::kBall).area, 20) << k;
            EXPECT_EQ(blob(off.labels(), vision::kBall).area, 0) << k;
            EXPECT_EQ(blob(off.labels(), vision::kGoal).area, 0) << k;
        }
    }
}

TEST(SimCamera, SameSeedSameFramesBitForBit) {
    auto run = [](std::uint64_t seed, std::uint64_t* hash) {
        WorldConfig wc;
        wc.seed = seed;
        World w(wc);
        CameraSimConfig c;
        c.seed = seed;
        c.motion_blur = true;
        SimCamera cam(w, c);
        w.place_robot(Pose2{-40, 10, 0.2});
        w.place_ball(30, -10, -20, 10);
        std::uint64_t h = 1469598103934665603ull;
        CameraFrame f;
        for (int k = 1; k <= 20; ++k) {
            w.command(30, 0.5, w.now_us());
            cam.capture(f, k * 58'823);
            for (std::size_t i = 0; i < sizeof f.image.px; ++i)
                h = (h ^ reinterpret_cast<const std::uint8_t*>(f.image.px)[i]) * 1099511628211ull;
            for (std::size_t i = 0; i < sizeof cam.labels().px; ++i) h = (h ^ cam.labels().px[i]) * 1099511628211ull;
        }
        *hash = h;
    };
    std::uint64_t a, b, c;
    run(5, &a);
    run(5, &b);
    run(6, &c);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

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

TEST(SimCamera, DownsampledLabelsKeepMajorities) {
    LabelImage l;
    l.set_size(160, 120);
    std::memset(l.px, 0, sizeof l.px);
    l.at(0, 0) = l.at(1, 0) = vision::kBall;
    l.at(2, 0) = vision::kGoal;
    hal::sim::WorkLabelImage o;
    hal::sim::downsample_labels(l, o);
    EXPECT_EQ(o.width, 80);
    EXPECT_EQ(o.at(0, 0), vision::kBall);
    EXPECT_EQ(o.at(1, 0), 0);
}

TEST(SimCamera, RejectsACameraOfAnotherSize) {
    World w(WorldConfig{});
    CameraSimConfig c;
    c.model.width_px = 320;
    EXPECT_THROW(SimCamera(w, c), std::invalid_argument);
}

TEST(SimCamera, HalfRayRenderMatchesTheFullOneAtTheWorkSize) {
    World w(WorldConfig{});
    CameraSimConfig half = clean();
    half.render_scale = 2;
    SimCamera a(w, clean()), b(w, half);
    SceneState s;
    s.robot = Pose2{-40, 5, 0.1};
    s.ball_x_cm = 40;
    s.ball_y_cm = 0;
    CameraFrame fa, fb;
    LabelImage la, lb;
    a.render_scene(s, 0, 0, fa, &la);
    b.render_scene(s, 0, 0, fb, &lb);
    for (int y = 0; y < 120; y += 2)
        for (int x = 0; x < 160; x += 2) {
            ASSERT_EQ(lb.at(x, y), lb.at(x + 1, y + 1));
            ASSERT_EQ(fb.image.at(x, y).r, fb.image.at(x + 1, y + 1).r);
        }
    const Blob ba = blob(la, vision::kBall), bb = blob(lb, vision::kBall);
    EXPECT_NEAR(ba.cx, bb.cx, 0.5);
    EXPECT_NEAR(ba.cy, bb.cy, 0.5);
    EXPECT_NEAR(ba.area, bb.area, 0.05 * ba.area);
    const Blob ga = blob(la, vision::kGoal), gb = blob(lb, vision::kGoal);
    EXPECT_NEAR(ga.area, gb.area, 0.05 * ga.area + 8);
}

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
