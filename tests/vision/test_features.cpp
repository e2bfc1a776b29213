// The ten HALCON features against OpenCV computations on random shapes: findContours +
// arcLength (contour length, roundness, compactness), convexHull + pointPolygonTest (convexity),
// moments (orientation), boundingRect, run counts, distanceTransform (inner circle).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "vision/features.hpp"
#include "vision/regions.hpp"

namespace {

using Map = vision::Image<std::uint8_t, 160, 120>;
using Finder = vision::StaticRegionFinder<160 * 120, 4096, 120>;

// Random blob: a few overlapping discs, rectangles, thick lines and ellipses.
cv::Mat random_shape(std::mt19937& rng, int w, int h) {
    cv::Mat img(h, w, CV_8U, cv::Scalar(0));
    const int parts = 1 + static_cast<int>(rng() % 5);
    const cv::Point c0(static_cast<int>(w / 4 + rng() % (w / 2)), static_cast<int>(h / 4 + rng() % (h / 2)));
    for (int i = 0; i < parts; ++i) {
        const cv::Point c(c0.x + static_cast<int>(rng() % 31) - 15, c0.y + static_cast<int>(rng() % 21) - 10);
        switch (rng() % 4) {
            case 0: cv::circle(img, c, 1 + static_cast<int>(rng() % 15), cv::Scalar(255), -1); break;
            case 1: cv::rectangle(img, c, {c.x + static_cast<int>(rng() % 50) - 25, c.y + static_cast<int>(rng() % 20) - 10}, cv::Scalar(255), -1); break;
            case 2: cv::line(img, c, {static_cast<int>(rng() % w), static_cast<int>(rng() % h)}, cv::Scalar(255), 1 + static_cast<int>(rng() % 6)); break;
            default: cv::ellipse(img, c, {2 + static_cast<int>(rng() % 30), 1 + static_cast<int>(rng() % 8)}, rng() % 180, 0, 360, cv::Scalar(255), -1);
        }
    }
    if (rng() % 3 == 0) {  // holes and ragged edges
        for (int k = 0; k < 40; ++k) img.at<std::uint8_t>(static_cast<int>(rng() % h), static_cast<int>(rng() % w)) = 0;
    }
    return img;
}

struct Oracle {
    double length, roundness, compactness, convexity, phi_axis, mean_length;
    bool flip_known;
    double phi;
    int row2, col2, ic_row, ic_col, contour_points, hull_px;
    double ic_dist;
};

Oracle opencv_features(const cv::Mat& mask) {  // mask: exactly one region, 255
    Oracle o{};
    const cv::Moments m = cv::moments(mask, true);
    const double F = m.m00, cx = m.m10 / F, cy = m.m01 / F;
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(mask.clone(), cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    EXPECT_EQ(cs.size(), 1u);
    const std::vector<cv::Point>& c = cs[0];
    o.contour_points = static_cast<int>(c.size());
    o.length = cv::arcLength(c, true);
    double sum = 0;
    for (const cv::Point& p : c) sum += std::hypot(p.x - cx, p.y - cy);
    const double dist = sum / c.size();
    double var = 0;
    for (const cv::Point& p : c) var += std::pow(std::hypot(p.x - cx, p.y - cy) - dist, 2);
    var /= c.size();
    o.roundness = dist > 0 ? 1 - std::sqrt(var) / dist : 0;
    o.compactness = std::max(1.0, o.length * o.length / (4 * M_PI * F));
    std::vector<cv::Point> hull;
    cv::convexHull(c, hull);
    int inside = 0;
    for (int y = 0; y < mask.rows; ++y)
        for (int x = 0; x < mask.cols; ++x)
            inside += hull.size() < 3 ? 0 : cv::pointPolygonTest(hull, cv::Point2f(x, y), false) >= 0;
    if (hull.size() < 3) inside = -1;  // degenerate hull: checked separately
    o.hull_px = inside;
    o.convexity = F / inside;
    o.phi_axis = -0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);
    // Flip towards the farthest contour point; known only if all farthest points agree.
    double far = -1;
    for (const cv::Point& p : c) far = std::max(far, std::hypot(p.x - cx, p.y - cy));
    int pos = 0, neg = 0;
    for (const cv::Point& p : c)
        if (std::hypot(p.x - cx, p.y - cy) > far - 1e-9) {
            const double s = (p.x - cx) * std::cos(o.phi_axis) - (p.y - cy) * std::sin(o.phi_axis);
            (s < 0 ? neg : pos)++;
        }
    o.flip_known = (pos == 0) != (neg == 0);
    o.phi = o.phi_axis + (neg > 0 ? M_PI : 0);
    if (o.phi >= M_PI) o.phi -= 2 * M_PI;
    int runs = 0;
    for (int y = 0; y < mask.rows; ++y)
        for (int x = 0; x < mask.cols; ++x)
            runs += mask.at<std::uint8_t>(y, x) && (x == 0 || !mask.at<std::uint8_t>(y, x - 1));
    o.mean_length = F / runs;
    const cv::Rect r = cv::boundingRect(mask);
    o.row2 = r.y + r.height - 1;
    o.col2 = r.x + r.width - 1;
    cv::Mat padded, dt;
    cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    double mx;
    cv::Point loc;
    cv::minMaxLoc(dt, nullptr, &mx, nullptr, &loc);
    o.ic_row = loc.y - 1;
    o.ic_col = loc.x - 1;
    o.ic_dist = mx;
    return o;
}

TEST(Features, MatchOpenCVOnRandomShapes) {
    std::mt19937 rng(31);
    static Map m;
    static Finder f;
    static vision::StaticFeatureScratch<160, 120> scratch;
    int tested = 0, phi_tested = 0, flip_tested = 0;
    for (int it = 0; it < 1500; ++it) {
        const int w = 40 + static_cast<int>(rng() % 121), h = 30 + static_cast<int>(rng() % 91);
        const cv::Mat img = random_shape(rng, w, h);
        m.set_size(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m.at(x, y) = img.at<std::uint8_t>(y, x) ? 4 : 0;
        ASSERT_TRUE(f.find(vision::view(m)));
        const int k = f.largest(2, 1);
        if (k < 0) continue;
        // The region alone as an OpenCV mask.
        cv::Mat mask(h, w, CV_8U, cv::Scalar(0));
        for (int i = 0; i < f.num_runs(); ++i) {
            const vision::Run& r = f.runs()[i];
            if (r.region == k)
                for (int x = r.x0; x <= r.x1; ++x) mask.at<std::uint8_t>(r.y, x) = 255;
        }
        vision::LineFeatures lf;
        vision::FeatureDetail d;
        ASSERT_TRUE(vision::region_features(f, k, scratch.scratch(), lf, &d));
        const Oracle o = opencv_features(mask);
        ++tested;
        // Same border-following rule, integer points: identical point count; lengths and the
        // float statistics differ only by float rounding (features are stored as float).
        ASSERT_EQ(d.contour_points, o.contour_points) << it;
        EXPECT_NEAR(lf.cont_length, o.length, 1e-4 * o.length + 1e-4) << it;
        EXPECT_NEAR(lf.roundness, o.roundness, 1e-5) << it;
        EXPECT_NEAR(lf.compactness, o.compactness, 1e-5 * o.compactness) << it;
        if (o.hull_px > 0) {
            EXPECT_EQ(d.hull_px, o.hull_px) << it;  // exact lattice count either way
            EXPECT_NEAR(lf.convexity, o.convexity, 1e-6) << it;
        }
        EXPECT_LE(lf.convexity, 1.0f + 1e-6f);
        EXPECT_NEAR(lf.mean_length, o.mean_length, 1e-5 * o.mean_length) << it;
        EXPECT_EQ(lf.sr_row2, o.row2) << it;
        EXPECT_EQ(lf.sr_col2, o.col2) << it;
        EXPECT_EQ(lf.ic_row, o.ic_row) << it;
        EXPECT_EQ(lf.ic_col, o.ic_col) << it;
        // DIST_MASK_PRECISE is the exact Euclidean transform, stored as float.
        EXPECT_NEAR(std::sqrt(static_cast<double>(d.edt_max_sq)), o.ic_dist, 1e-4) << it;
        EXPECT_NEAR(lf.ic_radius, o.ic_dist - 0.5, 1e-4) << it;
        // Orientation: well defined only for elongated regions; compare the axis mod pi.
        const vision::Region& g = f.regions()[k];
        const double aniso = std::hypot(g.mu20 - g.mu02, 2 * g.mu11);
        if (aniso > 0.05 * (g.mu20 + g.mu02)) {
            ++phi_tested;
            double da = std::fmod(std::abs(lf.phi - o.phi_axis), M_PI);
            da = std::min(da, M_PI - da);
            EXPECT_LT(da, 1e-4) << it;
            if (o.flip_known) {
                ++flip_tested;
                double dp = std::abs(lf.phi - o.phi);
                dp = std::min(dp, 2 * M_PI - dp);
                EXPECT_LT(dp, 1e-4) << it << " phi " << lf.phi << " vs " << o.phi;
            }
        }
        EXPECT_GE(lf.phi, -static_cast<float>(M_PI));  // -pi as a float
        EXPECT_LT(lf.phi, static_cast<float>(M_PI));
    }
    EXPECT_GT(tested, 1400);
    EXPECT_GT(phi_tested, 1000);
    EXPECT_GT(flip_tested, 800);
}

TEST(Features, KnownShapes) {
    static Map m;
    static Finder f;
    static vision::StaticFeatureScratch<160, 120> scratch;
    vision::LineFeatures lf;
    vision::FeatureDetail d;
    // A 20x5 bar: convex, contour = the rectangle through the border pixel centres.
    m.set_size(40, 20);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x) m.at(x, y) = (x >= 10 && x < 30 && y >= 5 && y < 10) ? 4 : 0;
    ASSERT_TRUE(f.find(vision::view(m)));
    ASSERT_TRUE(vision::region_features(f, 0, scratch.scratch(), lf, &d));
    EXPECT_FLOAT_EQ(lf.cont_length, 2 * (19 + 4));
    EXPECT_FLOAT_EQ(lf.convexity, 1);
    EXPECT_FLOAT_EQ(lf.mean_length, 20);
    EXPECT_FLOAT_EQ(lf.sr_row2, 9);
    EXPECT_FLOAT_EQ(lf.sr_col2, 29);
    EXPECT_FLOAT_EQ(lf.ic_row, 7);   // first (upper-left) of the centre row's maxima
    EXPECT_FLOAT_EQ(lf.ic_col, 12);
    // Horizontal axis; the four corners tie as farthest and the first in contour order (the
    // upper-left start pixel) lies left of the centre, so the direction is turned by pi.
    EXPECT_FLOAT_EQ(lf.phi, -static_cast<float>(M_PI));
    // A single pixel: length 0, hull 1 pixel.
    m.set_size(5, 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5; ++x) m.at(x, y) = (x == 2 && y == 2) ? 4 : 0;
    ASSERT_TRUE(f.find(vision::view(m)));
    ASSERT_TRUE(vision::region_features(f, 0, scratch.scratch(), lf, &d));
    EXPECT_EQ(lf.cont_length, 0);
    EXPECT_EQ(d.hull_px, 1);
    EXPECT_EQ(lf.convexity, 1);
    EXPECT_EQ(lf.compactness, 1);
    // A one-pixel-wide diagonal: hull is a segment, 10 lattice points.
    m.set_size(12, 12);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x) m.at(x, y) = (x == y && x < 10) || (x == y + 1 && x < 10) ? 4 : 0;
    ASSERT_TRUE(f.find(vision::view(m)));
    ASSERT_TRUE(vision::region_features(f, 0, scratch.scratch(), lf, &d));
    EXPECT_EQ(d.area, 19);
    EXPECT_NEAR(lf.convexity, 19.0 / d.hull_px, 1e-6);
    // Axis down-right on screen (-pi/4); the farthest points are the two ends, the upper-left
    // one comes first, so the direction points up-left: 3pi/4.
    EXPECT_NEAR(lf.phi, 3 * M_PI / 4, 0.05);
}

