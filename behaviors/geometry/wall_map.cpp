// Wall map: straight stretches of the band profile (split at corners), fitted as lines, merged in
// the odometry frame; the footprint's clearance to them.
#include "behaviors/geometry/wall_map.hpp"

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

// Square to the field within 15 deg: |cos| above this is parallel, below kSin15 perpendicular.
constexpr float kCos15 = 0.966f, kSin15 = 0.259f;
bool square(float cos_between) { return std::fabs(cos_between) > kCos15 || std::fabs(cos_between) < kSin15; }

}  // namespace

void WallMap::set_mouth(float x_cm, float y_cm, float nx, float ny, float half_width_cm) {
    mouth_ok_ = true;
    mouth_.x = x_cm;
    mouth_.y = y_cm;
    mouth_.nx = nx;
    mouth_.ny = ny;
    mouth_.half = half_width_cm;
}

void WallMap::set_goal_point(float x_cm, float y_cm, float half_width_cm, std::int64_t now_us) {
    goal_ok_ = true;
    goal_.x = x_cm;
    goal_.y = y_cm;
    goal_.half = half_width_cm;
    goal_seen_us_ = now_us;
}

void WallMap::reset() {
    nfixed_ = 0;
    mouth_ok_ = false;
    goal_ok_ = goal_placed_ = false;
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
    if (goal_ok_ && now_us - goal_seen_us_ > cfg.forget_us) goal_ok_ = false;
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
            // Neither half keeps the corner point nor the corner_trim points next to it: the
            // band's middle is off the floor line where the band turns the corner.
            stack[top++] = {s.i, at - 1 - cfg.corner_trim};
            stack[top++] = {at + 1 + cfg.corner_trim, s.j};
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

bool WallMap::corner_known() const {
    for (int i = 0; i < known(); ++i) {
        const WallLine& a = known_line(i);
        if (i < n_ && a.misfit) continue;
        for (int j = i + 1; j < known(); ++j) {
            const WallLine& b = known_line(j);
            if (j < n_ && b.misfit) continue;
            if (std::fabs(a.nx * b.nx + a.ny * b.ny) < 0.70710678f) return true;
        }
    }
    return false;
}

int WallMap::infer_field(float length_cm, float width_cm, float slack_cm, const Pose2f& robot) {
    nfixed_ = 0;
    goal_placed_ = false;
    for (int i = 0; i < n_; ++i) lines_[i].misfit = false;
    if (n_ == 0) return 0;
    // The reference: the wall whose square (parallel or perpendicular) walls have been seen
    // longest in all; walls off square to it are misfits once two walls agree on it.
    int ref = 0, ref_agree = 0;
    float ref_score = -1;
    for (int i = 0; i < n_; ++i) {
        float score = 0;
        int agree = 0;
        for (int j = 0; j < n_; ++j) {
            const float d = lines_[i].nx * lines_[j].nx + lines_[i].ny * lines_[j].ny;
            if (square(d)) {
                score += lines_[j].length_cm;
                ++agree;
            }
        }
        if (score > ref_score) {
            ref_score = score;
            ref = i;
            ref_agree = agree;
        }
    }
    const float rx = lines_[ref].nx, ry = lines_[ref].ny;
    if (ref_agree >= 2) {
        for (int i = 0; i < n_; ++i) {
            const float d = rx * lines_[i].nx + ry * lines_[i].ny;
            lines_[i].misfit = !square(d);
        }
    }
    if (length_cm <= 0 || width_cm <= 0) return 0;
    // Slots 0/1 face each other along r, slots 2/3 along t = r turned left.
    const float sx[4] = {rx, -rx, -ry, ry}, sy[4] = {ry, -ry, rx, -rx};
    int slot[4] = {-1, -1, -1, -1};
    for (int i = 0; i < n_; ++i) {
        if (lines_[i].misfit) continue;
        for (int k = 0; k < 4; ++k) {
            if (lines_[i].nx * sx[k] + lines_[i].ny * sy[k] < kCos15) continue;
            if (slot[k] < 0 || lines_[i].seen_us > lines_[slot[k]].seen_us) slot[k] = i;
        }
    }
    // Which axis is the long one (the end walls at its ends): 0 = along r, 1 = along t, -1
    // unknown. First from the distance of two opposite walls seen, then the mouth's wall, then
    // the robot too far from a wall for it to be a side wall.
    int long_axis = -1;
    for (int a = 0; a < 2; ++a) {
        const int i = slot[2 * a], j = slot[2 * a + 1];
        if (i < 0 || j < 0) continue;
        const float span = -(lines_[i].c + lines_[j].c);  // n_i . p >= c_i and n_i . p <= -c_j
        int says = -1;
        if (std::fabs(span - length_cm) < 15.0f) says = a;
        else if (std::fabs(span - width_cm) < 15.0f) says = 1 - a;
        if (says < 0 || (long_axis >= 0 && says != long_axis)) return 0;  // not the field: infer nothing
        long_axis = says;
    }
    bool mouth_fits = false;
    if (mouth_ok_) {
        for (int k = 0; k < 4; ++k) {
            if (mouth_.nx * sx[k] + mouth_.ny * sy[k] <= kCos15) continue;
            if (long_axis < 0) long_axis = k / 2;
            mouth_fits = long_axis == k / 2;
        }
    }
    // The goal point (no mouth): which seen walls it places, and the slot of the goal's end.
    const int goal_end = mouth_ok_ ? -1 : goal_slot(slot, sx, sy, length_cm, width_cm, robot, long_axis);
    for (int k = 0; k < 4 && long_axis < 0; ++k) {
        if (slot[k] < 0) continue;
        const WallLine& L = lines_[slot[k]];
        if (L.nx * robot.x_cm + L.ny * robot.y_cm - L.c > width_cm - 10.0f) long_axis = k / 2;
    }
    if (long_axis < 0) return 0;
    if (goal_end >= 0 && long_axis == goal_end / 2) {
        goal_placed_ = true;
        goal_.nx = sx[goal_end];
        goal_.ny = sy[goal_end];
    }
    for (int k = 0; k < 4; ++k) {
        if (slot[k] >= 0) continue;
        const int opp = k ^ 1;
        const float span = k / 2 == long_axis ? length_cm : width_cm;
        WallLine w;
        if (slot[opp] >= 0) {
            const WallLine& o = lines_[slot[opp]];
            w.nx = -o.nx;
            w.ny = -o.ny;
            w.c = -(o.c + span) - slack_cm;
        } else if (k / 2 != long_axis && (mouth_fits || goal_end >= 0)) {
            // A side wall: half the width from the mouth (or the goal), square to its wall.
            const float m = mouth_fits ? sx[k] * mouth_.x + sy[k] * mouth_.y : sx[k] * goal_.x + sy[k] * goal_.y;
            w.nx = sx[k];
            w.ny = sy[k];
            w.c = m - 0.5f * width_cm - slack_cm;
        } else if (goal_end >= 0 && k == (goal_end ^ 1)) {
            // The end wall facing the goal: the length from the goal's wall through the goal point.
            w.nx = sx[k];
            w.ny = sy[k];
            w.c = -(sx[goal_end] * goal_.x + sy[goal_end] * goal_.y + length_cm) - slack_cm;
        } else {
            continue;
        }
        // The robot must be inside it.
        if (w.nx * robot.x_cm + w.ny * robot.y_cm - w.c < 10.0f) continue;
        w.length_cm = 0;
        w.seen_us = -1;
        fixed_[nfixed_++] = w;
    }
    return nfixed_;
}

int WallMap::goal_slot(const int* slot, const float* sx, const float* sy, float length_cm, float width_cm,
                       const Pose2f& robot, int& long_axis) const {
    if (!goal_ok_) return -1;
    // Each seen wall (the four slots) the goal point is on (0), half the width from (a side
    // wall) or the length from (the end facing it); any other distance: the point does not
    // fit the walls (a stale point or a bad range), so it places nothing.
    constexpr float kTol = 25.0f;
    int axis = -1, end = -1;
    for (int k = 0; k < 4; ++k) {
        if (slot[k] < 0) continue;
        const WallLine& L = lines_[slot[k]];
        const float d = L.nx * goal_.x + L.ny * goal_.y - L.c;
        int a = -1, e = -1;
        if (std::fabs(d) < kTol) {
            a = k / 2;
            e = k;
        } else if (std::fabs(d - length_cm) < kTol) {
            a = k / 2;
            e = k ^ 1;
        } else if (std::fabs(d - 0.5f * width_cm) < kTol) {
            // A side wall: the goal's end is the one of the other axis facing the robot from the goal.
            a = 1 - k / 2;
            e = sx[2 * a] * (robot.x_cm - goal_.x) + sy[2 * a] * (robot.y_cm - goal_.y) > 0 ? 2 * a : 2 * a + 1;
        } else {
            return -1;
        }
        if ((axis >= 0 && a != axis) || (end >= 0 && e != end)) return -1;
        axis = a;
        end = e;
    }
    if (end < 0 || (long_axis >= 0 && axis != long_axis)) return -1;
    long_axis = axis;
    return end;
}

int WallMap::ray_hit(float ox, float oy, float dx, float dy, float& t_cm) const {
    int best = -1;
    for (int i = 0; i < n_; ++i) {
        const WallLine& L = lines_[i];
        if (L.misfit) continue;
        const float nd = L.nx * dx + L.ny * dy;
        if (nd > -1e-3f) continue;  // parallel, or going away from it
        const float t = (L.c - L.nx * ox - L.ny * oy) / nd;
        if (t < 0) continue;
        if (best < 0 || t < t_cm) {
            best = i;
            t_cm = t;
        }
    }
    return best;
}

float WallMap::clearance(const Pose2f& pose, const Footprint& fp, unsigned mask) const {
    const float cs = std::cos(pose.th_rad), sn = std::sin(pose.th_rad);
    float best = 1e9f;
    // The goal mouth, or where it is not known the goal point that placed the field.
    const Opening* mo = mouth_ok_ ? &mouth_ : goal_placed_ ? &goal_ : nullptr;
    for (int i = 0; i < n_ + nfixed_; ++i) {
        const WallLine& L = i < n_ ? lines_[i] : fixed_[i - n_];
        // The mouth's stretch of this wall, if the mouth is on it.
        float mouth_lo = 0, mouth_hi = 0;
        if (mo && L.nx * mo->nx + L.ny * mo->ny > kCos15 && std::fabs(L.nx * mo->x + L.ny * mo->y - L.c) < 15.0f) {
            const float along = -L.ny * mo->x + L.nx * mo->y;
            mouth_lo = along - mo->half;
            mouth_hi = along + mo->half;
        }
        for (int k = 0; k < Footprint::kPoints; ++k) {
            if (!(mask >> k & 1u)) continue;
            const float px = pose.x_cm + cs * fp.x_cm[k] - sn * fp.y_cm[k];
            const float py = pose.y_cm + sn * fp.x_cm[k] + cs * fp.y_cm[k];
            const float d = L.nx * px + L.ny * py - L.c;
            if (d >= best) continue;
            if (mouth_hi > mouth_lo && fp.through_mouth[k]) {
                const float along = -L.ny * px + L.nx * py;
                if (along > mouth_lo && along < mouth_hi) continue;
            }
            best = d;
        }
    }
    return best;
}

}  // namespace behaviors
