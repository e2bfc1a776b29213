// vision_accuracy: pixel recall/precision/IoU and object detection of the three classifiers
// against the simulator's ground truth labels (hal/sim), on video-like sequences over random
// poses, optionally under lighting gain and read noise drawn per placement (Table 4.1 accuracy).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tools/cli/args.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "tools/vision_tool_io.hpp"
#include "vision/pipeline.hpp"
#include "vision/regions.hpp"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: vision_accuracy SEQUENCES FRAMES SEED [--config FILE.ini] [--dump PREFIX]\n"
                 "                       [--gain LO:HI] [--noise LO:HI]\n"
                 "  SEQUENCES random robot/ball placements, each FRAMES frames while the robot\n"
                 "  turns on the spot (so ALife agents persist); ground truth = the renderer's labels,\n"
                 "  2x2 majority at work size. --dump writes every frame's capture and label PNG\n"
                 "  (PREFIX_NNNNN.png, PREFIX_NNNNN_labels.png: 0 none, 1 ball, 2 goal, 3 line) for\n"
                 "  tools/calibrate.\n"
                 "  --gain LO:HI  lighting gain per placement, uniform in [LO, HI] (a single value\n"
                 "                fixes it; default: the simulator's camera.gain, 1). Slow drift and\n"
                 "                vignetting stay on top of it.\n"
                 "  --noise LO:HI Gaussian read noise sigma (8-bit DN) per placement, uniform in\n"
                 "                [LO, HI] (default: camera.read_noise_dn, 2). Shot noise unchanged.\n"
                 "  Gain and noise come from their own stream of SEED, so the placements are the\n"
                 "  same with or without them and every classifier sees the same frames.\n");
    return 2;
}

struct Range {
    double lo, hi;
};

