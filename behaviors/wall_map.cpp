// Wall map: straight stretches of the band profile (split at corners), fitted as lines, merged in
// the odometry frame; the footprint's clearance to them.
#include "behaviors/wall_map.hpp"

#include <cmath>

namespace behaviors {

namespace {

struct Fit {
    float nx, ny, c;  // robot frame, oriented so the robot (origin) has positive clearance
    float length_cm;
    float rms_cm;
};

// Total least squares over points [i, j].
Fit fit_line(const float* x, const float* y, int i, int j) {
    const int n = j - i + 1;
    double mx = 0, my = 0;
    for (int k = i; k <= j; ++k) {
        mx += x[k];
        my += y[k];
    }
    mx /= n;
    my /= n;
    double sxx = 0, syy = 0, sxy = 0;
    for (int k = i; k <= j; ++k) {
        const double dx = x[k] - mx, dy = y[k] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    sxx /= n;
    syy /= n;
    sxy /= n;
    const double dir = 0.5 * std::atan2(2 * sxy, sxx - syy);  // along the line
    const double half = 0.5 * (sxx - syy);
    const double lambda_min = 0.5 * (sxx + syy) - std::sqrt(half * half + sxy * sxy);
    Fit f;
    f.nx = static_cast<float>(-std::sin(dir));
    f.ny = static_cast<float>(std::cos(dir));
    f.c = static_cast<float>(f.nx * mx + f.ny * my);
    if (f.c > 0) {  // the robot (origin) on the positive side
        f.nx = -f.nx;
        f.ny = -f.ny;
        f.c = -f.c;
    }
    f.length_cm = static_cast<float>(std::hypot(x[j] - x[i], y[j] - y[i]));
    f.rms_cm = static_cast<float>(std::sqrt(lambda_min > 0 ? lambda_min : 0));
    return f;
}

// Largest distance of points (i, j) from the chord i-j, and where.
float chord_deviation(const float* x, const float* y, int i, int j, int& at) {
    const float dx = x[j] - x[i], dy = y[j] - y[i];
    const float len = std::hypot(dx, dy);
    float best = 0;
    at = i;
    for (int k = i + 1; k < j; ++k) {
        const float d = len > 1e-3f ? std::fabs((x[k] - x[i]) * dy - (y[k] - y[i]) * dx) / len
                                    : std::hypot(x[k] - x[i], y[k] - y[i]);
        if (d > best) {
            best = d;
            at = k;
        }
    }
    return best;
}

}  // namespace

void WallMap::reset() {
    n_ = 0;
    last_fits_ = 0;
    overflows_ = 0;
}

void WallMap::update(const vision::WallProfile& w, const Pose2f& pose, std::int64_t now_us, const WallMapConfig& cfg) {
    // Forget walls not seen for a long time (odometry drifts).
    int kept = 0;
    for (int i = 0; i < n_; ++i)
        if (now_us - lines_[i].seen_us <= cfg.forget_us) lines_[kept++] = lines_[i];
    n_ = kept;
    last_fits_ = 0;

    // The profile's points in range, in column order.
    float x[vision::WallProfile::kCapacity], y[vision::WallProfile::kCapacity];
    int m = 0;
    for (int i = 0; i < w.n; ++i) {
        if (std::hypot(w.x_cm[i], w.y_cm[i]) > cfg.max_range_cm) continue;
        x[m] = w.x_cm[i];
        y[m] = w.y_cm[i];
        ++m;
    }
    if (m < cfg.min_points) return;

    // Split at corners: a stretch whose points stray from its chord is cut at the farthest one.
    struct Span {
        int i, j;
    };
    Span stack[vision::WallProfile::kCapacity];
    int top = 0;
    stack[top++] = {0, m - 1};
    Fit fits[kMaxFits];
    int nfits = 0;
    while (top > 0) {
        const Span s = stack[--top];
        if (s.j - s.i + 1 < cfg.min_points) continue;
        int at = s.i;
        if (chord_deviation(x, y, s.i, s.j, at) > cfg.split_tol_cm && at > s.i && at < s.j &&
            top + 2 <= vision::WallProfile::kCapacity) {
            // Both halves keep the corner point; each is at most one point shorter than its span.
            stack[top++] = {s.i, at};
            stack[top++] = {at, s.j};
            continue;
        }
        const Fit f = fit_line(x, y, s.i, s.j);
        if (f.length_cm < cfg.min_length_cm || f.rms_cm > cfg.max_rms_cm) continue;
        if (nfits < kMaxFits) fits[nfits++] = f;
    }
    last_fits_ = nfits;

    // Into the odometry frame; merge or add.
    const float cs = std::cos(pose.th_rad), sn = std::sin(pose.th_rad);
    const float cos_merge = std::cos(cfg.merge_deg * 0.017453293f);
    for (int k = 0; k < nfits; ++k) {
        WallLine L;
        L.nx = cs * fits[k].nx - sn * fits[k].ny;
        L.ny = sn * fits[k].nx + cs * fits[k].ny;
        L.c = fits[k].c + L.nx * pose.x_cm + L.ny * pose.y_cm;
        L.length_cm = fits[k].length_cm;
        L.seen_us = now_us;
        const float d_new = L.nx * pose.x_cm + L.ny * pose.y_cm - L.c;
        int match = -1;
        for (int i = 0; i < n_ && match < 0; ++i) {
            const WallLine& o = lines_[i];
            const float d_old = o.nx * pose.x_cm + o.ny * pose.y_cm - o.c;
            if (L.nx * o.nx + L.ny * o.ny >= cos_merge && std::fabs(d_new - d_old) <= cfg.merge_cm) match = i;
        }
        if (match >= 0) {
            if (lines_[match].length_cm > L.length_cm) L.length_cm = lines_[match].length_cm;
            lines_[match] = L;
        } else if (n_ < kCapacity) {
            lines_[n_++] = L;
        } else {
            int oldest = 0;
            for (int i = 1; i < n_; ++i)
                if (lines_[i].seen_us < lines_[oldest].seen_us) oldest = i;
            lines_[oldest] = L;
            ++overflows_;
        }
    }
}

float WallMap::clearance(const Pose2f& pose, const Footprint& fp, unsigned mask) const {
    const float cs = std::cos(pose.th_rad), sn = std::sin(pose.th_rad);
    float best = 1e9f;
    for (int i = 0; i < n_; ++i) {
        const WallLine& L = lines_[i];
        for (int k = 0; k < Footprint::kPoints; ++k) {
            if (!(mask >> k & 1u)) continue;
            const float px = pose.x_cm + cs * fp.x_cm[k] - sn * fp.y_cm[k];
            const float py = pose.y_cm + sn * fp.x_cm[k] + cs * fp.y_cm[k];
            const float d = L.nx * px + L.ny * py - L.c;
            if (d < best) best = d;
        }
    }
    return best;
}

}  // namespace behaviors
