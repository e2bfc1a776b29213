// What the simulated camera's tests share (test_camera_*.cpp): the camera with every sensor
// effect off, and the area and centroid of one label in a label image.
#pragma once
#include <cstdint>

#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "vision/classifier.hpp"

namespace sim_camera_test {
using hal::CameraFrame;
using hal::sim::CameraSimConfig;
using hal::sim::LabelImage;
using hal::sim::Pose2;
using hal::sim::SceneState;
using hal::sim::SimCamera;
using hal::sim::World;
using hal::sim::WorldConfig;

inline CameraSimConfig clean() {
    CameraSimConfig c;
    c.noise = c.gain_drift = c.vignetting = c.yuyv_chroma = c.motion_blur = false;
    return c;
}

struct Blob {
    double area = 0, cx = 0, cy = 0;
};

inline Blob blob(const LabelImage& l, std::uint8_t bit) {
    Blob b;
    for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x)
            if (l.at(x, y) & bit) {
                b.area += 1;
                b.cx += x + 0.5;
                b.cy += y + 0.5;
            }
    if (b.area > 0) {
        b.cx /= b.area;
        b.cy /= b.area;
    }
    return b;
}

}  // namespace sim_camera_test
