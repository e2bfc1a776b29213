// HALCON-style region features from runs, one function per feature (or group that shares its
// input): raster, convex hull, contour, orientation + roundness, inner circle. Definitions and
// the choices made where HALCON's documentation is not explicit are in docs/vision.md
// ("Region features").
#include "vision/features.hpp"

#include <cmath>

namespace vision {

namespace {

constexpr double kPi = 3.14159265358979323846;

// 8 neighbours counter-clockwise as seen on screen (y down): E, NE, N, NW, W, SW, S, SE.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, -1, -1, -1, 0, 1, 1, 1};

inline int gcd(int a, int b) {
    a = a < 0 ? -a : a;
    b = b < 0 ? -b : b;
    while (b) {
        const int t = a % b;
        a = b;
        b = t;
    }
    return a;
}

inline std::int64_t cross(Pt16 o, Pt16 a, Pt16 b) {
    return static_cast<std::int64_t>(a.x - o.x) * (b.y - o.y) -
           static_cast<std::int64_t>(a.y - o.y) * (b.x - o.x);
}

inline int floor_div(int a, int b) {  // b > 0
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

inline Pt16 pt(int x, int y) { return Pt16{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)}; }

// The region's box padded by one background pixel on every side; mask(x, y) = s.mask[y * pw + x].
struct Box {
    int x0, y0;  // image position of the padded box's pixel (1, 1)
    int pw, ph;
};

// Rasterises the region's runs into s.mask and counts area and runs. Per row it notes the
// leftmost and rightmost pixel in s.hull, sorted by (y, x): the convex hull's input. Returns
// how many points that is.
int rasterise(const RegionFinder& rf, int region, const FeatureScratch& s, const Box& b, FeatureDetail& d) {
    for (int i = 0; i < b.pw * b.ph; ++i) s.mask[i] = 0;
    const Region& g = rf.regions()[region];
    const Run* runs = rf.runs();
    Pt16* hp = s.hull;
    int n = 0;
    int row_lo = 0, row_hi = 0, cur_row = -1;
    auto row_done = [&] {
        hp[n++] = pt(row_lo, cur_row);
        if (row_hi != row_lo) hp[n++] = pt(row_hi, cur_row);
    };
    for (int i = g.first_run; i < rf.num_runs() && runs[i].y <= g.y1; ++i) {
        const Run& r = runs[i];
        if (r.region != region) continue;
        d.num_runs++;
        d.area += r.x1 - r.x0 + 1;
        std::uint8_t* m = s.mask + (r.y - b.y0 + 1) * b.pw + 1 - b.x0;
        for (int x = r.x0; x <= r.x1; ++x) m[x] = 1;
        if (r.y != cur_row) {
            if (cur_row >= 0) row_done();
            cur_row = r.y;
            row_lo = r.x0;
            row_hi = r.x1;
        } else {
            if (r.x0 < row_lo) row_lo = r.x0;
            if (r.x1 > row_hi) row_hi = r.x1;
        }
    }
    if (cur_row >= 0) row_done();
    return n;
}

// Pixels whose centres lie inside or on the convex hull of the n points in s.hull (Andrew's
// monotone chain, then Pick's theorem: lattice points inside or on = (2A + B) / 2 + 1). The
// chain is built in s.contour, free until the contour is traced, which holds the at most
// 2 * rows + 1 points it needs.
std::int32_t hull_pixels(const FeatureScratch& s, int n) {
    const Pt16* h = s.hull;
    Pt16* o = s.contour;
    int k = 0;
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && cross(o[k - 2], o[k - 1], h[i]) <= 0) --k;
        o[k++] = h[i];
    }
    const int lower = k + 1;
    for (int i = n - 2; i >= 0; --i) {
        while (k >= lower && cross(o[k - 2], o[k - 1], h[i]) <= 0) --k;
        o[k++] = h[i];
    }
    const int nh = n == 1 ? 1 : k - 1;  // last point repeats the first
    std::int64_t a2 = 0;
    std::int64_t b = 0;
    for (int i = 0; i < nh; ++i) {
        const Pt16 p = o[i];
        const Pt16 q = o[(i + 1) % nh];
        a2 += static_cast<std::int64_t>(p.x) * q.y - static_cast<std::int64_t>(q.x) * p.y;
        b += gcd(q.x - p.x, q.y - p.y);
    }
    if (a2 < 0) a2 = -a2;
    return static_cast<std::int32_t>((a2 + b) / 2 + 1);
}

