// Synthetic camera frames (floor, wall, purple line band, cyan goal, orange ball, noise) with
// their ground truth, shared by the vision tests and the vision benchmark.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vision/image.hpp"

namespace synth {

struct Scene {
    float ball_x = 60, ball_y = 80, ball_r = 10;      // capture pixels
    bool ball = true;
    int goal_x0 = 90, goal_x1 = 140, goal_y0 = 20, goal_y1 = 55;
    bool goal = true;
    int line_y0 = 50, line_y1 = 57;                    // purple band rows
    bool line = true;
    int wall_bottom = 60;                              // wall above, floor below
    float gain = 1.0f;                                 // lighting
    float noise = 3.0f;                                // +- uniform noise, DN
};

inline std::uint8_t clamp8(float v) {
    return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : std::lround(v)));
}

// What the ground-truth owner of capture pixel (x, y) is: 0 none, 1 ball, 2 goal, 3 line.
inline int truth(const Scene& s, int x, int y) {
    const float dx = x - s.ball_x, dy = y - s.ball_y;
    if (s.ball && dx * dx + dy * dy <= s.ball_r * s.ball_r) return 1;
    if (s.goal && x >= s.goal_x0 && x <= s.goal_x1 && y >= s.goal_y0 && y <= s.goal_y1) return 2;
    if (s.line && y >= s.line_y0 && y <= s.line_y1) return 3;
    return 0;
}

template <int W, int H>
void render(const Scene& s, vision::Image<vision::Rgb8, W, H>& im, int w, int h, std::uint32_t seed) {
    im.set_size(w, h);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> n(-s.noise, s.noise);
    const float sx = w / 160.0f, sy = h / 120.0f;  // scenes are described at 160x120
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int t = truth(s, static_cast<int>(x / sx), static_cast<int>(y / sy));
            float r, g, b;
            if (t == 1) {
                // Shaded sphere: brighter towards the upper left.
                const float dx = (x / sx - s.ball_x) / s.ball_r, dy = (y / sy - s.ball_y) / s.ball_r;
                const float shade = 0.75f + 0.25f * (-dx - dy) * 0.7f;
                r = 240 * shade; g = 120 * shade; b = 20 * shade;
            } else if (t == 2) {
                r = 20; g = 170; b = 190;
            } else if (t == 3) {
                r = 130; g = 40; b = 150;
            } else if (y / sy < s.wall_bottom) {
                r = 200; g = 200; b = 190;
            } else {
                r = 95; g = 100; b = 85;
            }
            vision::Rgb8& p = im.at(x, y);
            p.r = clamp8(r * s.gain + n(rng));
            p.g = clamp8(g * s.gain + n(rng));
            p.b = clamp8(b * s.gain + n(rng));
        }
}

// A random but plausible scene.
inline Scene random_scene(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0, 1);
    Scene s;
    s.ball_r = 4 + 14 * u(rng);
    s.ball_x = 10 + 140 * u(rng);
    s.ball_y = 40 + 70 * u(rng);
    s.goal = u(rng) < 0.7f;
    s.goal_x0 = static_cast<int>(5 + 100 * u(rng));
    s.goal_x1 = s.goal_x0 + 10 + static_cast<int>(40 * u(rng));
    s.goal_y0 = static_cast<int>(10 + 20 * u(rng));
    s.goal_y1 = s.goal_y0 + 10 + static_cast<int>(25 * u(rng));
    s.line = u(rng) < 0.8f;
    s.line_y0 = static_cast<int>(30 + 40 * u(rng));
    s.line_y1 = s.line_y0 + 3 + static_cast<int>(8 * u(rng));
    s.wall_bottom = s.line_y1 + 3;
    s.gain = 0.7f + 0.5f * u(rng);
    s.noise = 1 + 4 * u(rng);
    return s;
}

}  // namespace synth
