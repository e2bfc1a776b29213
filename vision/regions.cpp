// Run-length encoding, union-find and region statistics (CMVision's scheme, 4-connected).
#include "vision/regions.hpp"

#include <cstring>

namespace vision {

namespace {

// Class index of a mask, as a table: the encoder's inner loop is then one load.
struct ResolveTable {
    std::int8_t c[256];
    ResolveTable() {
        for (int m = 0; m < 256; ++m) c[m] = static_cast<std::int8_t>(resolve_class_bit(static_cast<std::uint8_t>(m)));
    }
};
const ResolveTable kResolve;

// Sum of x^2 for x = 0..n (n >= -1).
inline std::int64_t sum_sq(std::int64_t n) { return n * (n + 1) * (2 * n + 1) / 6; }

}  // namespace

bool RegionFinder::find(View<const std::uint8_t> class_map) {
    if (!encode(class_map)) return false;
    connect();
    extract();
    return true;
}

bool RegionFinder::encode(View<const std::uint8_t> map) {
    num_runs_ = 0;
    num_regions_ = 0;
    run_overflows_ = 0;
    region_overflows_ = 0;
    rows_ = 0;
    if (map.height > max_rows_) return false;
    rows_ = map.height;
    int n = 0;
    for (int y = 0; y < map.height; ++y) {
        row_start_[y] = n;
        const std::uint8_t* p = map.row(y);
        int x = 0;
        const int w = map.width;
        while (x < w) {
            // Most of a frame is background: step over eight empty pixels at a time.
            while (x + 8 <= w) {
                std::uint64_t word;
                std::memcpy(&word, p + x, 8);
                if (word != 0) break;
                x += 8;
            }
            while (x < w && p[x] == 0) ++x;
            if (x == w) break;
            const int c = kResolve.c[p[x]];
            int e = x + 1;
            while (e < w && kResolve.c[p[e]] == c) ++e;
            if (c >= 0) {
                if (n < run_cap_) {
                    Run& r = runs_[n];
                    r.x0 = static_cast<std::int16_t>(x);
                    r.x1 = static_cast<std::int16_t>(e - 1);
                    r.y = static_cast<std::int16_t>(y);
                    r.cls = static_cast<std::uint8_t>(c);
                    r.parent = n;
                    r.region = -1;
                    ++n;
                } else {
                    ++run_overflows_;
                }
            }
            x = e;
        }
    }
    row_start_[map.height] = n;
    num_runs_ = n;
    return true;
}

int RegionFinder::find_root(int i) {
    while (runs_[i].parent != i) {
        runs_[i].parent = runs_[runs_[i].parent].parent;  // path halving
        i = runs_[i].parent;
    }
    return i;
}

void RegionFinder::connect() {
    for (int y = 1; y < rows_; ++y) {
        int a = row_start_[y - 1];
        const int a_end = row_start_[y];
        int b = a_end;
        const int b_end = row_start_[y + 1];
        while (a < a_end && b < b_end) {
            const Run& ra = runs_[a];
            const Run& rb = runs_[b];
            // 4-connectivity: the runs share at least one column.
            if (ra.cls == rb.cls && ra.x1 >= rb.x0 && rb.x1 >= ra.x0) {
                const int pa = find_root(a);
                const int pb = find_root(b);
                // The larger index goes under the smaller, so parent <= index always holds.
                if (pa < pb) {
                    runs_[pb].parent = pa;
                } else if (pb < pa) {
                    runs_[pa].parent = pb;
                }
            }
            if (ra.x1 < rb.x1) {
                ++a;
            } else if (rb.x1 < ra.x1) {
                ++b;
            } else {
                ++a;
                ++b;
            }
        }
    }
    // parent <= index, so one forward pass leaves every run pointing at its root.
    for (int i = 0; i < num_runs_; ++i) runs_[i].parent = runs_[runs_[i].parent].parent;
}

void RegionFinder::extract() {
    int nreg = 0;
    for (int i = 0; i < num_runs_; ++i) {
        Run& r = runs_[i];
        int id;
        if (r.parent == i) {
            if (nreg == region_cap_) {
                ++region_overflows_;
                r.region = -1;
                continue;
            }
            id = nreg++;
            Region& g = regions_[id];
            g = Region{};
            g.cls = r.cls;
            g.x0 = r.x0;
            g.x1 = r.x1;
            g.y0 = r.y;
            g.y1 = r.y;
            g.first_run = i;
        } else {
            id = runs_[r.parent].region;
            if (id < 0) {
                r.region = -1;
                continue;
            }
        }
        r.region = id;
        Region& g = regions_[id];
        const std::int64_t w = r.x1 - r.x0 + 1;
        const std::int64_t y = r.y;
        const std::int64_t sx2 = w * (r.x0 + r.x1);
        g.area += static_cast<std::int32_t>(w);
        g.run_count += 1;
        if (r.x0 < g.x0) g.x0 = r.x0;
        if (r.x1 > g.x1) g.x1 = r.x1;
        g.y1 = r.y;  // runs come in row order
        g.sum_x2 += sx2;
        g.sum_y += w * y;
        g.sum_xx += sum_sq(r.x1) - sum_sq(r.x0 - 1);
        g.sum_yy += w * y * y;
        g.sum_xy += y * sx2;
    }
    num_regions_ = nreg;
    for (int k = 0; k < nreg; ++k) {
        Region& g = regions_[k];
        const double a = g.area;
        g.cx = static_cast<double>(g.sum_x2) / (2.0 * a);
        g.cy = static_cast<double>(g.sum_y) / a;
        g.mu20 = static_cast<double>(g.sum_xx) / a - g.cx * g.cx;
        g.mu02 = static_cast<double>(g.sum_yy) / a - g.cy * g.cy;
        g.mu11 = static_cast<double>(g.sum_xy) / (2.0 * a) - g.cx * g.cy;
    }
}

int RegionFinder::largest(int cls, std::int32_t min_area) const {
    int best = -1;
    std::int32_t best_area = 0;
    for (int k = 0; k < num_regions_; ++k) {
        const Region& g = regions_[k];
        if (g.cls != cls || g.area < min_area) continue;
        if (best < 0 || g.area > best_area) {
            best = k;
            best_area = g.area;
        }
    }
    return best;
}

}  // namespace vision