// Outer contour into s.contour (image coordinates): Suzuki-Abe border following from the
// region's first pixel in raster order (padded column sx, row 1); len = its length (axis steps 1,
// diagonal sqrt 2). Returns the number of points, -1 when they exceed s.contour_cap.
int trace_contour(const FeatureScratch& s, const Box& b, int sx, double& len) {
    const int sy = 1;
    const int pw = b.pw;
    int off[8];  // mask index step to each neighbour
    for (int k = 0; k < 8; ++k) off[k] = kDy[k] * pw + kDx[k];
    const std::uint8_t* m = s.mask;
    Pt16* c = s.contour;
    int nc = 0;
    len = 0;
    const int start = sy * pw + sx;
    // Start: look clockwise from the west neighbour (background) for the first pixel.
    int d1 = -1;
    for (int k = 0; k < 8; ++k) {
        const int dir = (4 - k + 8) & 7;
        if (m[start + off[dir]]) {
            d1 = dir;
            break;
        }
    }
    c[nc++] = pt(sx - 1 + b.x0, sy - 1 + b.y0);
    if (d1 < 0) return nc;  // a single pixel
    const int p1 = start + off[d1];
    int x3 = sx, y3 = sy, p3 = start;
    int back = d1;  // direction from p3 to p2
    for (;;) {
        int dir = -1;
        for (int k = 1; k <= 8; ++k) {
            const int dd = (back + k) & 7;  // counter-clockwise after p2
            if (m[p3 + off[dd]]) {
                dir = dd;
                break;
            }
        }
        len += (dir & 1) ? std::sqrt(2.0) : 1.0;
        const int p4 = p3 + off[dir];
        if (p4 == start && p3 == p1) break;
        if (nc == s.contour_cap) return -1;
        x3 += kDx[dir];
        y3 += kDy[dir];
        c[nc++] = pt(x3 - 1 + b.x0, y3 - 1 + b.y0);
        back = (dir + 4) & 7;
        p3 = p4;
    }
    return nc;
}

// Orientation (major axis from the central moments, flipped towards the farthest contour
// point) and roundness (spread of the contour points' distances to the centroid).
void orientation_and_roundness(const Region& g, const Pt16* c, int nc, double* radius, int radius_cap,
                               LineFeatures& out) {
    const double cx = g.cx, cy = g.cy;
    double phi = -0.5 * std::atan2(2.0 * g.mu11, g.mu20 - g.mu02);  // counter-clockwise, y up
    double far2 = -1;
    int far_i = 0;
    double dist_sum = 0;
    const bool keep = nc <= radius_cap;  // the distances are kept for the second pass
    for (int i = 0; i < nc; ++i) {
        const double dx = c[i].x - cx, dy = c[i].y - cy;
        const double r2 = dx * dx + dy * dy;
        const double r = std::sqrt(r2);
        if (keep) radius[i] = r;
        dist_sum += r;
        if (r2 > far2) {
            far2 = r2;
            far_i = i;
        }
    }
    const double fx = c[far_i].x - cx;
    const double fy = -(c[far_i].y - cy);  // y up
    if (fx * std::cos(phi) + fy * std::sin(phi) < 0) phi += kPi;
    if (phi >= kPi) phi -= 2 * kPi;
    if (phi < -kPi) phi += 2 * kPi;
    const double mean_dist = dist_sum / nc;
    double var = 0;
    for (int i = 0; i < nc; ++i) {
        double r;
        if (keep) {
            r = radius[i];
        } else {
            const double dx = c[i].x - cx, dy = c[i].y - cy;
            r = std::sqrt(dx * dx + dy * dy);
        }
        const double e = r - mean_dist;
        var += e * e;
    }
    var /= nc;
    out.roundness = mean_dist > 0 ? static_cast<float>(1.0 - std::sqrt(var) / mean_dist) : 0.f;
    out.phi = static_cast<float>(phi);
    // Keep -pi <= phi < pi after rounding to float (float(pi) lies above pi).
    if (out.phi >= static_cast<float>(kPi)) out.phi = -static_cast<float>(kPi);
}

// One row of Meijster's second pass: the squared distance of every pixel of the row from the
// column distances gr (lower envelope of parabolas in s.s / s.t), and the largest over the
// row's region pixels, leftmost on ties (its column in bx).
std::int32_t row_max(const FeatureScratch& s, const std::int32_t* gr, const std::uint8_t* mr, int pw, int& bx) {
    auto f = [&](int x, int i) { return (x - i) * (x - i) + gr[i] * gr[i]; };
    auto sep = [&](int i, int u) {
        return floor_div(u * u - i * i + gr[u] * gr[u] - gr[i] * gr[i], 2 * (u - i));
    };
    int q = 0;
    s.s[0] = 0;
    s.t[0] = 0;
    for (int u = 1; u < pw; ++u) {
        while (q >= 0 && f(s.t[q], s.s[q]) > f(s.t[q], u)) --q;
        if (q < 0) {
            q = 0;
            s.s[0] = u;
        } else {
            const int w = 1 + sep(s.s[q], u);
            if (w < pw) {
                ++q;
                s.s[q] = u;
                s.t[q] = w;
            }
        }
    }
    // Walk right to left to fill distances; keep the first maximum of the row.
    std::int32_t best = -1;
    bx = 0;
    for (int u = pw - 1; u >= 0; --u) {
        const std::int32_t dt = f(u, s.s[q]);
        if (u == s.t[q]) --q;
        if (mr[u] && dt >= best) {
            best = dt;
            bx = u;
        }
    }
    return best;
}

