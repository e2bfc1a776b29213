// Wall profile: runs -> per-column band extent -> table of located points (docs/vision.md).
#include "vision/wall_profile.hpp"

#include <cmath>
#include <limits>

namespace vision {

namespace {

// Columns sampled for a work width: all of them up to WallProfile::kCapacity, else every step-th.
int sample_step(int width) { return (width + WallProfile::kCapacity - 1) / WallProfile::kCapacity; }

}  // namespace

bool WallProfiler::locate_band(int x, int s, float& x_cm, float& y_cm) const {
    const float v = work_to_capture(0.5f * static_cast<float>(s), factor_);
    const FloorFix fix = locate(rays_, work_to_capture(static_cast<float>(x), factor_), v, line_height_cm_);
    if (!fix.hit) return false;
    const float b = fix.bearing_deg * 0.017453293f;
    x_cm = rays_.cam.mount_x_cm + fix.distance_cm * std::cos(b);
    y_cm = rays_.cam.mount_y_cm + fix.distance_cm * std::sin(b);
    return true;
}

void WallProfiler::configure(const CameraRays& rays, int resize_factor, float line_height_cm, int work_w,
                             int work_h) {
    rays_ = rays;
    factor_ = resize_factor;
    line_height_cm_ = line_height_cm;
    table_w_ = table_h_ = 0;
    if (work_w < 1 || work_h < 1 || work_w > kMaxWidth || work_h > kMaxHeight) return;
    const int step = sample_step(work_w);
    const float miss = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k * step < work_w; ++k)
        // A used band has top >= 1 and bottom <= H - 2.
        for (int s = 2; s <= 2 * work_h - 4; ++s) {
            Point& p = table_[k][s];
            if (!locate_band(k * step, s, p.x_cm, p.y_cm)) p.x_cm = miss;
        }
    table_w_ = work_w;
    table_h_ = work_h;
}

void WallProfiler::profile(const RegionFinder& rf, int line_class, std::int32_t min_area, int width,
                           int height, WallProfile& w) const {
    w.n = 0;
    if (width < 1 || height < 1 || width > kMaxWidth || height > kMaxHeight) return;
    // Top and bottom line pixel per column over every line region big enough to count. Runs
    // come in row order, so a column's first run gives its top and its last its bottom.
    std::int16_t top[kMaxWidth], bottom[kMaxWidth];
    for (int x = 0; x < width; ++x) top[x] = bottom[x] = -1;
    const Run* runs = rf.runs();
    const Region* regs = rf.regions();
    for (int i = 0; i < rf.num_runs(); ++i) {
        const Run& r = runs[i];
        if (r.cls != line_class || r.region < 0 || regs[r.region].area < min_area) continue;
        for (int x = r.x0; x <= r.x1; ++x) {
            if (top[x] < 0) top[x] = r.y;
            bottom[x] = r.y;
        }
    }
    const int step = sample_step(width);
    const bool table = width == table_w_ && height == table_h_;
    for (int k = 0, x = 0; x < width && w.n < WallProfile::kCapacity; ++k, x += step) {
        if (top[x] <= 0 || bottom[x] >= height - 1) continue;
        const int s = top[x] + bottom[x];
        float px, py;
        if (table) {
            const Point& p = table_[k][s];
            if (std::isnan(p.x_cm)) continue;
            px = p.x_cm;
            py = p.y_cm;
        } else if (!locate_band(x, s, px, py)) {
            continue;
        }
        w.col[w.n] = static_cast<std::int16_t>(x);
        w.x_cm[w.n] = px;
        w.y_cm[w.n] = py;
        ++w.n;
    }
}

}  // namespace vision
