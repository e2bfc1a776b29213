// The whole pipeline on synthetic frames (objects where they were drawn), its error paths, and
// the floor geometry of ball and goal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/vision/synth.hpp"
#include "vision/geometry.hpp"
#include "vision/pipeline.hpp"

namespace {

using vision::CaptureImage;
using vision::Percept;
using vision::Pipeline;
using vision::VisionConfig;

vision::View<const vision::Rgb8> cview(const CaptureImage& im) { return vision::view(im); }

TEST(Pipeline, FindsBallGoalAndLineWhereTheyWereDrawn) {
    static Pipeline p;
    ASSERT_TRUE(p.init(VisionConfig{}));
    static CaptureImage cap;
    std::mt19937 rng(21);
    int checked = 0;
    for (int it = 0; it < 200; ++it) {
        const synth::Scene s = synth::random_scene(rng);
        synth::render(s, cap, 160, 120, static_cast<std::uint32_t>(it));
        Percept out;
        p.process(cview(cap), 1000 + it, out);
        EXPECT_EQ(out.t_us, 1000 + it);
        // Expected ball centroid in the work image: mean of the drawn disc's pixels / 2.
        double sx = 0, sy = 0, n = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x)
                if (synth::truth(s, x, y) == 1) {
                    sx += x;
                    sy += y;
                    n += 1;
                }
        if (n >= 60) {  // >= 15 work pixels: well above the minimum area
            ASSERT_TRUE(out.ball.seen) << it;
            EXPECT_NEAR(out.ball.cx, (sx / n - 0.5) / 2, 1.0) << it;
            EXPECT_NEAR(out.ball.cy, (sy / n - 0.5) / 2, 1.0) << it;
            EXPECT_TRUE(out.ball.range_ok);
            ++checked;
        }
        if (s.goal) {
            EXPECT_TRUE(out.goal.seen) << it;
        }
        if (s.line) {
            EXPECT_TRUE(out.line_seen) << it;
            EXPECT_GT(out.line_features.cont_length, 0) << it;
        }
        EXPECT_EQ(out.run_overflows, 0u);
        EXPECT_EQ(out.region_overflows, 0u);
    }
    EXPECT_GT(checked, 100);
}

TEST(Pipeline, LinearAndBruceGiveTheSamePercept) {
    static Pipeline a, b;
    VisionConfig ca, cb;
    ca.classifier = vision::ClassifierKind::linear;
    cb.classifier = vision::ClassifierKind::bruce;
    ASSERT_TRUE(a.init(ca));
    ASSERT_TRUE(b.init(cb));
    static CaptureImage cap;
    std::mt19937 rng(22);
    for (int it = 0; it < 50; ++it) {
        synth::render(synth::random_scene(rng), cap, 160, 120, static_cast<std::uint32_t>(it));
        Percept pa, pb;
        a.process(cview(cap), it, pa);
        b.process(cview(cap), it, pb);
        EXPECT_EQ(pa.ball.seen, pb.ball.seen);
        EXPECT_EQ(pa.ball.area_px, pb.ball.area_px);
        EXPECT_EQ(pa.goal.area_px, pb.goal.area_px);
        EXPECT_EQ(pa.line.area_px, pb.line.area_px);
        EXPECT_EQ(pa.line_features.cont_length, pb.line_features.cont_length);
    }
}

TEST(Pipeline, MinimumAreaFiltersSmallRegions) {
    static Pipeline p;
    VisionConfig c;
    static CaptureImage cap;
    synth::Scene s;
    s.goal = s.line = false;
    s.ball_r = 3;  // about 7 work pixels
    synth::render(s, cap, 160, 120, 1);
    c.min_area_px[vision::kBallIndex] = 1;
    ASSERT_TRUE(p.init(c));
    Percept out;
    p.process(cview(cap), 0, out);
    ASSERT_TRUE(out.ball.seen);
    c.min_area_px[vision::kBallIndex] = out.ball.area_px + 1;
    ASSERT_TRUE(p.init(c));
    p.process(cview(cap), 0, out);
    EXPECT_FALSE(out.ball.seen);
}

