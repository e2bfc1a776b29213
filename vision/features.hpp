// The ten HALCON region features of one region (the avoid tree's inputs), computed from its runs
// in fixed scratch storage: contour (8-connected border following), convex hull (Pick's count),
// exact Euclidean distance transform (Meijster) for the inner circle.
#pragma once
#include <cstdint>

#include "vision/percept.hpp"
#include "vision/regions.hpp"

namespace vision {

struct Pt16 {
    std::int16_t x, y;
};

// Intermediate figures, for tests and tools.
struct FeatureDetail {
    std::int32_t area = 0;
    std::int32_t num_runs = 0;
    std::int32_t contour_points = 0;
    std::int32_t hull_px = 0;          // pixels whose centres lie in the convex hull (incl. edge)
    std::int32_t edt_max_sq = 0;       // squared distance of the inner-circle centre to background
    bool overflow = false;             // region larger than the scratch: features not computed
};

// Caller-provided scratch; capacities are for the region's bounding box.
struct FeatureScratch {
    std::uint8_t* mask;       // (max_w + 2) * (max_h + 2)
    std::int32_t* g;          // (max_w + 2) * (max_h + 2)
    std::int32_t* s;          // max_w + 2
    std::int32_t* t;          // max_w + 2
    std::int32_t* row_bound;  // max_h + 2
    Pt16* contour;            // contour_cap
    Pt16* hull;               // 2 * max_h + 2
    double* radius;           // radius_cap: contour points' distances to the centroid
    int max_w, max_h, contour_cap, radius_cap;
};

template <int MaxW, int MaxH>
struct StaticFeatureScratch {
    static constexpr int kPadW = MaxW + 2, kPadH = MaxH + 2;
    static constexpr int kContourCap = 4 * kPadW * kPadH;
    // Contours up to four times the box's perimeter keep their distances for roundness's
    // second pass; longer (ragged) ones compute them again.
    static constexpr int kRadiusCap = 8 * (kPadW + kPadH);
    std::uint8_t mask[kPadW * kPadH];
    std::int32_t g[kPadW * kPadH];
    std::int32_t s[kPadW];
    std::int32_t t[kPadW];
    std::int32_t row_bound[kPadH];
    Pt16 contour[kContourCap];
    Pt16 hull[2 * MaxH + 2];
    double radius[kRadiusCap];
    FeatureScratch scratch() {
        return FeatureScratch{mask, g, s, t, row_bound, contour, hull, radius, MaxW, MaxH, kContourCap, kRadiusCap};
    }
};

// Features of region index `region` of rf. false (out zeroed, detail->overflow set) when the
// region's box exceeds the scratch or its contour the contour capacity.
bool region_features(const RegionFinder& rf, int region, const FeatureScratch& s, LineFeatures& out,
                     FeatureDetail* detail = nullptr);

}  // namespace vision
