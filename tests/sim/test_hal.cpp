// Simulated base over the world, and the fault wrappers over frame sources and bases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hal/sim/faults.hpp"
#include "hal/sim/sim_base.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"

using namespace hal;
using namespace hal::sim;

TEST(SimBase, ReportsOdometryAtTheReportPeriodInP2osUnits) {
    WorldConfig wc;
    wc.robot.odom_error = 0;
    wc.robot.slip_sigma = 0;
    World w(wc);
    SimBase base(w, BaseSimConfig{});
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(-60, 45));
    for (int k = 0; k < 30; ++k) base.command(BaseCommand{2000, 0}, k * 100'000);  // clamped to 750
    BaseState s;
    ASSERT_EQ(base.poll(s, 3'050'000), BaseStatus::ok);
    EXPECT_EQ(s.t_us, 3'000'000);
    EXPECT_TRUE(s.link_ok);
    EXPECT_GT(s.left_mm_s, 740);
    EXPECT_LE(s.left_mm_s, 750);
    EXPECT_EQ(s.left_mm_s, s.right_mm_s);
    EXPECT_NEAR(s.x_mm, (w.sample_at(3'000'000).scene.robot.x_cm + 60) * 10, 1e-6);
    EXPECT_NEAR(s.y_mm, 0, 1e-6);
    base.stop(3'100'000);
    ASSERT_EQ(base.poll(s, 5'000'000), BaseStatus::ok);
    EXPECT_EQ(s.left_mm_s, 0);
}

