// vision_synth: writes synthetic camera frames (tests/vision/synth.hpp scenes) with their
// per-pixel label PNGs at work size, as sample input for tools/perceive and tools/calibrate.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "tests/vision/synth.hpp"

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: vision_synth OUT_PREFIX COUNT SEED\n"
                             "  writes OUT_PREFIX_NNN.png (160x120) and OUT_PREFIX_NNN_labels.png (80x60;\n"
                             "  0 background, 1 ball, 2 goal, 3 line, 255 mixed pixels)\n");
        return 2;
    }
    const int count = std::atoi(argv[2]);
    std::mt19937 rng(static_cast<std::uint32_t>(std::atoi(argv[3])));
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