// Roundness keeps the contour's distances for its second pass when they fit the scratch, and
// computes them again when not: both give the same bits.
TEST(Features, RoundnessWithoutTheKeptDistancesIsTheSame) {
    std::mt19937 rng(37);
    static Map m;
    static Finder f;
    static vision::StaticFeatureScratch<160, 120> scratch;
    vision::FeatureScratch no_keep = scratch.scratch();
    no_keep.radius_cap = 0;
    int tested = 0;
    for (int it = 0; it < 300; ++it) {
        const int w = 40 + static_cast<int>(rng() % 121), h = 30 + static_cast<int>(rng() % 91);
        const cv::Mat img = random_shape(rng, w, h);
        m.set_size(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m.at(x, y) = img.at<std::uint8_t>(y, x) ? 4 : 0;
        ASSERT_TRUE(f.find(vision::view(m)));
        const int k = f.largest(2, 2);
        if (k < 0) continue;
        vision::LineFeatures a, b;
        ASSERT_TRUE(vision::region_features(f, k, scratch.scratch(), a, nullptr));
        ASSERT_TRUE(vision::region_features(f, k, no_keep, b, nullptr));
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << it;
        EXPECT_GT(a.roundness, 0) << it;
        ++tested;
    }
    EXPECT_GT(tested, 250);
}

TEST(Features, RegionLargerThanTheScratchIsRefused) {
    static Map m;
    static Finder f;
    static vision::StaticFeatureScratch<20, 20> small;
    m.set_size(40, 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 40; ++x) m.at(x, y) = 4;
    ASSERT_TRUE(f.find(vision::view(m)));
    vision::LineFeatures lf;
    lf.roundness = 7;
    vision::FeatureDetail d;
    EXPECT_FALSE(vision::region_features(f, 0, small.scratch(), lf, &d));
    EXPECT_TRUE(d.overflow);
    EXPECT_EQ(lf.roundness, 0);
}

}  // namespace
