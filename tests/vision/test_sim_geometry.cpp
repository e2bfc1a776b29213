// Ball and goal ranging on the simulator's renders (true spheres, perspective, noise): the
// Percept's distance and bearing against the scene's geometry, including balls cut by the
// image border.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <memory>

#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/pipeline.hpp"

namespace {

struct Sim {
    hal::sim::SimConfig cfg;
    std::unique_ptr<hal::sim::World> world;
    std::unique_ptr<hal::sim::SimCamera> cam;
    hal::CameraFrame frame;
    Sim() {
        world = std::make_unique<hal::sim::World>(cfg.world);
        cam = std::make_unique<hal::sim::SimCamera>(*world, cfg.camera);
    }
};

// Vision set up for the simulated camera: its model and the simulated ball's size.
vision::VisionConfig vision_config(const Sim& sim) {
    vision::VisionConfig vc;
    vc.camera = sim.cfg.camera.model;
    vc.ball_radius_cm = static_cast<float>(sim.cfg.world.ball.radius_cm);
    return vc;
}

TEST(SimGeometry, BallDistanceAndBearingFromNearToFar) {
    static Sim sim;
    static vision::Pipeline p;
    const vision::VisionConfig vc = vision_config(sim);
    ASSERT_TRUE(p.init(vc));
    const vision::CameraModel& m = vc.camera;
    int cut_top = 0, cut_bottom = 0, tested = 0;
    double worst_cut = 0, worst_whole = 0;
    std::int64_t k = 0;
    // Robot at the field's centre facing +x; ball at 30..140 cm ahead of the lens, a little aside.
    for (double ahead = 30; ahead <= 140; ahead += 5)
        for (double side : {-15.0, 0.0, 12.0}) {
            hal::sim::SceneState s;
            s.robot = hal::sim::Pose2{-60, 0, 0};
            s.ball_x_cm = s.robot.x_cm + m.mount_x_cm + ahead;
            s.ball_y_cm = side;
            if (hal::sim::World::ball_clearance(sim.cfg.world, s.robot, s.ball_x_cm, s.ball_y_cm) < 1) continue;
            sim.cam->render_scene(s, k, k * 33367, sim.frame, nullptr);
            ++k;
            vision::Percept out;
            p.process(vision::view(static_cast<const vision::CaptureImage&>(sim.frame.image)), k, out);
            if (!out.ball.seen || out.ball.area_px < 30) continue;  // mostly out of view
            ++tested;
            cut_top += out.ball.y0 == 0;
            cut_bottom += out.ball.y1 == 59;
            const double dx = ahead, dy = side - m.mount_y_cm;
            const double dist = std::hypot(dx, dy), bearing = std::atan2(dy, dx) * 180 / M_PI;
            ASSERT_TRUE(out.ball.range_ok);
            const bool cut = out.ball.y0 == 0 || out.ball.y1 == 59;
            const double rel = std::abs(out.ball.distance_cm - std::hypot(ahead, side - m.mount_y_cm)) /
                               std::hypot(ahead, side - m.mount_y_cm);
            (cut ? worst_cut : worst_whole) = std::max(cut ? worst_cut : worst_whole, rel);
            // Work pixels are 2 capture pixels: ~1% of range per pixel far away; 6% + 2 cm.
            EXPECT_NEAR(out.ball.distance_cm, dist, 0.06 * dist + 2) << "ahead " << ahead << " side " << side
                                                                     << " box y " << out.ball.y0 << ".." << out.ball.y1;
            // A ball cut by the left or right border: only part of its outline is seen, so its
            // bearing is less certain (seen since the shorter fork lets the near, wide-aside
            // balls into this test: 35 cm ahead, 15 cm aside, -19.9 for -23.2 deg). Within
            // 4 deg for those; 2 deg for every other ball.
            const bool cut_side = out.ball.x0 == 0 || out.ball.x1 == 79;
            EXPECT_NEAR(out.ball.bearing_deg, bearing, cut_side ? 4.0 : 2.0)
                << "ahead " << ahead << " side " << side << " box x " << out.ball.x0 << ".." << out.ball.x1
                << " y " << out.ball.y0 << ".." << out.ball.y1;
        }
    std::printf("worst relative distance error: whole balls %.3f, balls cut by the border %.3f\n", worst_whole,
                worst_cut);
    // Measured 0.020 and 0.034; ranging cut balls from their centroid instead gave 0.064.
    EXPECT_LT(worst_whole, 0.03);
    EXPECT_LT(worst_cut, 0.045);
    EXPECT_GT(tested, 40);
    EXPECT_GT(cut_top, 3);     // the far balls reach over the top border
    EXPECT_GE(cut_bottom, 2);  // the nearest ones below the bottom border
}

TEST(SimGeometry, GoalDistanceFromItsFloorEdge) {
    static Sim sim;
    static vision::Pipeline p;
    vision::VisionConfig vc;
    vc.camera = sim.cfg.camera.model;
    ASSERT_TRUE(p.init(vc));
    const double goal_x = sim.cfg.world.field.length_cm / 2;
    int tested = 0;
    std::int64_t k = 0;
    for (double robot_x = -60; robot_x <= 40; robot_x += 5) {
        hal::sim::SceneState s;
        s.robot = hal::sim::Pose2{robot_x, 0, 0};
        s.ball_x_cm = -80;  // behind the robot
        s.ball_y_cm = 50;
        sim.cam->render_scene(s, k, k * 33367, sim.frame, nullptr);
        ++k;
        vision::Percept out;
        p.process(vision::view(static_cast<const vision::CaptureImage&>(sim.frame.image)), k, out);
        ASSERT_TRUE(out.goal.seen) << robot_x;
        // Both posts in view: the lowest cyan row is where the posts meet the floor, so the
        // distance is the forward distance to the goal mouth. (Closer in, the simulator's box
        // goal shows only its back wall, 25 cm further: that is what is ranged then.)
        if (out.goal.x0 == 0 || out.goal.x1 == 79) continue;
        ++tested;
        const double dist = goal_x - (robot_x + vc.camera.mount_x_cm);
        EXPECT_NEAR(out.goal.distance_cm, dist, 0.06 * dist + 2) << robot_x;
        EXPECT_NEAR(out.goal.bearing_deg, 0, 2.0) << robot_x;
    }
    EXPECT_GT(tested, 4);
}

}  // namespace

