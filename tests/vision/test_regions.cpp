// Regions (RLE + union-find) against cv::connectedComponentsWithStats with 4-connectivity, and
// the counted overflow of the fixed run and region capacities.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>
#include <tuple>
#include <vector>

#include "vision/classifier.hpp"
#include "vision/regions.hpp"

namespace {

using vision::Image;
using vision::Region;

using Map = Image<std::uint8_t, 160, 120>;
using Finder = vision::StaticRegionFinder<160 * 120, 160 * 120, 120>;

struct Stat {
    int cls, area, x0, y0, x1, y1;
    double cx, cy;
    bool operator<(const Stat& o) const {
        return std::tie(cls, y0, x0, area, x1, y1) < std::tie(o.cls, o.y0, o.x0, o.area, o.x1, o.y1);
    }
};

std::vector<Stat> ours(const vision::RegionFinder& f) {
    std::vector<Stat> v;
    for (int k = 0; k < f.num_regions(); ++k) {
        const Region& g = f.regions()[k];
        v.push_back({g.cls, g.area, g.x0, g.y0, g.x1, g.y1, g.cx, g.cy});
    }
    std::sort(v.begin(), v.end());
    return v;
}

std::vector<Stat> opencv(const Map& m) {
    std::vector<Stat> v;
    for (int c = 0; c < 8; ++c) {
        cv::Mat mask(m.height, m.width, CV_8U);
        bool any = false;
        for (int y = 0; y < m.height; ++y)
            for (int x = 0; x < m.width; ++x) {
                const bool in = vision::resolve_class_bit(m.at(x, y)) == c;
                mask.at<std::uint8_t>(y, x) = in ? 255 : 0;
                any |= in;
            }
        if (!any) continue;
        cv::Mat labels, stats, cents;
        const int n = cv::connectedComponentsWithStats(mask, labels, stats, cents, 4, CV_32S);
        for (int l = 1; l < n; ++l) {
            const int x0 = stats.at<int>(l, cv::CC_STAT_LEFT), y0 = stats.at<int>(l, cv::CC_STAT_TOP);
            v.push_back({c, stats.at<int>(l, cv::CC_STAT_AREA), x0, y0,
                         x0 + stats.at<int>(l, cv::CC_STAT_WIDTH) - 1,
                         y0 + stats.at<int>(l, cv::CC_STAT_HEIGHT) - 1, cents.at<double>(l, 0),
                         cents.at<double>(l, 1)});
        }
    }
    std::sort(v.begin(), v.end());
    return v;
}

void expect_same(const Map& m, const char* what, int iter) {
    static Finder f;  // ~1 MB: not on the stack
    ASSERT_TRUE(f.find(vision::view(m)));
    ASSERT_EQ(f.run_overflows(), 0u);
    ASSERT_EQ(f.region_overflows(), 0u);
    const auto a = ours(f);
    const auto b = opencv(m);
    ASSERT_EQ(a.size(), b.size()) << what << " #" << iter << " " << m.width << "x" << m.height;
    for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].cls, b[i].cls) << what << " #" << iter;
        ASSERT_EQ(a[i].area, b[i].area) << what << " #" << iter;
        ASSERT_EQ(a[i].x0, b[i].x0) << what << " #" << iter;
        ASSERT_EQ(a[i].y0, b[i].y0) << what << " #" << iter;
        ASSERT_EQ(a[i].x1, b[i].x1) << what << " #" << iter;
        ASSERT_EQ(a[i].y1, b[i].y1) << what << " #" << iter;
        // Both are exact sums divided once; only the last bits of the division can differ.
        ASSERT_NEAR(a[i].cx, b[i].cx, 1e-9) << what << " #" << iter;
        ASSERT_NEAR(a[i].cy, b[i].cy, 1e-9) << what << " #" << iter;
    }
}

TEST(Regions, RandomNoiseMasksMatchOpenCV) {
    std::mt19937 rng(11);
    Map m;
    for (int it = 0; it < 2000; ++it) {
        const int w = 1 + static_cast<int>(rng() % 160), h = 1 + static_cast<int>(rng() % 120);
        m.set_size(w, h);
        const double density = (rng() % 100) / 100.0;
        const int nbits = 1 + static_cast<int>(rng() % 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                std::uint8_t v = 0;
                if ((rng() % 1000) / 1000.0 < density) v = static_cast<std::uint8_t>(1 + rng() % ((1u << nbits) - 1));
                m.at(x, y) = v;
            }
        expect_same(m, "noise", it);
    }
}

