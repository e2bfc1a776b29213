// Calibration: thresholds derived from labelled synthetic frames classify held-out frames well,
// a hue range across red comes out wrapped, and bad labels are reported with their position.
#include <gtest/gtest.h>

#include <random>

#include "tests/vision/synth.hpp"
#include "vision/calibration.hpp"
#include "vision/resize.hpp"
#include "vision/vision_config.hpp"

namespace {

using namespace vision;

void labelled(const synth::Scene& s, std::uint32_t seed, Image<Rgb8, 80, 60>& rgb, Image<std::uint8_t, 80, 60>& lab) {
    static CaptureImage cap;
    synth::render(s, cap, 160, 120, seed);
    rgb.set_size(80, 60);
    lab.set_size(80, 60);
    resize_box(view(static_cast<const CaptureImage&>(cap)), 2, view(rgb));
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            // A work pixel is labelled only when its four capture pixels agree (edges ignored).
            const int t = synth::truth(s, 2 * x, 2 * y);
            const bool same = synth::truth(s, 2 * x + 1, 2 * y) == t && synth::truth(s, 2 * x, 2 * y + 1) == t &&
                              synth::truth(s, 2 * x + 1, 2 * y + 1) == t;
            lab.at(x, y) = same ? static_cast<std::uint8_t>(t) : kLabelIgnore;
        }
}

TEST(Calibration, DerivedThresholdsClassifyHeldOutFrames) {
    std::mt19937 rng(41);
    static Image<Rgb8, 80, 60> rgb;
    static Image<std::uint8_t, 80, 60> lab;
    static ThresholdCalibrator train, test;
    for (int i = 0; i < 40; ++i) {
        labelled(synth::random_scene(rng), i, rgb, lab);
        ASSERT_TRUE(train.add(view(static_cast<const decltype(rgb)&>(rgb)), view(static_cast<const decltype(lab)&>(lab))));
    }
    for (int i = 0; i < 20; ++i) {
        labelled(synth::random_scene(rng), 1000 + i, rgb, lab);
        ASSERT_TRUE(test.add(view(static_cast<const decltype(rgb)&>(rgb)), view(static_cast<const decltype(lab)&>(lab))));
    }
    const Thresholds t = train.derive(0.002, 6);
    // Without the margin, held-out recall drops (lighting gains outside the training frames).
    const Thresholds tight = train.derive(0.002, 0);
    EXPECT_LT(test.score(tight, 1).recall, test.score(t, 1).recall);
    for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(t.cls[k].enabled);
        const auto s = test.score(t, k);
        EXPECT_GT(s.labelled, 100) << k;
        EXPECT_GT(s.recall, 0.97) << k;
        EXPECT_GT(s.precision, 0.97) << k;
    }
    EXPECT_FALSE(t.cls[3].enabled);
}

TEST(Calibration, HueAcrossRedGivesAWrappedRange) {
    static Image<Rgb8, 80, 60> rgb;
    static Image<std::uint8_t, 80, 60> lab;
    rgb.set_size(80, 60);
    lab.set_size(80, 60);
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            // Reds from slightly magenta (hue ~250) to slightly orange (hue ~6).
            const int k = x % 8;
            rgb.at(x, y) = k < 4 ? Rgb8{200, 0, static_cast<std::uint8_t>(10 + 10 * k)} : Rgb8{200, static_cast<std::uint8_t>(5 * (k - 4)), 0};
            lab.at(x, y) = 1;
        }
    ThresholdCalibrator c;
    ASSERT_TRUE(c.add(view(static_cast<const decltype(rgb)&>(rgb)), view(static_cast<const decltype(lab)&>(lab))));
    const Thresholds t = c.derive(0);
    EXPECT_GT(t.cls[0].lo[3], t.cls[0].hi[3]);  // wrapped
    EXPECT_GT(t.cls[0].lo[3], 230);
    EXPECT_LT(t.cls[0].hi[3], 10);
    EXPECT_DOUBLE_EQ(c.score(t, 0).recall, 1.0);
}

TEST(Calibration, BadLabelIsReportedWithItsPosition) {
    static Image<Rgb8, 80, 60> rgb;
    static Image<std::uint8_t, 80, 60> lab;
    rgb.set_size(10, 10);
    lab.set_size(10, 10);
    for (auto& l : lab.px) l = 0;
    lab.at(3, 7) = 42;
    ThresholdCalibrator c;
    int bx = -1, by = -1;
    EXPECT_FALSE(c.add(view(static_cast<const decltype(rgb)&>(rgb)), view(static_cast<const decltype(lab)&>(lab)), &bx, &by));
    EXPECT_EQ(bx, 3);
    EXPECT_EQ(by, 7);
}

}  // namespace
