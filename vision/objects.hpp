// Objects from the region list: per class the largest region over its minimum area, located on
// the floor (ball, goal, wall line) -> the Percept's observations. The "geometry" stage.
#pragma once
#include "vision/geometry.hpp"
#include "vision/percept.hpp"
#include "vision/regions.hpp"
#include "vision/vision_config.hpp"

namespace vision {

// Region indices of the chosen objects, -1 where none is over its class's minimum area.
struct ObjectRegions {
    int ball = -1, goal = -1, line = -1;
};

// Fills out.ball, out.goal, out.line (seen, area, centroid, box, bearing, distance) from the
// regions of a map_height-row work image; rays = CameraRays(cfg.camera).
ObjectRegions observe_objects(const RegionFinder& rf, const VisionConfig& cfg, const CameraRays& rays,
                              int map_height, Percept& out);

}  // namespace vision