TEST(Pipeline, WrongCaptureSizeGivesAnEmptyPerceptAndIsCounted) {
    static Pipeline p;
    ASSERT_TRUE(p.init(VisionConfig{}));
    static vision::Image<vision::Rgb8, 640, 480> big;
    synth::render(synth::Scene{}, big, 640, 480, 1);
    Percept out;
    out.ball.seen = true;
    p.process(vision::view(static_cast<const decltype(big)&>(big)), 5, out);  // 320x240 work: too big
    EXPECT_FALSE(out.ball.seen);
    EXPECT_EQ(out.t_us, 5);
    EXPECT_EQ(p.bad_frames(), 1u);
    static CaptureImage odd;
    synth::render(synth::Scene{}, odd, 159, 120, 1);
    p.process(cview(odd), 6, out);
    EXPECT_EQ(p.bad_frames(), 2u);
}

TEST(Pipeline, BadConfigIsRefusedWithAMessage) {
    static Pipeline p;
    VisionConfig c;
    c.resize_factor = 0;
    const char* err = nullptr;
    EXPECT_FALSE(p.init(c, &err));
    ASSERT_NE(err, nullptr);
    EXPECT_NE(std::string(err).find("resize_factor"), std::string::npos);
}

TEST(Geometry, PixelOnTheOpticalAxisLiesAtHeightOverTanTilt) {
    vision::CameraModel cam;  // 30 cm high, tilted 25 deg down
    const float cu = (cam.width_px - 1) / 2.0f, cv = (cam.height_px - 1) / 2.0f;
    const vision::FloorFix f = vision::locate(cam, cu, cv, 0);
    ASSERT_TRUE(f.hit);
    EXPECT_NEAR(f.distance_cm, 30.0 / std::tan(25.0 * M_PI / 180.0), 0.01);
    EXPECT_NEAR(f.bearing_deg, 0, 1e-4);
    // Left half of the image = left of the robot = positive bearing.
    EXPECT_GT(vision::locate(cam, 10, cv, 0).bearing_deg, 0);
    // Image edge: half the horizontal field of view (on the horizon plane through the lens).
    const vision::FloorFix edge = vision::locate(cam, -0.5f, cv, cam.mount_height_cm + 1000);
    EXPECT_FALSE(edge.hit && edge.distance_cm < 100);
}

TEST(Geometry, ProjectThenLocateReturnsThePoint) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(0, 1);
    for (int it = 0; it < 1000; ++it) {
        vision::CameraModel cam;
        cam.tilt_deg = -5 - 30 * u(rng);
        cam.pan_deg = -40 + 80 * u(rng);
        cam.mount_height_cm = 20 + 20 * u(rng);
        const float z = 11 * u(rng);
        const float x = 40 + 150 * u(rng), y = -60 + 120 * u(rng);
        float pu, pv;
        if (!vision::project(cam, x, y, z, pu, pv)) continue;
        const vision::FloorFix f = vision::locate(cam, pu, pv, z);
        ASSERT_TRUE(f.hit);
        const float rx = x - cam.mount_x_cm, ry = y - cam.mount_y_cm;
        EXPECT_NEAR(f.distance_cm, std::hypot(rx, ry), 1e-3f * std::hypot(rx, ry));
        EXPECT_NEAR(f.bearing_deg, std::atan2(ry, rx) * 180.0f / M_PI, 0.01f);
    }
}

TEST(Geometry, PipelineBallDistanceMatchesTheDrawnPosition) {
    // Draw a ball where a ball at a known floor position projects; the Percept must place it.
    vision::CameraModel cam;
    const float bx = 90, by = 15, br = VisionConfig{}.ball_radius_cm;
    float u, v;
    ASSERT_TRUE(vision::project(cam, bx, by, br, u, v));
    synth::Scene s;
    s.goal = s.line = false;
    s.ball_x = u;
    s.ball_y = v;
    s.ball_r = 10;
    s.noise = 0;
    static CaptureImage cap;
    synth::render(s, cap, 160, 120, 1);
    static Pipeline p;
    ASSERT_TRUE(p.init(VisionConfig{}));
    Percept out;
    p.process(cview(cap), 0, out);
    ASSERT_TRUE(out.ball.seen);
    const float rx = bx - cam.mount_x_cm, ry = by - cam.mount_y_cm;
    // One work pixel of centroid error is ~2 capture pixels: a few cm at this range.
    EXPECT_NEAR(out.ball.distance_cm, std::hypot(rx, ry), 4.0f);
    EXPECT_NEAR(out.ball.bearing_deg, std::atan2(ry, rx) * 180 / M_PI, 1.5f);
}

}  // namespace