// The band profile (Percept::wall): every sampled column's floor point lies on a wall of the
// rendered field, facing a wall square, at an angle, and into a corner.
TEST(SimGeometry, WallProfilePointsLieOnTheWalls) {
    static Sim sim;
    static vision::Pipeline p;
    const vision::VisionConfig vc = vision_config(sim);
    ASSERT_TRUE(p.init(vc));
    const double hx = sim.cfg.world.field.length_cm / 2, hy = sim.cfg.world.field.width_cm / 2;
    const double goal_half = sim.cfg.world.field.goal_width_cm / 2;
    struct Case {
        double x, y, deg;
    } cases[] = {{-20, 0, 180}, {-40, 10, 180}, {0, 0, 90}, {0, -10, -90}, {-30, 20, 150},
                 {-40, 20, 135}, {30, -20, -60}, {-10, -10, -135}, {10, 30, 90}};
    std::int64_t k = 0;
    double worst = 0;
    for (const Case& c : cases) {
        hal::sim::SceneState s;
        s.robot = hal::sim::Pose2{c.x, c.y, c.deg * M_PI / 180};
        // The ball behind the robot, out of view.
        s.ball_x_cm = c.x - 35 * std::cos(s.robot.theta_rad);
        s.ball_y_cm = c.y - 35 * std::sin(s.robot.theta_rad);
        sim.cam->render_scene(s, k, k * 33367, sim.frame, nullptr);
        ++k;
        vision::Percept out;
        p.process(vision::view(static_cast<const vision::CaptureImage&>(sim.frame.image)), k, out);
        EXPECT_GE(out.wall.n, 20) << "pose " << c.x << " " << c.y << " " << c.deg;
        const double cs = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
        for (int i = 0; i < out.wall.n; ++i) {
            const double fx = c.x + cs * out.wall.x_cm[i] - sn * out.wall.y_cm[i];
            const double fy = c.y + sn * out.wall.x_cm[i] + cs * out.wall.y_cm[i];
            double d = std::min({std::fabs(fx + hx), std::fabs(hy - fy), std::fabs(fy + hy)});
            if (std::fabs(fy) > goal_half) d = std::min(d, std::fabs(hx - fx));
            const double range = std::hypot(out.wall.x_cm[i], out.wall.y_cm[i]);
            worst = std::max(worst, d / range);
            // A work row is ~0.8 deg: about 2.5% of range where the band is seen at a glancing angle.
            EXPECT_LT(d, 2.0 + 0.05 * range) << "pose " << c.x << " " << c.y << " " << c.deg << " column "
                                             << out.wall.col[i] << " at " << fx << " " << fy;
        }
    }
    std::printf("wall profile: worst distance off the walls %.3f of range\n", worst);
}
