// Tests of the prediction over the latency: ball and goal moved by the robot's own motion from
// the frame's capture time to the cycle time.
#include <gtest/gtest.h>

#include <cmath>

#include "behaviors/prediction.hpp"

using namespace behaviors;

namespace {

vision::Percept ball_ahead(float bearing_deg, float distance_cm, std::int64_t t_us) {
    vision::Percept p;
    p.t_us = t_us;
    p.ball.seen = true;
    p.ball.range_ok = true;
    p.ball.bearing_deg = bearing_deg;
    p.ball.distance_cm = distance_cm;
    p.goal = p.ball;
    return p;
}

}  // namespace

TEST(Prediction, MovingAnObservationByARotationShiftsItsBearingOnly) {
    vision::ObjectObservation o;
    o.seen = true;
    o.range_ok = true;
    o.bearing_deg = 10;
    o.distance_cm = 100;
    Pose2f a, b;
    b.th_rad = 5 * 0.017453293f;  // turned 5 deg left about the centre: the camera moved too
    move_observation(o, a, b, 0);
    EXPECT_NEAR(o.bearing_deg, 5.0f, 1e-3);
    EXPECT_NEAR(o.distance_cm, 100.0f, 1e-3);
    vision::ObjectObservation f = o;
    Pose2f c = a;
    c.x_cm = 20;  // driven 20 cm straight at it
    f.bearing_deg = 0;
    move_observation(f, a, c, 15);
    EXPECT_NEAR(f.distance_cm, 80.0f, 1e-3);
    EXPECT_NEAR(f.bearing_deg, 0.0f, 1e-3);
}

TEST(Prediction, WithOdometryTheTurnSinceTheFrameIsTakenOff) {
    Prediction pr;
    PredictionConfig cfg;
    MotionCommand last;
    Odometry odo;
    odo.valid = true;
    odo.t_us = 0;
    pr.apply(ball_ahead(0, 100, 0), 0, &odo, last, cfg, 15);
    // 100 ms later the base reports 3 deg turned (30 deg/s); the frame is 100 ms old.
    odo.t_us = 100000;
    odo.th_rad = 3 * 0.017453293f;
    const vision::Percept q = pr.apply(ball_ahead(10, 100, 0), 100000, &odo, last, cfg, 15);
    EXPECT_LT(q.ball.bearing_deg, 10.0f - 2.0f);  // about 3 deg less (the camera is off the centre)
    EXPECT_GT(q.ball.bearing_deg, 10.0f - 4.0f);
    EXPECT_FLOAT_EQ(q.goal.bearing_deg, q.ball.bearing_deg);
    PredictionConfig off;
    off.predict = false;
    EXPECT_EQ(pr.apply(ball_ahead(10, 100, 0), 100000, &odo, last, off, 15).ball.bearing_deg, 10.0f);
}

TEST(Prediction, WithoutOdometryTheLastCommandIsPlayedOverTheLatency) {
    Prediction pr;
    PredictionConfig cfg;
    MotionCommand last;
    last.rot_deg_s = -50;  // turning right: an object seen straight ahead is now to the left
    const vision::Percept q = pr.apply(ball_ahead(0, 100, 0), 100000, nullptr, last, cfg, 15);
    EXPECT_GT(q.ball.bearing_deg, 4.0f);
    EXPECT_LT(q.ball.bearing_deg, 7.0f);
    vision::Percept unseen = ball_ahead(0, 100, 0);
    unseen.ball.seen = false;
    EXPECT_EQ(pr.apply(unseen, 100000, nullptr, last, cfg, 15).ball.bearing_deg, 0.0f);
}