// Inner circle: the region pixel farthest from the background by the exact squared Euclidean
// distance (Meijster et al. 2000) over the padded box, first in raster order on ties. Writes
// its padded position to (bx, by) and returns the squared distance.
//
// Pass 1 (per column, done row by row so the loops vectorise) gives g = the distance to the
// nearest background pixel in the same column. No pixel of a row lies farther than the
// row's largest g, so rows are visited from the largest bound down and the search stops when
// no remaining row can reach the best distance found: the same pixel as visiting every row.
std::int32_t inner_circle(const FeatureScratch& s, const Box& b, int& bx, int& by) {
    const int pw = b.pw, ph = b.ph;
    constexpr std::int32_t kInf = 1 << 20;
    std::int32_t* g = s.g;
    const std::uint8_t* m = s.mask;
    for (int x = 0; x < pw; ++x) g[x] = m[x] ? kInf : 0;
    for (int y = 1; y < ph; ++y) {
        std::int32_t* gr = g + y * pw;
        const std::int32_t* up = gr - pw;
        const std::uint8_t* mr = m + y * pw;
        for (int x = 0; x < pw; ++x) gr[x] = mr[x] ? up[x] + 1 : 0;
    }
    for (int y = ph - 2; y >= 0; --y) {
        std::int32_t* gr = g + y * pw;
        const std::int32_t* dn = gr + pw;
        for (int x = 0; x < pw; ++x) gr[x] = dn[x] < gr[x] ? dn[x] + 1 : gr[x];
    }
    // Row bounds: the largest g^2 over the row's region pixels (-1: none).
    std::int32_t* bound = s.row_bound;
    for (int y = 1; y < ph - 1; ++y) {
        const std::int32_t* gr = g + y * pw;
        const std::uint8_t* mr = m + y * pw;
        std::int32_t mx = -1;
        for (int x = 0; x < pw; ++x) {
            const std::int32_t v = mr[x] ? gr[x] * gr[x] : -1;
            mx = v > mx ? v : mx;
        }
        bound[y] = mx;
    }
    std::int32_t best = -1;
    bx = 0;
    by = 0;
    for (;;) {
        // The unvisited row with the largest bound (the upper one on ties).
        int y = -1;
        for (int r = 1; r < ph - 1; ++r)
            if (bound[r] >= 0 && (y < 0 || bound[r] > bound[y])) y = r;
        if (y < 0 || bound[y] < best || (bound[y] == best && y > by)) break;
        bound[y] = -1;
        int row_bx = 0;
        const std::int32_t row_best = row_max(s, g + y * pw, m + y * pw, pw, row_bx);
        // Raster order decides ties: an upper row's maximum wins.
        if (row_best > best || (row_best == best && y < by)) {
            best = row_best;
            bx = row_bx;
            by = y;
        }
    }
    return best;
}

}  // namespace

bool region_features(const RegionFinder& rf, int region, const FeatureScratch& s, LineFeatures& out,
                     FeatureDetail* detail) {
    out = LineFeatures{};
    FeatureDetail d;
    const Region& g = rf.regions()[region];
    const int bw = g.x1 - g.x0 + 1;
    const int bh = g.y1 - g.y0 + 1;
    if (bw > s.max_w || bh > s.max_h) {
        d.overflow = true;
        if (detail) *detail = d;
        return false;
    }
    const Box b{g.x0, g.y0, bw + 2, bh + 2};
    const int row_pts = rasterise(rf, region, s, b, d);
    d.hull_px = hull_pixels(s, row_pts);
    double len = 0;
    const int nc = trace_contour(s, b, rf.runs()[g.first_run].x0 - g.x0 + 1, len);
    if (nc < 0) {
        d.overflow = true;
        if (detail) *detail = d;
        return false;
    }
    d.contour_points = nc;

    const double F = g.area;
    orientation_and_roundness(g, s.contour, nc, s.radius, s.radius_cap, out);
    out.cont_length = static_cast<float>(len);
    const double comp = len * len / (4 * kPi * F);
    out.compactness = static_cast<float>(comp < 1 ? 1 : comp);
    out.convexity = static_cast<float>(F / d.hull_px);
    out.mean_length = static_cast<float>(F / d.num_runs);
    out.sr_row2 = g.y1;
    out.sr_col2 = g.x1;

    int bx = 0, by = 0;
    const std::int32_t best = inner_circle(s, b, bx, by);
    d.edt_max_sq = best;
    out.ic_row = static_cast<float>(by - 1 + g.y0);
    out.ic_col = static_cast<float>(bx - 1 + g.x0);
    out.ic_radius = static_cast<float>(std::sqrt(static_cast<double>(best)) - 0.5);
    if (detail) *detail = d;
    return true;
}

}  // namespace vision
