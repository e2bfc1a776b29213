// vision_synth: writes synthetic camera frames (tests/vision/synth.hpp scenes) with their
// per-pixel label PNGs at work size, as sample input for tools/perceive and tools/calibrate.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "tools/cli/args.hpp"
#include "tests/vision/synth.hpp"
#include "vision/pipeline.hpp"

namespace {

// Pixel accuracy of each classifier against the scenes' ground truth (work pixels whose four
// capture pixels agree), over a video-like sequence so that the ALife agents persist.
int accuracy(int count, std::uint32_t seed) {
    const vision::ClassifierKind kinds[3] = {vision::ClassifierKind::linear, vision::ClassifierKind::bruce,
                                             vision::ClassifierKind::alife};
    const char* names[3] = {"linear", "bruce", "alife"};
    const char* cls[3] = {"ball", "goal", "line"};
    auto cap = std::make_unique<vision::CaptureImage>();
    std::printf("classifier  class  recall  precision  object_found\n");
    for (int m = 0; m < 3; ++m) {
        auto p = std::make_unique<vision::Pipeline>();
        vision::VisionConfig cfg;
        cfg.classifier = kinds[m];
        p->init(cfg);
        std::mt19937 rng(seed);
        long tp[3] = {}, fn[3] = {}, fp[3] = {}, present[3] = {}, found[3] = {};
        synth::Scene s = synth::random_scene(rng);
        for (int i = 0; i < count; ++i) {
            if (i % 20 == 0) s = synth::random_scene(rng);  // a new scene every 20 frames
            s.ball_x += 1.0f;                                   // the ball rolls
            synth::render(s, *cap, 160, 120, static_cast<std::uint32_t>(rng()));
            vision::Percept out;
            p->process(vision::view(static_cast<const vision::CaptureImage&>(*cap)), i, out);
            const vision::View<const std::uint8_t> map = p->class_map();
            long truth_px[3] = {};
            for (int y = 0; y < 60; ++y)
                for (int x = 0; x < 80; ++x) {
                    const int t = synth::truth(s, 2 * x, 2 * y);
                    if (synth::truth(s, 2 * x + 1, 2 * y) != t || synth::truth(s, 2 * x, 2 * y + 1) != t ||
                        synth::truth(s, 2 * x + 1, 2 * y + 1) != t)
                        continue;  // mixed pixel: no ground truth
                    for (int k = 0; k < 3; ++k) {
                        const bool in = (map.at(x, y) >> k) & 1, lab = t == k + 1;
                        tp[k] += in && lab;
                        fn[k] += !in && lab;
                        fp[k] += in && !lab;
                        truth_px[k] += lab;
                    }
                }
            const bool seen[3] = {out.ball.seen, out.goal.seen, out.line_seen};
            for (int k = 0; k < 3; ++k)
                if (truth_px[k] >= 20) {
                    present[k]++;
                    found[k] += seen[k];
                }
        }
        for (int k = 0; k < 3; ++k)
            std::printf("%-10s  %-5s  %.4f  %.4f     %ld/%ld\n", names[m], cls[k],
                        tp[k] + fn[k] ? static_cast<double>(tp[k]) / (tp[k] + fn[k]) : 0.0,
                        tp[k] + fp[k] ? static_cast<double>(tp[k]) / (tp[k] + fp[k]) : 0.0, found[k], present[k]);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::string(argv[1]) == "--accuracy") {
        int n = 0;
        std::uint32_t s = 0;
        if (!cli::int_arg("vision_synth", "COUNT", argv[2], 1, 1000000, n) ||
            !cli::int_arg("vision_synth", "SEED", argv[3], 0, 4294967295LL, s))
            return 2;
        return accuracy(n, s);
    }
    if (argc != 4) {
        std::fprintf(stderr, "usage: vision_synth OUT_PREFIX COUNT SEED\n"
                             "  writes OUT_PREFIX_NNN.png (160x120) and OUT_PREFIX_NNN_labels.png (80x60;\n"
                             "  0 background, 1 ball, 2 goal, 3 line, 255 mixed pixels)\n"
                             "       vision_synth --accuracy COUNT SEED\n"
                             "  pixel recall/precision of the three classifiers on COUNT synthetic frames\n");
        return 2;
    }
    int count = 0;
    std::uint32_t seed = 0;
    if (!cli::int_arg("vision_synth", "COUNT", argv[2], 1, 1000000, count) ||
        !cli::int_arg("vision_synth", "SEED", argv[3], 0, 4294967295LL, seed))
        return 2;
    std::mt19937 rng(seed);
    auto cap = std::make_unique<vision::CaptureImage>();
    for (int i = 0; i < count; ++i) {
        const synth::Scene s = synth::random_scene(rng);
        synth::render(s, *cap, 160, 120, static_cast<std::uint32_t>(rng()));
        cv::Mat bgr(120, 160, CV_8UC3), lab(60, 80, CV_8U);
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x) {
                const vision::Rgb8 p = cap->at(x, y);
                bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
            }
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) {
                const int t = synth::truth(s, 2 * x, 2 * y);
                const bool same = synth::truth(s, 2 * x + 1, 2 * y) == t && synth::truth(s, 2 * x, 2 * y + 1) == t &&
                                  synth::truth(s, 2 * x + 1, 2 * y + 1) == t;
                lab.at<std::uint8_t>(y, x) = same ? static_cast<std::uint8_t>(t) : 255;
            }
        char name[512];
        std::snprintf(name, sizeof name, "%s_%03d.png", argv[1], i);
        char lname[512];
        std::snprintf(lname, sizeof lname, "%s_%03d_labels.png", argv[1], i);
        if (!cv::imwrite(name, bgr) || !cv::imwrite(lname, lab)) {
            std::fprintf(stderr, "vision_synth: cannot write %s\n", name);
            return 1;
        }
    }
    return 0;
}
