// The sim-odometry camera and its virtual ball, on given odometry (a scripted base, no serial
// line): the view from the start pose composed with odometry, and the ball's roll, hold, shot,
// walls and goal.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/config.hpp"
#include "firmware/firmware.hpp"
#include "hal/hil/odometry_camera.hpp"
#include "hal/hil/virtual_ball.hpp"
#include "hal/sim/render.hpp"
#include "vision/classifier.hpp"

namespace {

using hal::BaseState;
using hal::Micros;
using hal::sim::Pose2;

// A base whose odometry the test sets; it records what it is told.
struct ScriptedBase final : hal::RobotBase {
    BaseState st;
    int polls = 0, stops = 0;
    hal::BaseCommand last;
    hal::BaseStatus command(const hal::BaseCommand& c, Micros) override {
        last = c;
        return hal::BaseStatus::ok;
    }
    hal::BaseStatus poll(BaseState& out, Micros) override {
        ++polls;
        out = st;
        return hal::BaseStatus::ok;
    }
    void stop(Micros) override {
        ++stops;
        last = hal::BaseCommand{};
    }
};

fw::Config sim_cfg() {
    fw::Config c;
    c.apply_camera_model();
    return c;
}

// Column of the centroid of the ball-labelled pixels; -1 when there are none.
double ball_column(const hal::sim::LabelImage& labels, int* count = nullptr) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < labels.height; ++y)
        for (int x = 0; x < labels.width; ++x)
            if (labels.at(x, y) & vision::kBall) {
                sum += x + 0.5;
                ++n;
            }
    if (count) *count = n;
    return n ? sum / n : -1;
}

// Where the renderer puts the ball centre for the robot at pose p (an independent projection).
double projected_column(const fw::Config& c, const Pose2& p, double bx, double by) {
    hal::sim::Renderer r(c.sim.world, c.sim.camera);
    hal::sim::SceneState s;
    s.robot = p;
    s.ball_x_cm = bx;
    s.ball_y_cm = by;
    double u = 0, v = 0;
    EXPECT_TRUE(r.project(s, bx, by, c.sim.world.ball.radius_cm, u, v));
    return u;
}

hal::hil::OdometryCameraConfig facing_ball_cfg() {
    hal::hil::OdometryCameraConfig oc;
    oc.start_x_cm = -40;
    oc.start_y_cm = -30;
    oc.start_theta_deg = 90;  // facing +y, along the field's width
    oc.ball_x_cm = -40;
    oc.ball_y_cm = 40;
    return oc;
}

TEST(OdometryPose, OdometryIsComposedOntoTheStartPose) {
    const hal::hil::OdometryCameraConfig oc = facing_ball_cfg();
    const Pose2 p = hal::hil::field_pose(oc, 200, 50, 0.25);  // 20 cm ahead, 5 cm left, turned
    EXPECT_NEAR(p.x_cm, -40 - 5, 1e-9);                       // left of +y is -x
    EXPECT_NEAR(p.y_cm, -30 + 20, 1e-9);
    EXPECT_NEAR(p.theta_rad, M_PI / 2 + 0.25, 1e-12);
}

TEST(OdometryCamera, BallStraightAheadWhenTheOdometryPoseFacesIt) {
    const fw::Config c = sim_cfg();
    ScriptedBase base;
    hal::hil::OdometryCamera cam(base, c.sim.world, c.sim.camera, facing_ball_cfg());
    base.st.t_us = 1'000'000;
    base.st.x_mm = 200;  // 20 cm along the start heading: at (-40, -10), ball 50 cm ahead
    hal::CameraFrame f;
    ASSERT_EQ(cam.capture(f, 1'000'000), hal::CaptureStatus::ok);
    EXPECT_EQ(base.polls, 1);  // the camera read the base itself
    EXPECT_NEAR(cam.pose().x_cm, -40, 1e-6);
    EXPECT_NEAR(cam.pose().y_cm, -10, 1e-6);
    int n = 0;
    const double col = ball_column(cam.labels(), &n);
    EXPECT_GT(n, 50);
    EXPECT_NEAR(col, vision::kCaptureWidth / 2.0, 1.0);
    EXPECT_NEAR(col, projected_column(c, cam.pose(), -40, 40), 1.0);
    EXPECT_EQ(f.t_capture_us, 1'000'000 - c.sim.camera.latency_us);
    EXPECT_EQ(f.image.width, vision::kCaptureWidth);
}

