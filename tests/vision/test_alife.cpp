// Artificial Life classifier: deterministic per seed, marks only true class pixels, one agent
// per pixel, and finds the ball in frame sequences (recall against Bruce's full map).
#include <gtest/gtest.h>

#include <random>

#include "tests/vision/synth.hpp"
#include "vision/alife.hpp"
#include "vision/huv.hpp"
#include "vision/pipeline.hpp"
#include "vision/resize.hpp"
#include "vision/vision_config.hpp"

namespace {

using namespace vision;

struct Work {
    Image<Rgb8, 80, 60> rgb;
    Image<Huv8, 80, 60> huv;
    View<const Rgb8> crgb() const { return view(rgb); }
    View<const Huv8> chuv() const { return view(huv); }
};

// A ball rolling across the image while the robot's view is otherwise still: a video.
void frame(int i, Work& w, synth::Scene& s) {
    static CaptureImage cap;
    s.ball_x = 20 + 1.5f * i;
    s.ball_y = 70 + 10 * std::sin(i * 0.1f);
    s.ball_r = 12;
    synth::render(s, cap, 160, 120, static_cast<std::uint32_t>(i));
    w.rgb.set_size(80, 60);
    w.huv.set_size(80, 60);
    resize_box(view(static_cast<const CaptureImage&>(cap)), 2, view(w.rgb));
    rgb_to_huv(w.crgb(), view(w.huv));
}

TEST(Alife, SameSeedSameMapsOtherSeedOtherMaps) {
    static AlifeClassifier a, b, c;
    a.configure(default_thresholds());
    b.configure(default_thresholds());
    c.configure(default_thresholds());
    a.set_params(7, 2500, 1);
    b.set_params(7, 2500, 1);
    c.set_params(8, 2500, 1);
    static Work w;
    static Image<std::uint8_t, 80, 60> ma, mb, mc;
    ma.set_size(80, 60);
    mb.set_size(80, 60);
    mc.set_size(80, 60);
    synth::Scene s;
    int differ = 0;
    for (int i = 0; i < 20; ++i) {
        frame(i, w, s);
        a.classify(w.crgb(), w.chuv(), view(ma));
        b.classify(w.crgb(), w.chuv(), view(mb));
        c.classify(w.crgb(), w.chuv(), view(mc));
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) {
                ASSERT_EQ(ma.at(x, y), mb.at(x, y)) << i;
                differ += ma.at(x, y) != mc.at(x, y);
            }
    }
    EXPECT_GT(differ, 0);
}

TEST(Alife, MarksOnlyClassPixelsOneAgentEach) {
    static AlifeClassifier a;
    a.configure(default_thresholds());
    a.set_params(3, 2500, 1);
    BruceClassifier b;
    b.configure(default_thresholds());
    static Work w;
    static Image<std::uint8_t, 80, 60> m, ref;
    m.set_size(80, 60);
    ref.set_size(80, 60);
    synth::Scene s;
    for (int i = 0; i < 30; ++i) {
        frame(i, w, s);
        a.classify(w.crgb(), w.chuv(), view(m));
        b.classify(w.crgb(), w.chuv(), view(ref));
        int marked = 0;
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) {
                if (m.at(x, y) == 0) continue;
                ++marked;
                ASSERT_EQ(m.at(x, y), ref.at(x, y)) << "frame " << i << " at " << x << "," << y;
            }
        // Every "+" agent marks a distinct pixel: agents never share one.
        EXPECT_EQ(marked, a.num_plus()) << i;
        EXPECT_EQ(a.num_agents(), 2500);
    }
}

TEST(Alife, RecallOfTheBallGrowsOverFramesAndTheBallIsFound) {
    VisionConfig cfg;
    cfg.classifier = ClassifierKind::alife;
    cfg.alife_seed = 5;
    static Pipeline p;
    ASSERT_TRUE(p.init(cfg));
    BruceClassifier b;
    b.configure(default_thresholds());
    static Image<std::uint8_t, 80, 60> ref;
    ref.set_size(80, 60);
    static CaptureImage cap;
    synth::Scene s;
    double recall_first = 0, recall_late = 0;
    int late = 0, found = 0;
    for (int i = 0; i < 60; ++i) {
        s.ball_x = 20 + 1.5f * i;
        s.ball_y = 70 + 10 * std::sin(i * 0.1f);
        s.ball_r = 12;
        synth::render(s, cap, 160, 120, static_cast<std::uint32_t>(i));
        Percept out;
        p.process(view(static_cast<const CaptureImage&>(cap)), i, out);
        b.classify(p.work_rgb(), p.work_huv(), view(ref));
        int ball = 0, hit = 0;
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x)
                if (ref.at(x, y) & kBall) {
                    ++ball;
                    hit += (p.class_map().at(x, y) & kBall) != 0;
                }
        ASSERT_GT(ball, 50);
        const double r = static_cast<double>(hit) / ball;
        if (i == 0) recall_first = r;
        if (i >= 10) {
            recall_late += r;
            ++late;
            found += out.ball.seen;
        }
    }
    recall_late /= late;
    std::printf("alife ball recall: first frame %.3f, frames 10..59 mean %.3f, found %d/%d\n",
                recall_first, recall_late, found, late);
    // Random placement covers ~2500/4800 of the ball; gathering must do clearly better.
    EXPECT_GT(recall_late, recall_first + 0.1);
    EXPECT_GT(recall_late, 0.65);  // measured 0.71 with seed 5 (docs/vision.md)
    EXPECT_EQ(found, late);
}

TEST(Alife, EveryMovementRuleIsUsed) {
    // Fewer agents than usual and isolated orange dots besides the ball, so that agents also
    // meet the lonely cases (random walk, staying on a lone candidate).
    static AlifeClassifier a;
    a.configure(default_thresholds());
    a.set_params(9, 600, 1);
    static Work w;
    static Image<std::uint8_t, 80, 60> m;
    m.set_size(80, 60);
    synth::Scene s;
    std::uint32_t seen[AlifeClassifier::kMoveKinds] = {};
    for (int i = 0; i < 30; ++i) {
        frame(i, w, s);
        for (int y = 2; y < 60; y += 6)
            for (int x = 2; x < 80; x += 6) {
                w.rgb.at(x, y) = Rgb8{240, 120, 20};
                w.huv.at(x, y) = rgb_to_huv(w.rgb.at(x, y));
            }
        a.classify(w.crgb(), w.chuv(), view(m));
        for (int k = 0; k < AlifeClassifier::kMoveKinds; ++k) seen[k] += a.move_count(static_cast<AlifeClassifier::Move>(k));
    }
    for (int k = 0; k < AlifeClassifier::kMoveKinds; ++k) EXPECT_GT(seen[k], 0u) << "rule " << k;
}

TEST(Alife, OversizeImageGivesAnEmptyMapAndIsCounted) {
    static AlifeClassifier a;
    a.configure(default_thresholds());
    static Image<Rgb8, 200, 100> rgb;
    static Image<Huv8, 200, 100> huv;
    static Image<std::uint8_t, 200, 100> m;
    rgb.set_size(200, 100);
    huv.set_size(200, 100);
    m.set_size(200, 100);
    for (int i = 0; i < 200 * 100; ++i) m.px[i] = 9;
    a.classify(view(static_cast<const decltype(rgb)&>(rgb)), view(static_cast<const decltype(huv)&>(huv)), view(m));
    EXPECT_EQ(a.oversize_frames(), 1u);
    for (int i = 0; i < 200 * 100; ++i) ASSERT_EQ(m.px[i], 0);
}

}  // namespace