TEST(SimBase, ReportsStallsAgainstAWall) {
    World w(WorldConfig{});
    SimBase base(w, BaseSimConfig{});
    ASSERT_TRUE(w.place_robot(Pose2{0, 0, M_PI / 2}));
    ASSERT_TRUE(w.place_ball(-60, -45));
    BaseState s;
    for (int k = 0; k < 60; ++k) base.command(BaseCommand{300, 0}, k * 100'000);
    ASSERT_EQ(base.poll(s, 6'000'000), BaseStatus::ok);
    EXPECT_TRUE(s.left_stall);
    EXPECT_TRUE(s.right_stall);
    EXPECT_TRUE(w.truth().stuck);
}

namespace {
// A frame source that counts calls and paints a known pattern.
class Pattern final : public FrameSource {
public:
    CaptureStatus capture(CameraFrame& out, Micros now_us) override {
        out.image.set_size(160, 120);
        for (int i = 0; i < 160 * 120; ++i) out.image.px[i] = vision::Rgb8{10, 20, 30};
        out.t_capture_us = now_us;
        ++calls;
        return CaptureStatus::ok;
    }
    int calls = 0;
};
}  // namespace

TEST(Faults, DropsEveryNthFrame) {
    Pattern p;
    FrameFaultConfig c;
    c.drop_every_n = 3;
    FaultyFrameSource f(p, c);
    CameraFrame fr;
    int dropped = 0;
    for (int k = 1; k <= 9; ++k) {
        const CaptureStatus s = f.capture(fr, k * 1000);
        EXPECT_EQ(s == CaptureStatus::dropped, k % 3 == 0) << k;
        dropped += s == CaptureStatus::dropped;
    }
    EXPECT_EQ(dropped, 3);
    EXPECT_EQ(f.stats().dropped, 3u);
    EXPECT_EQ(p.calls, 6);
}

TEST(Faults, StallBlocksTheSimulatedClockThenTimesOut) {
    Pattern p;
    SimClock clock(0);
    FrameFaultConfig c;
    c.stall = FaultWindow{100'000, 250'000};
    FaultyFrameSource f(p, c, &clock);
    CameraFrame fr;
    clock.set_us(50'000);
    EXPECT_EQ(f.capture(fr, clock.now_us()), CaptureStatus::ok);
    clock.set_us(120'000);
    EXPECT_EQ(f.capture(fr, clock.now_us()), CaptureStatus::timeout);
    EXPECT_EQ(clock.now_us(), 350'000);
    EXPECT_EQ(f.capture(fr, clock.now_us()), CaptureStatus::ok);
    EXPECT_EQ(f.stats().stalled, 1u);
}

TEST(Faults, CorruptFramesReportedOrSilentlyDamaged) {
    Pattern p;
    FrameFaultConfig c;
    c.corrupt_every_n = 2;
    FaultyFrameSource loud(p, c);
    CameraFrame fr;
    EXPECT_EQ(loud.capture(fr, 0), CaptureStatus::ok);
    EXPECT_EQ(loud.capture(fr, 1), CaptureStatus::corrupt);
    c.corrupt_silently = true;
    FaultyFrameSource quiet(p, c);
    EXPECT_EQ(quiet.capture(fr, 0), CaptureStatus::ok);
    EXPECT_EQ(quiet.capture(fr, 1), CaptureStatus::ok);
    int damaged = 0;
    for (int i = 0; i < 160 * 120; ++i)
        damaged += fr.image.px[i].r != 10 || fr.image.px[i].g != 20 || fr.image.px[i].b != 30;
    EXPECT_GT(damaged, 10);
    EXPECT_EQ(quiet.stats().corrupted, 1u);
}

TEST(Faults, RandomDropsFollowTheProbabilityAndTheSeed) {
    Pattern p;
    FrameFaultConfig c;
    c.drop_probability = 0.25;
    c.seed = 9;
    FaultyFrameSource a(p, c), b(p, c);
    CameraFrame fr;
    int n = 0;
    for (int k = 0; k < 4000; ++k) {
        const bool da = a.capture(fr, k) == CaptureStatus::dropped;
        const bool db = b.capture(fr, k) == CaptureStatus::dropped;
        EXPECT_EQ(da, db);
        n += da;
    }
    EXPECT_NEAR(n / 4000.0, 0.25, 0.03);
}

TEST(Faults, BaseLinkDropLosesCommandsAndTheWatchdogStopsTheRobot) {
    WorldConfig wc;
    World w(wc);
    SimBase sim(w, BaseSimConfig{});
    BaseFaultConfig c;
    c.link_down = FaultWindow{1'000'000, -1};
    FaultyRobotBase base(sim, c);
    ASSERT_TRUE(w.place_robot(Pose2{-60, 0, 0}));
    ASSERT_TRUE(w.place_ball(-60, 45));
    EXPECT_EQ(base.command(BaseCommand{200, 0}, 900'000), BaseStatus::ok);
    BaseState s;
    EXPECT_EQ(base.poll(s, 1'100'000), BaseStatus::link_down);
    EXPECT_FALSE(s.link_ok);
    EXPECT_EQ(base.command(BaseCommand{0, 0}, 1'100'000), BaseStatus::link_down);
    base.stop(1'150'000);
    EXPECT_EQ(base.stats().lost_stops, 1u);
    w.advance_to(2'000'000);
    EXPECT_GT(w.truth().trans_cm_s, 15.0);  // still driving on the last setpoint
    w.advance_to(3'500'000);                // 2 s watchdog after the last command got through
    EXPECT_EQ(w.truth().trans_cm_s, 0.0);
}

TEST(Faults, StaleReportsRepeatTheLastOne) {
    World w(WorldConfig{});
    SimBase sim(w, BaseSimConfig{});
    BaseFaultConfig c;
    c.stale_reports = FaultWindow{1'000'000, 500'000};
    FaultyRobotBase base(sim, c);
    BaseState s;
    ASSERT_EQ(base.poll(s, 950'000), BaseStatus::ok);
    EXPECT_EQ(s.t_us, 900'000);
    ASSERT_EQ(base.poll(s, 1'300'000), BaseStatus::ok);
    EXPECT_EQ(s.t_us, 900'000);
    ASSERT_EQ(base.poll(s, 1'600'000), BaseStatus::ok);
    EXPECT_EQ(s.t_us, 1'600'000);
}
