// A whole experiment trial through the real V4L2 code path: the simulated field renders each
// frame into the fake device (as a simulator feeding a loopback device would), the grabber
// (hal/v4l2) negotiates, dequeues, converts and stamps it, and the firmware plays on what came
// through. With BGR24 and the driver's stamps carrying the render's age, the trial must be the
// `sim` source's exactly; the same through the LD_PRELOAD shim is tests/v4l2/test_shim_trial.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "firmware/config.hpp"
#include "firmware/trial.hpp"
#include "hal/v4l2/camera.hpp"
#include "tests/v4l2/fake_v4l2.hpp"

namespace {

// The firmware's camera: the simulated camera (which also moves the field) renders, the fake
// device "captures" that picture with the render's capture time on its monotonic clock, the
// V4L2 grabber takes it from there.
class SimThroughFake final : public hal::FrameSource {
public:
    explicit SimThroughFake(std::uint32_t fourcc) {
        fake_v4l2::DeviceConfig dc;
        dc.formats = {fourcc};
        drv_ = std::make_unique<fake_v4l2::FakeDriver>(dc);
        hal::v4l2::V4l2Settings s;
        s.formats[0] = fourcc;
        s.formats[1] = 0;
        cam_ = std::make_unique<hal::v4l2::V4l2Camera>(s, *drv_);
        drv_->scene = &rendered_.image;
    }
    bool open(hal::Micros now_us) {
        drv_->mono_us = kMono0 + now_us;
        return cam_->open(now_us);
    }
    hal::FrameSource* attach(hal::FrameSource& sim) {
        sim_ = &sim;
        return this;
    }
    hal::CaptureStatus capture(hal::CameraFrame& out, hal::Micros now_us) override {
        const hal::CaptureStatus s = sim_->capture(rendered_, now_us);
        if (s != hal::CaptureStatus::ok) return s;
        drv_->mono_us = kMono0 + rendered_.t_capture_us;  // the frame was captured then...
        drv_->deliver();
        drv_->mono_us = kMono0 + now_us;                  // ... and is dequeued now
        return cam_->capture(out, now_us);
    }
    const hal::v4l2::V4l2Camera& camera() const { return *cam_; }

private:
    static constexpr hal::Micros kMono0 = 5'000'000'000;  // the kernel's clock: another origin
    std::unique_ptr<fake_v4l2::FakeDriver> drv_;
    std::unique_ptr<hal::v4l2::V4l2Camera> cam_;
    hal::FrameSource* sim_ = nullptr;
    hal::CameraFrame rendered_;
};

hal::FrameSource* hook(hal::FrameSource& sim, void* ctx) { return static_cast<SimThroughFake*>(ctx)->attach(sim); }

fw::Config soccer_config() {
    fw::Config cfg;
    std::string err;
    EXPECT_TRUE(fw::load_config("config/soccer.ini", cfg, err)) << err;
    return cfg;
}

fw::TrialSpec thesis_trial(int k) {
    fw::TrialSpec spec;
    spec.index = k;
    spec.triplet = hal::sim::kThesisTrials[k - 1];
    spec.seed = 1;
    return spec;
}

TEST(V4l2SimTrial, Bgr24TrialEqualsTheSimSourcesResult) {
    const fw::Config cfg = soccer_config();
    for (int k : {1, 14}) {
        auto sim = std::make_unique<fw::TrialResult>();
        fw::run_trial(cfg, thesis_trial(k), *sim);
        SimThroughFake cam(V4L2_PIX_FMT_BGR24);
        ASSERT_TRUE(cam.open(0)) << cam.camera().last_error();
        fw::TrialSpec spec = thesis_trial(k);
        spec.camera_hook = hook;
        spec.camera_ctx = &cam;
        auto v4l2 = std::make_unique<fw::TrialResult>();
        fw::run_trial(cfg, spec, *v4l2);
        ASSERT_EQ(v4l2->error[0], '\0') << v4l2->error;
        EXPECT_GT(sim->cycles, 50u) << "trial " << k;  // a real play, not an instant end
        EXPECT_EQ(v4l2->outcome, sim->outcome) << "trial " << k;
        EXPECT_EQ(v4l2->cycles, sim->cycles) << "trial " << k;
        for (int b = 0; b < static_cast<int>(behaviors::Behaviour::count); ++b)
            EXPECT_DOUBLE_EQ(v4l2->behaviour_s[b], sim->behaviour_s[b]) << "trial " << k << " behaviour " << b;
        EXPECT_EQ(v4l2->avoid_situations, sim->avoid_situations);
        // Every cycle's frame came through the grabber, none lost or stale.
        EXPECT_EQ(cam.camera().counters().frames_ok, v4l2->cycles) << "trial " << k;
        EXPECT_EQ(cam.camera().counters().frames_dropped, 0u);
        EXPECT_EQ(v4l2->safe_states, 0u);
    }
}

TEST(V4l2SimTrial, YuyvTrialStillScores) {
    // 4:2:2 chroma through a grabber's encoder and the grabber's decoder: not the same bytes,
    // so not the same trial to the cycle, but the same play.
    const fw::Config cfg = soccer_config();
    auto sim = std::make_unique<fw::TrialResult>();
    fw::run_trial(cfg, thesis_trial(14), *sim);
    SimThroughFake cam(V4L2_PIX_FMT_YUYV);
    ASSERT_TRUE(cam.open(0)) << cam.camera().last_error();
    fw::TrialSpec spec = thesis_trial(14);
    spec.camera_hook = hook;
    spec.camera_ctx = &cam;
    auto v4l2 = std::make_unique<fw::TrialResult>();
    fw::run_trial(cfg, spec, *v4l2);
    EXPECT_EQ(sim->outcome, fw::Outcome::goal);
    EXPECT_EQ(v4l2->outcome, fw::Outcome::goal);
    EXPECT_NEAR(v4l2->duration_s, sim->duration_s, 0.25 * sim->duration_s);
}

}  // namespace
