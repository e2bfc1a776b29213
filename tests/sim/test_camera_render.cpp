// Simulated camera, what it renders: a ball against an independent pinhole projection (on and
// off the optical axis, held in the pocket), labels against the rendered colours, the half-ray
// render against the full one, label downsampling, and a camera of another size refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hal/sim/rng.hpp"
#include "tests/sim/camera_util.hpp"

using namespace sim_camera_test;

namespace {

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