// "V" or "LO:HI" with lo <= hi and lo >= min_lo (strictly above when strict). false with a
// message naming the option and the text otherwise.
bool parse_range(const char* opt, const char* text, double min_lo, bool strict, Range& out) {
    const std::string t = text;
    const std::size_t colon = t.find(':');
    const std::string a = t.substr(0, colon), b = colon == std::string::npos ? a : t.substr(colon + 1);
    char* end = nullptr;
    const double lo = std::strtod(a.c_str(), &end);
    const bool a_ok = !a.empty() && *end == '\0';
    const double hi = std::strtod(b.c_str(), &end);
    const bool b_ok = !b.empty() && *end == '\0';
    if (!a_ok || !b_ok || !std::isfinite(lo) || !std::isfinite(hi)) {
        std::fprintf(stderr, "vision_accuracy: %s '%s': expected a number or LO:HI\n", opt, text);
        return false;
    }
    if (lo > hi || (strict ? !(lo > min_lo) : !(lo >= min_lo))) {
        std::fprintf(stderr, "vision_accuracy: %s '%s': need LO <= HI and LO %s %g\n", opt, text,
                     strict ? ">" : ">=", min_lo);
        return false;
    }
    out = Range{lo, hi};
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) return usage();
    int seqs = 0, frames = 0;
    std::uint32_t seed = 0;
    if (!cli::int_arg("vision_accuracy", "SEQUENCES", argv[1], 1, 1000000, seqs) ||
        !cli::int_arg("vision_accuracy", "FRAMES", argv[2], 1, 1000000, frames) ||
        !cli::int_arg("vision_accuracy", "SEED", argv[3], 0, 4294967295LL, seed))
        return 2;
    vision::VisionConfig base;
    std::string dump;
    hal::sim::SimConfig sc;
    Range gain{sc.camera.gain, sc.camera.gain}, noise{sc.camera.read_noise_dn, sc.camera.read_noise_dn};
    for (int i = 4; i < argc; i += 2) {
        if (i + 1 >= argc) return usage();
        const std::string a = argv[i];
        if (a == "--config") {
            std::string err;
            if (!tools::load_vision_ini(argv[i + 1], base, err)) {
                std::fprintf(stderr, "vision_accuracy: %s\n", err.c_str());
                return 1;
            }
        } else if (a == "--dump") {
            dump = argv[i + 1];
        } else if (a == "--gain") {
            if (!parse_range("--gain", argv[i + 1], 0.0, true, gain)) return 1;
        } else if (a == "--noise") {
            if (!parse_range("--noise", argv[i + 1], 0.0, false, noise)) return 1;
        } else {
            return usage();
        }
    }
    auto world = std::make_unique<hal::sim::World>(sc.world);
    base.camera = sc.camera.model;

    // Lighting and noise of each placement, drawn once so all classifiers see the same frames.
    std::vector<hal::sim::CameraSimConfig> looks(static_cast<std::size_t>(seqs), sc.camera);
    {
        std::mt19937 crng(seed ^ 0x9E3779B9u);
        std::uniform_real_distribution<double> u(0, 1);
        for (hal::sim::CameraSimConfig& c : looks) {
            c.gain = gain.lo + (gain.hi - gain.lo) * u(crng);
            c.read_noise_dn = noise.lo + (noise.hi - noise.lo) * u(crng);
        }
    }
    auto frame = std::make_unique<hal::CameraFrame>();
    auto labels = std::make_unique<hal::sim::LabelImage>();
    auto work_labels = std::make_unique<hal::sim::WorkLabelImage>();

    const vision::ClassifierKind kinds[3] = {vision::ClassifierKind::linear, vision::ClassifierKind::bruce,
                                             vision::ClassifierKind::alife};
    const char* names[3] = {"linear", "bruce", "alife"};
    const char* cls[3] = {"ball", "goal", "line"};
    std::printf("%d sequences x %d frames, seed %u, gain %g:%g, read noise %g:%g DN\n", seqs, frames, seed,
                gain.lo, gain.hi, noise.lo, noise.hi);
    std::printf("classifier  class  recall  precision  IoU     found/present (>= 10 px)  false objects\n");
    for (int m = 0; m < 3; ++m) {
        auto pipe = std::make_unique<vision::Pipeline>();
        vision::VisionConfig cfg = base;
        cfg.classifier = kinds[m];
        const char* perr = nullptr;
        if (!pipe->init(cfg, &perr)) {
            std::fprintf(stderr, "vision_accuracy: %s\n", perr);
            return 1;
        }
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0, 1);
        long tp[3] = {}, fn[3] = {}, fp[3] = {}, present[3] = {}, found[3] = {}, ghost[3] = {};
        std::int64_t index = 0;
        for (int q = 0; q < seqs; ++q) {
            // Init-time for this tool: a camera per placement carries its gain and noise tables.
            auto cam = std::make_unique<hal::sim::SimCamera>(*world, looks[static_cast<std::size_t>(q)]);
            hal::sim::SceneState s;
            do {
                s.robot = hal::sim::Pose2{-80 + 160 * u(rng), -50 + 100 * u(rng), -M_PI + 2 * M_PI * u(rng)};
            } while (!hal::sim::World::robot_fits(sc.world, s.robot));
            do {
                // Mostly in front of the robot, so that the ball is often in view.
                const double r = 30 + 120 * u(rng), a = s.robot.theta_rad + (-0.6 + 1.2 * u(rng));
                s.ball_x_cm = s.robot.x_cm + r * std::cos(a);
                s.ball_y_cm = s.robot.y_cm + r * std::sin(a);
            } while (!hal::sim::World::ball_fits(sc.world, s.ball_x_cm, s.ball_y_cm) ||
                     hal::sim::World::ball_clearance(sc.world, s.robot, s.ball_x_cm, s.ball_y_cm) < 1);
            const double turn = (u(rng) < 0.5 ? -1 : 1) * 0.03;  // rad per frame
            for (int i = 0; i < frames; ++i, ++index) {
                s.robot.theta_rad += turn;
                cam->render_scene(s, index, index * sc.camera.frame_period_us, *frame, labels.get());
                hal::sim::downsample_labels(*labels, *work_labels);
                if (m == 0 && !dump.empty()) {
                    cv::Mat bgr(120, 160, CV_8UC3), lab(60, 80, CV_8U);
                    for (int y = 0; y < 120; ++y)
                        for (int x = 0; x < 160; ++x) {
                            const vision::Rgb8 p = frame->image.at(x, y);
                            bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
                        }
                    for (int y = 0; y < 60; ++y)
                        for (int x = 0; x < 80; ++x) {
                            const int c = vision::resolve_class_bit(work_labels->at(x, y));
                            lab.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(c < 0 ? 0 : c + 1);
                        }
                    char a[600], b[600];
                    std::snprintf(a, sizeof a, "%s_%05lld.png", dump.c_str(), static_cast<long long>(index));
                    std::snprintf(b, sizeof b, "%s_%05lld_labels.png", dump.c_str(), static_cast<long long>(index));
                    if (!cv::imwrite(a, bgr) || !cv::imwrite(b, lab)) {
                        std::fprintf(stderr, "vision_accuracy: cannot write %s\n", a);
                        return 1;
                    }
                }
                vision::Percept out;
                pipe->process(vision::view(static_cast<const vision::CaptureImage&>(frame->image)), index, out);
                const vision::View<const std::uint8_t> map = pipe->class_map();
                long truth_px[3] = {};
                for (int y = 0; y < map.height; ++y)
                    for (int x = 0; x < map.width; ++x) {
                        const std::uint8_t t = work_labels->at(x, y), c = map.at(x, y);
                        for (int k = 0; k < 3; ++k) {
                            const bool in = (c >> k) & 1, lab = (t >> k) & 1;
                            tp[k] += in && lab;
                            fn[k] += !in && lab;
                            fp[k] += in && !lab;
                            truth_px[k] += lab;
                        }
                    }
                const bool seen[3] = {out.ball.seen, out.goal.seen, out.line_seen};
                for (int k = 0; k < 3; ++k) {
                    if (truth_px[k] >= 10) {
                        present[k]++;
                        found[k] += seen[k];
                    } else if (truth_px[k] == 0 && seen[k]) {
                        ghost[k]++;
                    }
                }
            }
        }
        // IoU over the pooled pixels of all frames (TP / (TP + FP + FN)), so frames with much of a
        // class weigh more than frames with a few pixels of it.
        for (int k = 0; k < 3; ++k)
            std::printf("%-10s  %-5s  %.4f  %.4f     %.4f  %5ld/%-5ld                 %ld\n", names[m], cls[k],
                        tp[k] + fn[k] ? static_cast<double>(tp[k]) / (tp[k] + fn[k]) : 0.0,
                        tp[k] + fp[k] ? static_cast<double>(tp[k]) / (tp[k] + fp[k]) : 0.0,
                        tp[k] + fp[k] + fn[k] ? static_cast<double>(tp[k]) / (tp[k] + fp[k] + fn[k]) : 0.0,
                        found[k], present[k], ghost[k]);
    }
    return 0;
}
