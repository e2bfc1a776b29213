// Helpers for the wall map and safety filter tests: band profiles along straight segments and a
// footprint that is one point.
#pragma once
#include <cstdint>

#include "behaviors/geometry/wall_map.hpp"
#include "vision/percept.hpp"

// Profile points along the segment (x0, y0) -> (x1, y1), robot frame, n of them.
inline void add_segment(vision::WallProfile& w, float x0, float y0, float x1, float y1, int n) {
    for (int i = 0; i < n && w.n < vision::WallProfile::kCapacity; ++i) {
        const float t = n > 1 ? static_cast<float>(i) / static_cast<float>(n - 1) : 0.0f;
        w.col[w.n] = static_cast<std::int16_t>(w.n);
        w.x_cm[w.n] = x0 + (x1 - x0) * t;
        w.y_cm[w.n] = y0 + (y1 - y0) * t;
        ++w.n;
    }
}

// One point as the whole footprint: WallMap::clearance() then is that point's clearance.
inline behaviors::Footprint point_at(float x, float y) {
    behaviors::Footprint f;
    for (int k = 0; k < behaviors::Footprint::kPoints; ++k) {
        f.x_cm[k] = x;
        f.y_cm[k] = y;
    }
    return f;
}
