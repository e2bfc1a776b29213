// The wall profile's table of located points holds exactly what tracing each column's ray gives:
// a profile from the table equals one located per frame, bit for bit, on random wall bands.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "vision/geometry.hpp"
#include "vision/regions.hpp"
#include "vision/vision_config.hpp"
#include "vision/wall_profile.hpp"

namespace {

using Map = vision::Image<std::uint8_t, 160, 120>;

// A wall band across the image with a ragged top and bottom, a gap or two, and specks.
void random_band(std::mt19937& rng, Map& m, int w, int h) {
    m.set_size(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.at(x, y) = 0;
    const int mid = static_cast<int>(rng() % h), half = 1 + static_cast<int>(rng() % 8);
    const int slope = static_cast<int>(rng() % 41) - 20;  // rows per 100 columns
    const int gap = static_cast<int>(rng() % w);
    for (int x = 0; x < w; ++x) {
        if (x >= gap && x < gap + 5) continue;
        const int c = mid + slope * x / 100;
        for (int y = c - half - static_cast<int>(rng() % 2); y <= c + half + static_cast<int>(rng() % 2); ++y)
            if (y >= 0 && y < h) m.at(x, y) = vision::kLine;
    }
    for (int k = 0; k < 20; ++k) m.at(static_cast<int>(rng() % w), static_cast<int>(rng() % h)) = vision::kLine;
}

bool same(const vision::WallProfile& a, const vision::WallProfile& b) {
    if (a.n != b.n) return false;
    return std::memcmp(a.col, b.col, sizeof(a.col[0]) * a.n) == 0 &&
           std::memcmp(a.x_cm, b.x_cm, sizeof(a.x_cm[0]) * a.n) == 0 &&
           std::memcmp(a.y_cm, b.y_cm, sizeof(a.y_cm[0]) * a.n) == 0;
}

TEST(WallProfile, TableEqualsLocatingEveryColumn) {
    static vision::StaticRegionFinder<160 * 120, 4096, 120> f;
    static Map m;
    static vision::WallProfiler table, traced;
    std::mt19937 rng(41);
    long points = 0;
    struct Size {
        int w, h, factor;
    } sizes[] = {{80, 60, 2}, {160, 120, 1}, {40, 30, 4}};
    for (const Size& sz : sizes) {
        vision::CameraModel cam;
        cam.tilt_deg = -10;  // the upper rows look above the line's plane: misses too
        const vision::CameraRays rays(cam);
        table.configure(rays, sz.factor, 20.0f, sz.w, sz.h);
        traced.configure(rays, sz.factor, 20.0f, 0, 0);  // no table: every column located
        for (int it = 0; it < 300; ++it) {
            random_band(rng, m, sz.w, sz.h);
            ASSERT_TRUE(f.find(vision::view(static_cast<const Map&>(m))));
            vision::WallProfile a, b;
            table.profile(f, vision::kLineIndex, 12, sz.w, sz.h, a);
            traced.profile(f, vision::kLineIndex, 12, sz.w, sz.h, b);
            ASSERT_TRUE(same(a, b)) << sz.w << "x" << sz.h << " frame " << it;
            points += a.n;
        }
    }
    EXPECT_GT(points, 20000);
}

TEST(WallProfile, ColumnsWithTheBandAtTheBorderOrInSmallRegionsAreLeftOut) {
    static vision::StaticRegionFinder<4800, 512, 60> f;
    static Map m;
    m.set_size(80, 60);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const bool band = y >= 20 && y <= 25 && x < 50;    // 300 px
            const bool top = y <= 3 && x >= 60;                // touches the top border
            const bool speck = y == 40 && x >= 55 && x <= 57;  // 3 px, under the minimum area
            m.at(x, y) = band || top || speck ? vision::kLine : 0;
        }
    ASSERT_TRUE(f.find(vision::view(static_cast<const Map&>(m))));
    static vision::WallProfiler p;
    p.configure(vision::CameraRays(vision::CameraModel{}), 2, 20.0f, 80, 60);
    vision::WallProfile w;
    p.profile(f, vision::kLineIndex, 12, 80, 60, w);
    ASSERT_EQ(w.n, 50);
    for (int i = 0; i < w.n; ++i) {
        EXPECT_EQ(w.col[i], i);
        float x, y;
        ASSERT_TRUE(p.locate_band(i, 20 + 25, x, y));
        EXPECT_EQ(w.x_cm[i], x);
        EXPECT_EQ(w.y_cm[i], y);
    }
}

}  // namespace
