// Simulated camera, when: frames on the frame clock with the latency (the world at the stamped
// instant), labels off changing no frame, the same seed giving the same frames bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "tests/sim/camera_util.hpp"

using namespace sim_camera_test;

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
