// HALCON-style region features from runs. Definitions and the choices made where HALCON's
// documentation is not explicit are in docs/vision.md ("Region features").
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
    const int pw = bw + 2;  // padded by one background pixel on every side
    const int ph = bh + 2;
    for (int i = 0; i < pw * ph; ++i) s.mask[i] = 0;

    // Rasterise the region's runs; per row note the leftmost and rightmost pixel for the hull.
    const Run* runs = rf.runs();
    Pt16* hp = s.hull;  // first used as the hull's input point list, sorted by (y, x)
    int nrow_pts = 0;
    int row_lo = 0, row_hi = 0, cur_row = -1;
    for (int i = g.first_run; i < rf.num_runs() && runs[i].y <= g.y1; ++i) {
        const Run& r = runs[i];
        if (r.region != region) continue;
        d.num_runs++;
        d.area += r.x1 - r.x0 + 1;
        std::uint8_t* m = s.mask + (r.y - g.y0 + 1) * pw + 1 - g.x0;
        for (int x = r.x0; x <= r.x1; ++x) m[x] = 1;
        if (r.y != cur_row) {
            if (cur_row >= 0) {
                hp[nrow_pts++] = Pt16{static_cast<std::int16_t>(row_lo), static_cast<std::int16_t>(cur_row)};
                if (row_hi != row_lo)
                    hp[nrow_pts++] = Pt16{static_cast<std::int16_t>(row_hi), static_cast<std::int16_t>(cur_row)};
            }
            cur_row = r.y;
            row_lo = r.x0;
            row_hi = r.x1;
        } else {
            if (r.x0 < row_lo) row_lo = r.x0;
            if (r.x1 > row_hi) row_hi = r.x1;
        }
    }
    if (cur_row >= 0) {
        hp[nrow_pts++] = Pt16{static_cast<std::int16_t>(row_lo), static_cast<std::int16_t>(cur_row)};
        if (row_hi != row_lo)
            hp[nrow_pts++] = Pt16{static_cast<std::int16_t>(row_hi), static_cast<std::int16_t>(cur_row)};
    }

    // ---- convex hull of the pixel centres (Andrew's monotone chain, in place) and its pixels
    // by Pick's theorem: lattice points inside or on = (2A + B) / 2 + 1.
    int nh = 0;
    {
        // Input: the per-row extreme pixels in s.hull, sorted by (y, x) (a valid order for the
        // monotone chain). Output: the hull in s.contour (free until the contour is traced),
        // which holds the at most 2 * rows + 1 points the chain needs.
        const Pt16* h = s.hull;
        Pt16* o = s.contour;
        int k = 0;
        for (int i = 0; i < nrow_pts; ++i) {
            while (k >= 2 && cross(o[k - 2], o[k - 1], h[i]) <= 0) --k;
            o[k++] = h[i];
        }
        const int lower = k + 1;
        for (int i = nrow_pts - 2; i >= 0; --i) {
            while (k >= lower && cross(o[k - 2], o[k - 1], h[i]) <= 0) --k;
            o[k++] = h[i];
        }
        nh = nrow_pts == 1 ? 1 : k - 1;  // last point repeats the first
        std::int64_t a2 = 0;
        std::int64_t b = 0;
        for (int i = 0; i < nh; ++i) {
            const Pt16 p = o[i];
            const Pt16 q = o[(i + 1) % nh];
            a2 += static_cast<std::int64_t>(p.x) * q.y - static_cast<std::int64_t>(q.x) * p.y;
            b += gcd(q.x - p.x, q.y - p.y);
        }
        if (a2 < 0) a2 = -a2;
        d.hull_px = static_cast<std::int32_t>((a2 + b) / 2 + 1);
    }

    // ---- outer contour: Suzuki-Abe border following from the first pixel in raster order.
    int nc = 0;
    double len = 0;
    {
        const int sx = runs[g.first_run].x0 - g.x0 + 1;
        const int sy = 1;
        auto at = [&](int x, int y) { return s.mask[y * pw + x]; };
        Pt16* c = s.contour;
        // Start: look clockwise from the west neighbour (background) for the first pixel.
        int d1 = -1;
        for (int k = 0; k < 8; ++k) {
            const int dir = (4 - k + 8) & 7;
            if (at(sx + kDx[dir], sy + kDy[dir])) {
                d1 = dir;
                break;
            }
        }
        c[nc++] = Pt16{static_cast<std::int16_t>(sx - 1 + g.x0), static_cast<std::int16_t>(sy - 1 + g.y0)};
        if (d1 >= 0) {
            const int p1x = sx + kDx[d1], p1y = sy + kDy[d1];
            int x3 = sx, y3 = sy;
            int back = d1;  // direction from p3 to p2
            for (;;) {
                int dir = -1;
                for (int k = 1; k <= 8; ++k) {
                    const int dd = (back + k) & 7;  // counter-clockwise after p2
                    if (at(x3 + kDx[dd], y3 + kDy[dd])) {
                        dir = dd;
                        break;
                    }
                }
                len += (dir & 1) ? std::sqrt(2.0) : 1.0;
                const int x4 = x3 + kDx[dir], y4 = y3 + kDy[dir];
                if (x4 == sx && y4 == sy && x3 == p1x && y3 == p1y) break;
                if (nc == s.contour_cap) {
                    d.overflow = true;
                    if (detail) *detail = d;
                    out = LineFeatures{};
                    return false;
                }
                c[nc++] = Pt16{static_cast<std::int16_t>(x4 - 1 + g.x0), static_cast<std::int16_t>(y4 - 1 + g.y0)};
                back = (dir + 4) & 7;
                x3 = x4;
                y3 = y4;
            }
        }
    }
    d.contour_points = nc;

    // ---- moments, orientation, roundness
    const double F = g.area;
    const double cx = g.cx, cy = g.cy;
    double phi = -0.5 * std::atan2(2.0 * g.mu11, g.mu20 - g.mu02);  // counter-clockwise, y up
    double far2 = -1;
    int far_i = 0;
    double dist_sum = 0;
    for (int i = 0; i < nc; ++i) {
        const double dx = s.contour[i].x - cx, dy = s.contour[i].y - cy;
        const double r2 = dx * dx + dy * dy;
        dist_sum += std::sqrt(r2);
        if (r2 > far2) {
            far2 = r2;
            far_i = i;
        }
    }
    {
        const double fx = s.contour[far_i].x - cx;
        const double fy = -(s.contour[far_i].y - cy);  // y up
        if (fx * std::cos(phi) + fy * std::sin(phi) < 0) phi += kPi;
        if (phi >= kPi) phi -= 2 * kPi;
        if (phi < -kPi) phi += 2 * kPi;
    }
    const double mean_dist = dist_sum / nc;
    double var = 0;
    for (int i = 0; i < nc; ++i) {
        const double dx = s.contour[i].x - cx, dy = s.contour[i].y - cy;
        const double e = std::sqrt(dx * dx + dy * dy) - mean_dist;
        var += e * e;
    }
    var /= nc;
    out.roundness = mean_dist > 0 ? static_cast<float>(1.0 - std::sqrt(var) / mean_dist) : 0.f;
    out.cont_length = static_cast<float>(len);
    const double comp = len * len / (4 * kPi * F);
    out.compactness = static_cast<float>(comp < 1 ? 1 : comp);
    out.convexity = static_cast<float>(F / d.hull_px);
    out.phi = static_cast<float>(phi);
    // Keep -pi <= phi < pi after rounding to float (float(pi) lies above pi).
    if (out.phi >= static_cast<float>(kPi)) out.phi = -static_cast<float>(kPi);
    out.mean_length = static_cast<float>(F / d.num_runs);
    out.sr_row2 = g.y1;
    out.sr_col2 = g.x1;

    // ---- inner circle: exact squared EDT (Meijster et al. 2000) over the padded box.
    {
        constexpr std::int32_t kInf = 1 << 20;
        for (int x = 0; x < pw; ++x) {
            std::int32_t* gc = s.g + x;
            gc[0] = s.mask[x] ? kInf : 0;
            for (int y = 1; y < ph; ++y)
                gc[y * pw] = s.mask[y * pw + x] ? gc[(y - 1) * pw] + 1 : 0;
            for (int y = ph - 2; y >= 0; --y)
                if (gc[(y + 1) * pw] < gc[y * pw]) gc[y * pw] = gc[(y + 1) * pw] + 1;
        }
        std::int32_t best = -1;
        int bx = 0, by = 0;
        for (int y = 1; y < ph - 1; ++y) {
            const std::int32_t* gr = s.g + y * pw;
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
            // Walk right to left to fill distances; keep the first maximum in raster order.
            std::int32_t row_best = -1;
            int row_bx = 0;
            for (int u = pw - 1; u >= 0; --u) {
                const std::int32_t dt = f(u, s.s[q]);
                if (u == s.t[q]) --q;
                if (s.mask[y * pw + u] && dt >= row_best) {
                    row_best = dt;
                    row_bx = u;
                }
            }
            if (row_best > best) {
                best = row_best;
                bx = row_bx;
                by = y;
            }
        }
        d.edt_max_sq = best;
        out.ic_row = static_cast<float>(by - 1 + g.y0);
        out.ic_col = static_cast<float>(bx - 1 + g.x0);
        out.ic_radius = static_cast<float>(std::sqrt(static_cast<double>(best)) - 0.5);
    }
    if (detail) *detail = d;
    return true;
}

}  // namespace vision