TEST(Regions, StructuredMasksMatchOpenCV) {
    std::mt19937 rng(12);
    Map m;
    for (int it = 0; it < 2000; ++it) {
        const int w = 8 + static_cast<int>(rng() % 153), h = 8 + static_cast<int>(rng() % 113);
        m.set_size(w, h);
        cv::Mat img(h, w, CV_8U, cv::Scalar(0));
        const int shapes = 1 + static_cast<int>(rng() % 12);
        for (int s = 0; s < shapes; ++s) {
            const cv::Scalar v(1u << (rng() % 3));
            const cv::Point c(static_cast<int>(rng() % w), static_cast<int>(rng() % h));
            switch (rng() % 5) {
                case 0: cv::circle(img, c, 1 + static_cast<int>(rng() % 20), v, -1); break;
                case 1: cv::rectangle(img, c, {c.x + static_cast<int>(rng() % 40) - 20, c.y + static_cast<int>(rng() % 30) - 15}, v, -1); break;
                case 2: cv::line(img, c, {static_cast<int>(rng() % w), static_cast<int>(rng() % h)}, v, 1 + static_cast<int>(rng() % 3)); break;
                case 3: cv::ellipse(img, c, {1 + static_cast<int>(rng() % 25), 1 + static_cast<int>(rng() % 10)}, rng() % 180, 0, 360, v, 2); break;
                default:  // checkerboard patch: diagonal neighbours only, the 4- vs 8-connectivity case
                    for (int y = c.y; y < std::min(h, c.y + 10); ++y)
                        for (int x = c.x; x < std::min(w, c.x + 10); ++x)
                            if ((x + y) % 2 == 0) img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(v[0]);
            }
        }
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m.at(x, y) = img.at<std::uint8_t>(y, x);
        expect_same(m, "structured", it);
    }
}

TEST(Regions, OverlappingBitsTakeTheLowestClass) {
    Map m;
    m.set_size(4, 1);
    m.at(0, 0) = vision::kBall | vision::kGoal;
    m.at(1, 0) = vision::kBall;
    m.at(2, 0) = vision::kGoal | vision::kLine;
    m.at(3, 0) = vision::kLine;
    static Finder f;
    ASSERT_TRUE(f.find(vision::view(m)));
    ASSERT_EQ(f.num_regions(), 3);
    EXPECT_EQ(f.regions()[0].cls, 0);
    EXPECT_EQ(f.regions()[0].area, 2);
    EXPECT_EQ(f.regions()[1].cls, 1);
    EXPECT_EQ(f.regions()[2].cls, 2);
}

TEST(Regions, SecondMomentsMatchOpenCVMoments) {
    std::mt19937 rng(13);
    Map m;
    static Finder f;
    int tested = 0;
    for (int it = 0; it < 300; ++it) {
        m.set_size(80, 60);
        cv::Mat img(60, 80, CV_8U, cv::Scalar(0));
        cv::ellipse(img, {static_cast<int>(rng() % 80), static_cast<int>(rng() % 60)},
                    {2 + static_cast<int>(rng() % 30), 1 + static_cast<int>(rng() % 10)}, rng() % 180, 0, 360,
                    cv::Scalar(1), -1);
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) m.at(x, y) = img.at<std::uint8_t>(y, x);
        ASSERT_TRUE(f.find(vision::view(m)));
        if (f.num_regions() != 1) continue;  // thin ellipses may fall apart under 4-connectivity
        ++tested;
        const cv::Moments mo = cv::moments(img, true);
        const Region& g = f.regions()[0];
        EXPECT_EQ(g.area, static_cast<int>(mo.m00));
        EXPECT_NEAR(g.mu20, mo.mu20 / mo.m00, 1e-6 * (1 + std::abs(g.mu20)));
        EXPECT_NEAR(g.mu02, mo.mu02 / mo.m00, 1e-6 * (1 + std::abs(g.mu02)));
        EXPECT_NEAR(g.mu11, mo.mu11 / mo.m00, 1e-6 * (1 + std::abs(g.mu11)));
    }
    EXPECT_GT(tested, 200);
}

TEST(Regions, RunOverflowIsCountedAndNeverWritesPastCapacity) {
    // A ball/goal checkerboard: every pixel is its own run, 80*60 = 4800 runs.
    Map m;
    m.set_size(80, 60);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) m.at(x, y) = (x + y) % 2 ? vision::kBall : vision::kGoal;
    static vision::StaticRegionFinder<1000, 5000, 60> f;
    ASSERT_TRUE(f.find(vision::view(m)));
    EXPECT_EQ(f.num_runs(), 1000);
    EXPECT_EQ(f.run_overflows(), 4800u - 1000u);
    // The kept runs still form correct regions: single pixels (4-connectivity, diagonal only).
    EXPECT_EQ(f.num_regions(), 1000);
    for (int k = 0; k < f.num_regions(); ++k) EXPECT_EQ(f.regions()[k].area, 1);
}

TEST(Regions, RegionOverflowIsCountedAndKeepsTheFirstRegions) {
    Map m;
    m.set_size(80, 60);
    int isolated = 0;
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const bool on = x % 2 == 0 && y % 2 == 0;
            m.at(x, y) = on ? vision::kLine : 0;
            isolated += on;
        }
    static vision::StaticRegionFinder<4800, 100, 60> f;
    ASSERT_TRUE(f.find(vision::view(m)));
    EXPECT_EQ(f.run_overflows(), 0u);
    EXPECT_EQ(f.num_regions(), 100);
    EXPECT_EQ(f.region_overflows(), static_cast<std::uint32_t>(isolated - 100));
    EXPECT_EQ(f.regions()[99].y0, 2 * (99 / 40));  // raster order: 40 per row
    EXPECT_EQ(f.regions()[99].x0, 2 * (99 % 40));
}

TEST(Regions, TooManyRowsIsRefused) {
    Map m;
    m.set_size(10, 61);
    static vision::StaticRegionFinder<100, 100, 60> f;
    EXPECT_FALSE(f.find(vision::view(m)));
    EXPECT_EQ(f.num_regions(), 0);
}

}  // namespace
