// Ray-cast renderer of the simulated field for one camera model: per-pixel rays are precomputed
// at start-up, so a frame costs a handful of multiply-adds per pixel and no allocation.
#pragma once
#include <cstdint>
#include <vector>

#include "hal/sim/config.hpp"
#include "hal/sim/world.hpp"
#include "vision/image.hpp"

namespace hal::sim {

// Ground truth per capture pixel: vision::kBall / kGoal / kLine bits (0 = none of them).
using LabelImage = vision::Image<std::uint8_t, vision::kCaptureWidth, vision::kCaptureHeight>;
constexpr int kCapturePixels = vision::kCaptureWidth * vision::kCaptureHeight;

// Linear light per pixel and channel, before gain, vignetting, gamma and noise.
struct Radiance {
    std::vector<float> r, g, b;   // kCapturePixels each, sized once
    Radiance() : r(kCapturePixels), g(kCapturePixels), b(kCapturePixels) {}
};

class Renderer {
public:
    Renderer(const WorldConfig& world, const CameraSimConfig& cam);

    // Renders the instant s into grid_width() x grid_height() radiance values (the capture size,
    // or half of it with render_scale 2); labels (full capture size) may be null.
    void render(const SceneState& s, Radiance& out, LabelImage* labels) const;

    // Continuous pixel coordinates (pixel (u, v) spans [u, u+1) x [v, v+1)) of a field point;
    // false when it is behind the lens.
    bool project(const SceneState& s, double x_cm, double y_cm, double z_cm, double& u,
                 double& v) const;
    double focal_px() const { return f_; }
    int scale() const { return scale_; }
    int grid_width() const { return vision::kCaptureWidth / scale_; }
    int grid_height() const { return vision::kCaptureHeight / scale_; }

private:
    void lens_world(const SceneState& s, float& lx, float& ly) const;
    // Field point -> camera coordinates (X right, Y down, Z forward), cm.
    void to_camera(const SceneState& s, double x, double y, double z, double& X, double& Y,
                   double& Z) const;
    WorldConfig w_;
    CameraSimConfig cam_;
    double f_ = 0, cx_ = 0, cy_ = 0;
    int scale_ = 1;
    // Per pixel, robot frame: horizontal unit direction (a, b), rise per horizontal cm k, and the
    // horizontal distance at which the ray meets the floor (huge when it never does).
    std::vector<float> a_, b_, k_, s_floor_;
    std::vector<float> floor_x_, floor_y_;  // floor point relative to the lens, robot frame
    std::vector<float> inv_a_;              // 1 / (1 + k^2): the ray's squared length inverted
    // Floor light times carpet texture on a 2 cm grid (field plus goal box).
    std::vector<float> floor_light_;
    int map_nx_ = 0, map_ny_ = 0;
    float floor_alb_[3], wall_alb_[3], line_alb_[3], goal_alb_[3], ball_alb_[3], sky_alb_[3];
};

// sRGB 0-255 <-> linear 0-1.
float srgb_to_linear(std::uint8_t v);

}  // namespace hal::sim
