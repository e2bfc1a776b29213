// Connected colour regions, CMVision style: run-length encoding of the class map, union-find
// over runs of adjacent rows (4-connectivity), one pass of statistics. Fixed capacities; what
// does not fit is dropped and counted, never grown.
#pragma once
#include <cstdint>

#include "vision/image.hpp"

namespace vision {

// A horizontal run of one class in one row; x1 inclusive.
struct Run {
    std::int16_t x0, x1, y;
    std::uint8_t cls;       // class index 0..7 (not the bit)
    std::int32_t parent;    // union-find; after find(): index of the region's first run
    std::int32_t region;    // index into regions, -1 when the region did not fit
};

struct Region {
    std::uint8_t cls = 0;          // class index
    std::int32_t area = 0;         // pixels
    std::int16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box, inclusive
    std::int32_t run_count = 0;
    std::int32_t first_run = 0;    // its runs are those with run.region == this index, in order
    // Raw sums (sum_x2 is twice the sum of x, so run sums stay integral).
    std::int64_t sum_x2 = 0, sum_y = 0, sum_xx = 0, sum_yy = 0, sum_xy = 0;
    // Filled by finish: centroid and second central moments per pixel (x right, y down).
    double cx = 0, cy = 0, mu20 = 0, mu02 = 0, mu11 = 0;
};

// A pixel's mask may carry several class bits; the run takes the lowest set bit (priority
// ball > goal > line > ...). 0 = no class.
inline int resolve_class_bit(std::uint8_t mask) {
    return mask == 0 ? -1 : __builtin_ctz(mask);
}

// The algorithm over caller-provided storage (so one code serves every capacity).
class RegionFinder {
public:
    RegionFinder(Run* runs, int run_capacity, std::int32_t* row_start, int max_rows,
                 Region* regions, int region_capacity)
        : runs_(runs), run_cap_(run_capacity), row_start_(row_start), max_rows_(max_rows),
          regions_(regions), region_cap_(region_capacity) {}

    // Encode, connect and measure. Returns false when the map has more rows than max_rows
    // (nothing found then).
    bool find(View<const std::uint8_t> class_map);

    // The stages, separately callable (find() = encode + connect + extract).
    bool encode(View<const std::uint8_t> class_map);
    void connect();
    void extract();

    int num_runs() const { return num_runs_; }
    const Run* runs() const { return runs_; }
    int num_regions() const { return num_regions_; }
    const Region* regions() const { return regions_; }
    // Runs of row y are [row_begin(y), row_begin(y + 1)).
    int row_begin(int y) const { return row_start_[y]; }
    int rows() const { return rows_; }
    std::uint32_t run_overflows() const { return run_overflows_; }
    std::uint32_t region_overflows() const { return region_overflows_; }

    // Largest region of class index cls with area >= min_area (ties: the earlier one), or -1.
    int largest(int cls, std::int32_t min_area) const;

private:
    int find_root(int i);

    Run* runs_;
    int run_cap_;
    std::int32_t* row_start_;
    int max_rows_;
    Region* regions_;
    int region_cap_;
    int num_runs_ = 0;
    int num_regions_ = 0;
    int rows_ = 0;
    std::uint32_t run_overflows_ = 0;
    std::uint32_t region_overflows_ = 0;
};

// Storage with compile-time capacities.
template <int MaxRuns, int MaxRegions, int MaxRows>
class StaticRegionFinder : public RegionFinder {
public:
    static constexpr int kMaxRuns = MaxRuns;
    static constexpr int kMaxRegions = MaxRegions;
    StaticRegionFinder()
        : RegionFinder(run_store_, MaxRuns, row_store_, MaxRows, region_store_, MaxRegions) {}
    StaticRegionFinder(const StaticRegionFinder&) = delete;
    StaticRegionFinder& operator=(const StaticRegionFinder&) = delete;

private:
    Run run_store_[MaxRuns];
    std::int32_t row_store_[MaxRows + 1];
    Region region_store_[MaxRegions];
};

}  // namespace vision