TEST(OdometryCamera, TurningLeftInOdometryMovesTheBallRightInTheImage) {
    const fw::Config c = sim_cfg();
    ScriptedBase base;
    hal::hil::OdometryCamera cam(base, c.sim.world, c.sim.camera, facing_ball_cfg());
    base.st.t_us = 1'000'000;
    base.st.x_mm = 200;
    base.st.theta_rad = 12 * M_PI / 180;  // CCW
    hal::CameraFrame f;
    ASSERT_EQ(cam.capture(f, 1'000'000), hal::CaptureStatus::ok);
    const double col = ball_column(cam.labels());
    EXPECT_GT(col, vision::kCaptureWidth / 2.0 + 15);
    EXPECT_NEAR(col, projected_column(c, cam.pose(), -40, 40), 2.5);  // a sphere off axis
    base.st.theta_rad = -12 * M_PI / 180;
    ASSERT_EQ(cam.capture(f, 1'060'000), hal::CaptureStatus::ok);
    EXPECT_LT(ball_column(cam.labels()), vision::kCaptureWidth / 2.0 - 15);
}

TEST(OdometryCamera, StaleReportIsMovedToTheFrameInstantWithTheWheelSpeeds) {
    const fw::Config c = sim_cfg();
    ScriptedBase base;
    hal::hil::OdometryCamera cam(base, c.sim.world, c.sim.camera, facing_ball_cfg());
    base.st.t_us = 1'000'000;
    base.st.left_mm_s = base.st.right_mm_s = 100;  // 10 cm/s straight on
    hal::CameraFrame f;
    const Micros now = 1'000'000 + 100'000 + c.sim.camera.latency_us;  // frame instant 100 ms later
    ASSERT_EQ(cam.capture(f, now), hal::CaptureStatus::ok);
    EXPECT_NEAR(cam.pose().y_cm, -30 + 1.0, 1e-6);
    // A report far older than max_extrapolation_us is moved by that much only.
    ASSERT_EQ(cam.capture(f, now + 5'000'000), hal::CaptureStatus::ok);
    EXPECT_NEAR(cam.pose().y_cm, -30 + 2.0, 1e-6);
}

TEST(OdometryCamera, LeavingTheFieldFailsTheCaptureAndTheFirmwareHoldsZero) {
    fw::Config c = sim_cfg();
    ScriptedBase base;
    hal::hil::OdometryCamera cam(base, c.sim.world, c.sim.camera, facing_ball_cfg());
    static fw::Firmware firmware;  // big: static
    hal::SimClock clk(1'000'000);
    std::string err;
    ASSERT_TRUE(firmware.init(c, clk, clk, cam, base, err)) << err;
    base.st.t_us = clk.now_us();
    firmware.run(3, nullptr);  // frames arrive: the behaviours command some motion
    EXPECT_TRUE(base.last.trans_mm_s != 0 || base.last.rot_deg_s != 0);
    EXPECT_EQ(cam.outside_frames(), 0u);
    // Odometry says the robot went 75 cm on, through the wall at y = +60 (the real robot is not
    // stopped by a virtual wall): no frame, safe state, zero.
    base.st.y_mm = 0;
    base.st.x_mm = 750 + 10.0 * facing_ball_cfg().leave_margin_cm;
    base.st.t_us = clk.now_us();
    hal::CameraFrame f;
    EXPECT_EQ(cam.capture(f, clk.now_us()), hal::CaptureStatus::dropped);
    const int stops0 = base.stops;
    firmware.run(5, nullptr);
    EXPECT_EQ(base.stops, stops0 + 5);
    EXPECT_EQ(base.last.trans_mm_s, 0);
    EXPECT_EQ(base.last.rot_deg_s, 0);
    EXPECT_EQ(cam.outside_frames(), 6u);
    EXPECT_EQ(firmware.blackboard().faults.capture[static_cast<int>(hal::CaptureStatus::dropped)], 5u);
    // Carried back inside: frames again.
    base.st.x_mm = 200;
    EXPECT_EQ(cam.capture(f, clk.now_us()), hal::CaptureStatus::ok);
}

// --- the virtual ball's kinematics ------------------------------------------------------------

struct BallRig {
    hal::sim::WorldConfig w;
    hal::hil::VirtualBall ball{w};
    Pose2 robot;  // at the field centre facing the goal
    Micros t = 0;
    double v = 0;  // cm/s, straight on
    // Drives straight for ms at speed v_new (reached at once), accel given for the release rule.
    void drive(double v_new, double accel, int ms) {
        v = v_new;
        for (int i = 0; i < ms / 10; ++i) {
            t += 10'000;
            robot.x_cm += v * 0.01;
            ball.update(robot, hal::hil::BodySpeed{v, 0}, accel, t);
        }
    }
};

