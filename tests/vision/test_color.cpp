// Resize against a double reference and OpenCV INTER_AREA; HUV against a float reference and
// OpenCV; linear and Bruce classifiers give identical maps for the same thresholds. The vector
// paths against the portable code: tests/vision/test_vector_paths.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "vision/classifiers.hpp"
#include "vision/huv.hpp"
#include "vision/resize.hpp"
#include "vision/vision_config.hpp"

namespace {

using vision::Huv8;
using vision::Image;
using vision::Rgb8;

int circ_diff(int a, int b) {
    const int d = std::abs(a - b) % 256;
    return d > 128 ? 256 - d : d;
}

// Float reference: hue in degrees scaled to 0..256, BT.601 chroma with exact coefficients.
void huv_ref(int r, int g, int b, double& h, double& u, double& v) {
    const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
    const double d = mx - mn;
    double deg = 0;
    if (d > 0) {
        if (mx == r) deg = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
        else if (mx == g) deg = 60.0 * ((b - r) / d + 2.0);
        else deg = 60.0 * ((r - g) / d + 4.0);
    }
    h = deg * 256.0 / 360.0;
    u = 128 + (-0.168736 * r - 0.331264 * g + 0.5 * b);
    v = 128 + (0.5 * r - 0.418688 * g - 0.081312 * b);
}

TEST(Huv, EveryRgbColourWithinOneLevelOfTheFloatReference) {
    int worst_h = 0;
    double worst_uv = 0;
    for (int r = 0; r < 256; ++r)
        for (int g = 0; g < 256; ++g)
            for (int b = 0; b < 256; ++b) {
                const Huv8 q = vision::rgb_to_huv(Rgb8{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                                       static_cast<std::uint8_t>(b)});
                double h, u, v;
                huv_ref(r, g, b, h, u, v);
                const int hr = static_cast<int>(std::lround(h)) & 255;
                worst_h = std::max(worst_h, circ_diff(q.h, hr));
                worst_uv = std::max({worst_uv, std::abs(q.u - u), std::abs(q.v - v)});
            }
    // H: the reciprocal table is exact to far below half a level, so H is the rounded reference.
    EXPECT_EQ(worst_h, 0);
    // U, V: integer coefficients (-43, -85, 128 vs -43.2, -84.8, 128) and rounding: < 1 level.
    EXPECT_LT(worst_uv, 1.0);
}

TEST(Huv, GreyHasHueZeroAndNeutralChroma) {
    for (int l = 0; l < 256; ++l) {
        const auto c = static_cast<std::uint8_t>(l);
        const Huv8 q = vision::rgb_to_huv(Rgb8{c, c, c});
        EXPECT_EQ(q.h, 0);
        EXPECT_EQ(q.u, 128);
        EXPECT_EQ(q.v, 128);
    }
}

TEST(Huv, AgreesWithOpenCVHsvFullAndYCrCb) {
    std::mt19937 rng(3);
    cv::Mat rgb(60, 80, CV_8UC3);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(rng() & 255, rng() & 255, rng() & 255);
    cv::Mat hsv, ycc;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV_FULL);
    cv::cvtColor(rgb, ycc, cv::COLOR_RGB2YCrCb);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x);
            const Huv8 q = vision::rgb_to_huv(Rgb8{p[0], p[1], p[2]});
            // OpenCV's 8-bit paths use their own fixed-point rounding: one level apart at most.
            EXPECT_LE(circ_diff(q.h, hsv.at<cv::Vec3b>(y, x)[0]), 1);
            EXPECT_LE(std::abs(q.v - ycc.at<cv::Vec3b>(y, x)[1]), 1);
            EXPECT_LE(std::abs(q.u - ycc.at<cv::Vec3b>(y, x)[2]), 1);
        }
}

template <int W, int H>
vision::View<const Rgb8> rgb_view(const Image<Rgb8, W, H>& im) {
    return vision::view(im);
}

