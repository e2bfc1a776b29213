// What vision tells the behaviours each cycle: ball, goal and wall-line observations.
#pragma once
#include <cstdint>

namespace vision {

// A detected ball or goal, in the 80x60 work image and on the floor relative to the robot.
struct ObjectObservation {
    bool seen = false;
    std::int32_t area_px = 0;          // pixels of the region in the work image
    float cx = 0, cy = 0;              // centroid, pixels (x right, y down)
    std::int16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box, inclusive
    float bearing_deg = 0;             // + = to the robot's left (counter-clockwise)
    float distance_cm = 0;             // floor distance from the camera's foot point
    bool range_ok = false;             // distance_cm valid (the pixel's ray meets the plane)
};

// The ten HALCON region features of the wall-line region that the avoid tree reads
// (thesis Figure 4.1 attribute names in comments).
struct LineFeatures {
    float roundness = 0;     // dRoundness
    float compactness = 0;   // dCompactness
    float convexity = 0;     // dConvexity
    float phi = 0;           // dPhi (orientation, rad, -pi <= phi < pi)
    float cont_length = 0;   // dContLength
    float mean_length = 0;   // dMeanLength (mean run length)
    float sr_row2 = 0;       // dsrRow21 (smallest_rectangle1 Row2)
    float sr_col2 = 0;       // dsrColumn21 (smallest_rectangle1 Column2)
    float ic_row = 0;        // dicRow (inner_circle row)
    float ic_col = 0;        // dicColumn (inner_circle column)
    float ic_radius = 0;     // inner_circle radius (not used by the thesis tree)
};

// Where the wall band is on the floor, column by column: for each sampled image column that the
// wall-line region(s) cross, the band's centre (middle of its top and bottom pixel in that
// column) located on the plane at the band's height, as a point in the robot frame (x forward,
// y left, cm, origin at the centre of rotation). Ordered by column, left to right. A column
// whose band touches the image's top or bottom border is left out (its middle is not the band's).
struct WallProfile {
    static constexpr int kCapacity = 80;  // one sample per work column at the default 80 x 60
    std::int16_t n = 0;
    std::int16_t col[kCapacity] = {};     // work-image column of each sample
    float x_cm[kCapacity] = {};
    float y_cm[kCapacity] = {};
};

struct Percept {
    std::int64_t t_us = 0;   // capture time of the frame this was computed from
    ObjectObservation ball;
    ObjectObservation goal;
    bool line_seen = false;
    ObjectObservation line;
    LineFeatures line_features;
    WallProfile wall;
    std::uint32_t run_overflows = 0;     // runs dropped this frame (capacity reached)
    std::uint32_t region_overflows = 0;  // regions dropped this frame (capacity reached)
};

}  // namespace vision
