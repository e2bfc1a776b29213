// The wall band's floor profile (Percept::wall) from the line regions' runs: per sampled column
// the middle of the band's top and bottom line pixel, located on the plane of the line's height.
#pragma once
#include <cstdint>

#include "vision/geometry.hpp"
#include "vision/percept.hpp"
#include "vision/regions.hpp"

namespace vision {

class WallProfiler {
public:
    static constexpr int kMaxWidth = 160;   // work image capacity (as the pipeline's)
    static constexpr int kMaxHeight = 120;
    static constexpr int kSums = 2 * kMaxHeight - 1;  // top + bottom row: 0 .. 2 (H - 1)

    // Locates, once, every (sampled column, top + bottom row) a work image of work_w x work_h
    // can ask for (80 x 117 points at 80x60), so profile() looks each column's point up
    // instead of tracing a ray: the same floats either way. Other sizes are located per frame.
    void configure(const CameraRays& rays, int resize_factor, float line_height_cm, int work_w, int work_h);

    // One pass over the runs for every column's top and bottom pixel of a line region of at
    // least min_area pixels, then one look-up per sampled column. Columns whose band touches
    // the top or bottom border, or whose ray misses the plane, are left out.
    void profile(const RegionFinder& rf, int line_class, std::int32_t min_area, int width, int height,
                 WallProfile& out) const;

    // The point one column's band gives (what the table holds): false when the ray misses.
    bool locate_band(int x, int top_plus_bottom, float& x_cm, float& y_cm) const;

private:
    struct Point {
        float x_cm, y_cm;  // NaN x_cm: the ray does not reach the plane
    };
    CameraRays rays_{};
    int factor_ = 1;
    float line_height_cm_ = 0;
    int table_w_ = 0, table_h_ = 0;  // the work size the table was built for
    Point table_[WallProfile::kCapacity][kSums] = {};
};

}  // namespace vision