TEST(VirtualBall, FastImpactKicksItAndItBouncesOffTheSideWall) {
    hal::sim::WorldConfig w;
    hal::hil::VirtualBall b(w);
    Pose2 p{0, -45, M_PI / 2};  // facing +y, the ball 55 cm ahead
    b.place(0, 10, p, 0);
    Micros t = 0;
    // 50 cm/s into the fork (faster than capture_speed): kicked ahead, not caught.
    while (b.state().contacts == 0 && t < 3'000'000) {
        t += 10'000;
        p.y_cm += 0.5;
        b.update(p, hal::hil::BodySpeed{50, 0}, 0, t);
    }
    ASSERT_GT(b.state().contacts, 0u);
    EXPECT_FALSE(b.state().held);
    EXPECT_NEAR(b.state().vy_cm_s, 50 * (1 + w.robot.restitution), 1.0);
    // The robot stops; the ball rolls on, hits the +y wall and comes back slower.
    const double vy_kick = b.state().vy_cm_s;
    double max_y = 0, vy_at_wall = 0;
    for (int i = 0; i < 200 && b.state().vy_cm_s >= 0; ++i) {
        vy_at_wall = b.state().vy_cm_s;
        t += 10'000;
        b.update(p, hal::hil::BodySpeed{0, 0}, -50, t);
        max_y = std::max(max_y, b.state().y_cm);
    }
    EXPECT_FALSE(b.state().held);
    EXPECT_LE(max_y, w.field.width_cm / 2 - w.ball.radius_cm);  // never into the wall...
    EXPECT_GT(max_y, w.field.width_cm / 2 - w.ball.radius_cm - 0.5);  // ...but up to it
    EXPECT_LT(vy_at_wall, vy_kick);  // rolling friction
    ASSERT_LT(b.state().vy_cm_s, 0);
    EXPECT_NEAR(-b.state().vy_cm_s, w.ball.wall_restitution * vy_at_wall, 0.5);
}

TEST(VirtualBall, IsHeldInTheForkPocketAndCarried) {
    BallRig r;
    r.ball.place(60, 0, r.robot, 0);
    r.drive(20, 0, 2000);  // 40 cm at 20 cm/s: reaches the ball (pocket ~36 cm ahead) gently
    ASSERT_TRUE(r.ball.state().held);
    const double pocket = hal::sim::World::pocket_x_cm(r.w);
    EXPECT_NEAR(r.ball.state().x_cm - r.robot.x_cm, pocket, 0.5);
    // A gentle stop (braking 20 cm/s^2 < hold_accel) keeps it.
    r.drive(0, -20, 500);
    EXPECT_TRUE(r.ball.state().held);
    EXPECT_EQ(r.ball.state().releases, 0u);
}

TEST(VirtualBall, LeavesWithTheRobotsSpeedOnAShotAndScores) {
    BallRig r;
    r.robot.x_cm = -60;
    r.ball.place(-20, 0, r.robot, 0);
    r.drive(20, 0, 1000);
    ASSERT_TRUE(r.ball.state().held);
    r.drive(70, 0, 300);  // the run-up: still held at constant speed
    ASSERT_TRUE(r.ball.state().held);
    const double v_shot = r.v;
    // Hard stop: braking beyond hold_accel at a pocket speed above release_speed.
    r.v = 0;
    r.t += 10'000;
    r.ball.update(r.robot, hal::hil::BodySpeed{v_shot, 0}, -(r.w.robot.hold_accel_cm_s2 + 20), r.t);
    EXPECT_FALSE(r.ball.state().held);
    EXPECT_EQ(r.ball.state().releases, 1u);
    EXPECT_NEAR(r.ball.state().vx_cm_s, v_shot, 0.5);
    // It rolls on (friction only) into the goal 60-odd cm away and stays in the padded box.
    r.drive(0, 0, 6000);
    EXPECT_EQ(r.ball.state().goals, 1u);
    EXPECT_TRUE(r.ball.state().in_goal);
    EXPECT_LE(r.ball.state().x_cm, r.w.field.length_cm / 2 + r.w.field.goal_depth_cm - r.w.ball.radius_cm + 1e-9);
}

}  // namespace