template <int W, int H>
void fill_random(Image<Rgb8, W, H>& im, int w, int h, std::mt19937& rng) {
    im.set_size(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            im.at(x, y) = Rgb8{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
                               static_cast<std::uint8_t>(rng())};
}

TEST(Resize, BoxMeanRoundedHalfUpForFactorsOneToFive) {
    std::mt19937 rng(4);
    static Image<Rgb8, 640, 480> src;
    static Image<Rgb8, 640, 480> dst;
    for (int f = 1; f <= 5; ++f) {
        fill_random(src, 160 + f - 1, 120 + f - 1, rng);  // leftovers are ignored
        dst.set_size(src.width / f, src.height / f);
        ASSERT_TRUE(vision::resize_box(vision::view(static_cast<const decltype(src)&>(src)), f, vision::view(dst)));
        for (int y = 0; y < dst.height; ++y)
            for (int x = 0; x < dst.width; ++x) {
                double s[3] = {0, 0, 0};
                for (int dy = 0; dy < f; ++dy)
                    for (int dx = 0; dx < f; ++dx) {
                        const Rgb8 p = src.at(x * f + dx, y * f + dy);
                        s[0] += p.r;
                        s[1] += p.g;
                        s[2] += p.b;
                    }
                const Rgb8 q = dst.at(x, y);
                ASSERT_EQ(q.r, static_cast<int>(std::floor(s[0] / (f * f) + 0.5))) << f;
                ASSERT_EQ(q.g, static_cast<int>(std::floor(s[1] / (f * f) + 0.5))) << f;
                ASSERT_EQ(q.b, static_cast<int>(std::floor(s[2] / (f * f) + 0.5))) << f;
            }
    }
}

TEST(Resize, WithinOneLevelOfOpenCVInterArea) {
    std::mt19937 rng(5);
    static Image<Rgb8, 160, 120> src;
    static Image<Rgb8, 80, 60> dst;
    fill_random(src, 160, 120, rng);
    dst.set_size(80, 60);
    ASSERT_TRUE(vision::resize_box(vision::view(static_cast<const decltype(src)&>(src)), 2, vision::view(dst)));
    cv::Mat m(120, 160, CV_8UC3, src.px, sizeof(Rgb8) * 160), r;
    cv::resize(m, r, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
    int worst = 0;
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const cv::Vec3b o = r.at<cv::Vec3b>(y, x);
            const Rgb8 q = dst.at(x, y);
            worst = std::max({worst, std::abs(o[0] - q.r), std::abs(o[1] - q.g), std::abs(o[2] - q.b)});
        }
    EXPECT_LE(worst, 1);  // OpenCV rounds exact halves to even, we round them up
}

TEST(Resize, SizeMismatchIsRefused) {
    static Image<Rgb8, 160, 120> src;
    static Image<Rgb8, 80, 60> dst;
    src.set_size(160, 120);
    dst.set_size(79, 60);
    EXPECT_FALSE(vision::resize_box(vision::view(static_cast<const decltype(src)&>(src)), 2, vision::view(dst)));
    dst.set_size(80, 60);
    EXPECT_FALSE(vision::resize_box(vision::view(static_cast<const decltype(src)&>(src)), 0, vision::view(dst)));
}

vision::Thresholds random_thresholds(std::mt19937& rng) {
    vision::Thresholds t;
    for (int k = 0; k < vision::kMaxClasses; ++k) {
        t.cls[k].enabled = rng() % 4 != 0;
        for (int c = 0; c < 6; ++c) {
            // Wide ranges so that classes fire often; about one in five wraps around (lo > hi).
            std::uint8_t a = static_cast<std::uint8_t>(rng() % 120), b = static_cast<std::uint8_t>(135 + rng() % 121);
            if (rng() % 5 == 0) std::swap(a, b);
            t.cls[k].lo[c] = a;
            t.cls[k].hi[c] = b;
        }
    }
    return t;
}

TEST(Classifiers, LinearAndBruceGiveIdenticalMaps) {
    std::mt19937 rng(6);
    static Image<Rgb8, 80, 60> rgb;
    static Image<Huv8, 80, 60> huv;
    static Image<std::uint8_t, 80, 60> a, b;
    vision::LinearClassifier lin;
    vision::BruceClassifier bru;
    long nonzero = 0;
    for (int it = 0; it < 300; ++it) {
        fill_random(rgb, 80, 60, rng);
        huv.set_size(80, 60);
        a.set_size(80, 60);
        b.set_size(80, 60);
        ASSERT_TRUE(vision::rgb_to_huv(vision::view(static_cast<const decltype(rgb)&>(rgb)), vision::view(huv)));
        const vision::Thresholds t = it == 0 ? vision::default_thresholds() : random_thresholds(rng);
        lin.configure(t);
        bru.configure(t);
        const auto crgb = vision::view(static_cast<const decltype(rgb)&>(rgb));
        const auto chuv = vision::view(static_cast<const decltype(huv)&>(huv));
        lin.classify(crgb, chuv, vision::view(a));
        bru.classify(crgb, chuv, vision::view(b));
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) {
                ASSERT_EQ(a.at(x, y), b.at(x, y)) << it << " at " << x << "," << y;
                nonzero += a.at(x, y) != 0;
            }
    }
    EXPECT_GT(nonzero, 10000);  // the comparison is not between two empty maps
}

TEST(Classifiers, DefaultThresholdsSeparateTheFieldColours) {
    vision::BruceClassifier c;
    c.configure(vision::default_thresholds());
    auto cls = [&](int r, int g, int b) {
        const Rgb8 p{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
        return c.classify_pixel(p, vision::rgb_to_huv(p));
    };
    for (float gain : {0.6f, 0.8f, 1.0f}) {
        auto s = [gain](int v) { return static_cast<int>(v * gain); };
        EXPECT_EQ(cls(s(250), s(130), s(20)), vision::kBall) << gain;   // orange
        EXPECT_EQ(cls(s(20), s(170), s(190)), vision::kGoal) << gain;   // cyan
        EXPECT_EQ(cls(s(130), s(40), s(150)), vision::kLine) << gain;   // purple
        EXPECT_EQ(cls(s(200), s(200), s(190)), 0) << gain;              // white wall
        EXPECT_EQ(cls(s(95), s(100), s(85)), 0) << gain;                // floor
        EXPECT_EQ(cls(s(40), s(160), s(40)), 0) << gain;                // green
        EXPECT_EQ(cls(s(230), s(220), s(40)), 0) << gain;               // yellow
    }
}

}  // namespace
