// The behaviours in closed loop with the simulated field and the real vision pipeline (no
// executive): the ball straight ahead is scored, and a robot that starts where turning on the
// spot jams against a wall gets out and scores (the stall escape), deterministically.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "behaviors/j48.hpp"
#include "behaviors/line_schema.hpp"
#include "behaviors/subsumption.hpp"
#include "hal/sim/sim_base.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/pipeline.hpp"

namespace {

constexpr std::int64_t kPeriodUs = 58824;

// A tree that never says collision: these tests are about the other behaviours and the stall
// escape, not about how the thesis's tree fits the simulated camera.
const char* const kNeverCollide =
    "J48 pruned tree\n---\n\ndsrRow21 <= 1000: 0 (1.0)\ndsrRow21 > 1000: 1 (1.0)\n\n"
    "Number of Leaves : 2\n\nSize of the tree : 3\n";

struct Outcome {
    bool goal = false;
    double t_s = 0;
    behaviors::ControllerStats stats;
    bool ever_stuck = false;
    double first_held_s = -1;  // when the ball first sat in the fork (the World's truth)
};

Outcome play(const hal::sim::Pose2& robot, double ball_x_cm, double ball_y_cm, double limit_s,
             const behaviors::BehaviorConfig& bcfg = behaviors::BehaviorConfig{}, bool stop_when_held = false) {
    Outcome out;
    hal::sim::SimConfig sc;
    // The field and the camera are big (frame, label image, tables): on the heap, not the stack.
    auto world_p = std::make_unique<hal::sim::World>(sc.world);
    hal::sim::World& world = *world_p;
    world.reset(1);
    EXPECT_TRUE(world.place_robot(robot));
    EXPECT_TRUE(world.place_ball(ball_x_cm, ball_y_cm));
    auto cam_p = std::make_unique<hal::sim::SimCamera>(world, sc.camera);
    hal::sim::SimCamera& cam = *cam_p;
    hal::sim::SimBase base(world, sc.base);
    static vision::Pipeline vp;
    const char* verr = nullptr;
    EXPECT_TRUE(vp.init(vision::VisionConfig{}, &verr)) << (verr ? verr : "");
    static behaviors::J48Tree tree;
    std::string err;
    EXPECT_TRUE(tree.parse(kNeverCollide, "never.j48", behaviors::line_feature_schema(), err)) << err;
    behaviors::Controller c;
    EXPECT_TRUE(c.init(bcfg, tree, err)) << err;
    static hal::CameraFrame frame;
    vision::Percept p;
    hal::BaseState bs;
    for (std::int64_t t = 0; t < static_cast<std::int64_t>(limit_s * 1e6); t += kPeriodUs) {
        if (cam.capture(frame, t) != hal::CaptureStatus::ok) continue;
        vp.process(vision::view(frame.image), frame.t_capture_us, p);
        const behaviors::MotionCommand m = c.step(p, t, bs.left_stall || bs.right_stall);
        hal::BaseCommand cmd;
        cmd.trans_mm_s = m.trans_mm_s;
        cmd.rot_deg_s = m.rot_deg_s;
        base.command(cmd, t);
        base.poll(bs, t);
        if (world.truth().stuck) out.ever_stuck = true;
        if (world.truth().ball_held && out.first_held_s < 0) {
            out.first_held_s = static_cast<double>(t) * 1e-6;
            if (stop_when_held) break;
        }
        if (world.truth().goals > 0) {
            out.goal = true;
            out.t_s = static_cast<double>(t) * 1e-6;
            break;
        }
    }
    out.stats = c.stats();
    return out;
}

}  // namespace

TEST(ClosedLoop, BallStraightAheadIsScored) {
    const Outcome o = play({-30, 0, 0}, 30, 0, 30);
    EXPECT_TRUE(o.goal);
    EXPECT_LT(o.t_s, 15.0);
    EXPECT_GT(o.stats.cycles_in[static_cast<int>(behaviors::Behaviour::approaching_ball)], 0u);
    EXPECT_GT(o.stats.cycles_in[static_cast<int>(behaviors::Behaviour::shooting)], 0u);
}

// Thesis trial 15's start, (7,8,4): 30 cm from the end wall, facing a side wall; the first
// search turn sweeps the fork into the end wall. Without the escape the robot stays jammed.
TEST(ClosedLoop, JammedFirstTurnIsEscapedAndTheBallScored) {
    const Outcome o = play({-60, 0, M_PI / 2}, 45, -15, 90);
    EXPECT_TRUE(o.goal) << "no goal in 90 s";
    EXPECT_GT(o.stats.stall_escapes, 0u);
}

// A ball flush against a side wall, the robot 80 cm from it and 50 deg off the wall's normal,
// either side: aiming off the ball toward the normal (wall_square_gain, from the wall line's
// tilt) it comes in square enough for the fork and catches the ball; aiming at the ball a prong
// tip meets the wall first and it does not within the same time. (With the 10 cm prongs a ball
// at a wall is caught aiming straight at it from up to ~40 deg off the normal; from 45-50 deg
// only with the aim.)
TEST(ClosedLoop, ABallAtASideWallIsCaughtComingInSquare) {
    for (double a_deg : {50.0, -50.0}) {
        const double bx = 0, by = 50.5, a = a_deg * M_PI / 180, r = 80;
        const double rx = bx + r * std::sin(a), ry = by - r * std::cos(a);
        const hal::sim::Pose2 start{rx, ry, std::atan2(by - ry, bx - rx)};
        behaviors::BehaviorConfig on;
        ASSERT_GT(on.approaching_ball.wall_square_gain, 0);
        const Outcome with = play(start, bx, by, 12, on, true);
        EXPECT_GE(with.first_held_s, 0) << a_deg << " deg: not caught in 12 s";
        behaviors::BehaviorConfig off = on;
        off.approaching_ball.wall_square_gain = 0;
        const Outcome without = play(start, bx, by, 12, off, true);
        EXPECT_LT(without.first_held_s, 0) << a_deg << " deg: caught without aiming off, at " << without.first_held_s;
    }
}
