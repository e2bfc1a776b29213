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

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    int seqs = 0, frames = 0;
    std::uint32_t seed = 0;
    vision::VisionConfig base;
    std::string dump;
    hal::sim::SimConfig sc;
    Range gain{sc.camera.gain, sc.camera.gain}, noise{sc.camera.read_noise_dn, sc.camera.read_noise_dn};
};

// The command line into `o`: kGoOn, or the exit code (2 for usage, 1 for a bad file or range).
int parse_options(int argc, char** argv, Options& o) {
    if (argc < 4) return usage();
    if (!cli::int_arg("vision_accuracy", "SEQUENCES", argv[1], 1, 1000000, o.seqs) ||
        !cli::int_arg("vision_accuracy", "FRAMES", argv[2], 1, 1000000, o.frames) ||
        !cli::int_arg("vision_accuracy", "SEED", argv[3], 0, 4294967295LL, o.seed))
        return 2;
    for (int i = 4; i < argc; i += 2) {
        if (i + 1 >= argc) return usage();
        const std::string a = argv[i];
        if (a == "--config") {
            std::string err;
            if (!tools::load_vision_ini(argv[i + 1], o.base, err)) {
                std::fprintf(stderr, "vision_accuracy: %s\n", err.c_str());
                return 1;
            }
        } else if (a == "--dump") {
            o.dump = argv[i + 1];
        } else if (a == "--gain") {
            if (!parse_range("--gain", argv[i + 1], 0.0, true, o.gain)) return 1;
        } else if (a == "--noise") {
            if (!parse_range("--noise", argv[i + 1], 0.0, false, o.noise)) return 1;
        } else {
            return usage();
        }
    }
    return kGoOn;
}

// Pixel and object counts of one classifier, per class (ball, goal, line).
struct Tally {
    long tp[3] = {}, fn[3] = {}, fp[3] = {}, present[3] = {}, found[3] = {}, ghost[3] = {};
};

// A random robot pose that fits and a ball mostly in front of it; returns the turn per frame (rad).
double place(const hal::sim::WorldConfig& wc, std::mt19937& rng, hal::sim::SceneState& s) {
    std::uniform_real_distribution<double> u(0, 1);
    do {
        s.robot = hal::sim::Pose2{-80 + 160 * u(rng), -50 + 100 * u(rng), -M_PI + 2 * M_PI * u(rng)};
    } while (!hal::sim::World::robot_fits(wc, s.robot));
    do {
        // Mostly in front of the robot, so that the ball is often in view.
        const double r = 30 + 120 * u(rng), a = s.robot.theta_rad + (-0.6 + 1.2 * u(rng));
        s.ball_x_cm = s.robot.x_cm + r * std::cos(a);
        s.ball_y_cm = s.robot.y_cm + r * std::sin(a);
    } while (!hal::sim::World::ball_fits(wc, s.ball_x_cm, s.ball_y_cm) ||
             hal::sim::World::ball_clearance(wc, s.robot, s.ball_x_cm, s.ball_y_cm) < 1);
    return (u(rng) < 0.5 ? -1 : 1) * 0.03;  // rad per frame
}

// The capture and its work-size labels as PREFIX_NNNNN.png and PREFIX_NNNNN_labels.png.
bool dump_frame(const std::string& dump, std::int64_t index, const hal::CameraFrame& frame,
                const hal::sim::WorkLabelImage& work_labels) {
    cv::Mat bgr(120, 160, CV_8UC3), lab(60, 80, CV_8U);
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) {
            const vision::Rgb8 p = frame.image.at(x, y);
            bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
        }
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const int c = vision::resolve_class_bit(work_labels.at(x, y));
            lab.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(c < 0 ? 0 : c + 1);
        }
    char a[600], b[600];
    std::snprintf(a, sizeof a, "%s_%05lld.png", dump.c_str(), static_cast<long long>(index));
    std::snprintf(b, sizeof b, "%s_%05lld_labels.png", dump.c_str(), static_cast<long long>(index));
    if (!cv::imwrite(a, bgr) || !cv::imwrite(b, lab)) {
        std::fprintf(stderr, "vision_accuracy: cannot write %s\n", a);
        return false;
    }
    return true;
}

// One frame's class map against the truth labels, into the tally.
void score_frame(vision::Pipeline& pipe, const vision::Percept& out, const hal::sim::WorkLabelImage& work_labels,
                 Tally& n) {
    const vision::View<const std::uint8_t> map = pipe.class_map();
    long truth_px[3] = {};
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const std::uint8_t t = work_labels.at(x, y), c = map.at(x, y);
            for (int k = 0; k < 3; ++k) {
                const bool in = (c >> k) & 1, lab = (t >> k) & 1;
                n.tp[k] += in && lab;
                n.fn[k] += !in && lab;
                n.fp[k] += in && !lab;
                truth_px[k] += lab;
            }
        }
    const bool seen[3] = {out.ball.seen, out.goal.seen, out.line_seen};
    for (int k = 0; k < 3; ++k) {
        if (truth_px[k] >= 10) {
            n.present[k]++;
            n.found[k] += seen[k];
        } else if (truth_px[k] == 0 && seen[k]) {
            n.ghost[k]++;
        }
    }
}

// Frame buffers of the run, allocated once (too large for the stack).
struct Buffers {
    std::unique_ptr<hal::CameraFrame> frame = std::make_unique<hal::CameraFrame>();
    std::unique_ptr<hal::sim::LabelImage> labels = std::make_unique<hal::sim::LabelImage>();
    std::unique_ptr<hal::sim::WorkLabelImage> work_labels = std::make_unique<hal::sim::WorkLabelImage>();
};

// Every sequence through classifier number m (the first also dumps): false on an error.
bool evaluate(const Options& o, int m, vision::ClassifierKind kind, hal::sim::World& world,
              const std::vector<hal::sim::CameraSimConfig>& looks, Buffers& buf, Tally& n) {
    auto pipe = std::make_unique<vision::Pipeline>();
    vision::VisionConfig cfg = o.base;
    cfg.camera = o.sc.camera.model;
    cfg.classifier = kind;
    const char* perr = nullptr;
    if (!pipe->init(cfg, &perr)) {
        std::fprintf(stderr, "vision_accuracy: %s\n", perr);
        return false;
    }
    std::mt19937 rng(o.seed);
    std::int64_t index = 0;
    for (int q = 0; q < o.seqs; ++q) {
        // Init-time for this tool: a camera per placement carries its gain and noise tables.
        auto cam = std::make_unique<hal::sim::SimCamera>(world, looks[static_cast<std::size_t>(q)]);
        hal::sim::SceneState s;
        const double turn = place(o.sc.world, rng, s);
        for (int i = 0; i < o.frames; ++i, ++index) {
            s.robot.theta_rad += turn;
            cam->render_scene(s, index, index * o.sc.camera.frame_period_us, *buf.frame, buf.labels.get());
            hal::sim::downsample_labels(*buf.labels, *buf.work_labels);
            if (m == 0 && !o.dump.empty() && !dump_frame(o.dump, index, *buf.frame, *buf.work_labels)) return false;
            vision::Percept out;
            pipe->process(vision::view(static_cast<const vision::CaptureImage&>(buf.frame->image)), index, out);
            score_frame(*pipe, out, *buf.work_labels, n);
        }
    }
    return true;
}

int run(const Options& o) {
    auto world = std::make_unique<hal::sim::World>(o.sc.world);

    // Lighting and noise of each placement, drawn once so all classifiers see the same frames.
    std::vector<hal::sim::CameraSimConfig> looks(static_cast<std::size_t>(o.seqs), o.sc.camera);
    {
        std::mt19937 crng(o.seed ^ 0x9E3779B9u);
        std::uniform_real_distribution<double> u(0, 1);
        for (hal::sim::CameraSimConfig& c : looks) {
            c.gain = o.gain.lo + (o.gain.hi - o.gain.lo) * u(crng);
            c.read_noise_dn = o.noise.lo + (o.noise.hi - o.noise.lo) * u(crng);
        }
    }
    Buffers buf;
    const vision::ClassifierKind kinds[3] = {vision::ClassifierKind::linear, vision::ClassifierKind::bruce,
                                             vision::ClassifierKind::alife};
    const char* names[3] = {"linear", "bruce", "alife"};
    const char* cls[3] = {"ball", "goal", "line"};
    std::printf("%d sequences x %d frames, seed %u, gain %g:%g, read noise %g:%g DN\n", o.seqs, o.frames, o.seed,
                o.gain.lo, o.gain.hi, o.noise.lo, o.noise.hi);
    std::printf("classifier  class  recall  precision  IoU     found/present (>= 10 px)  false objects\n");
    for (int m = 0; m < 3; ++m) {
        Tally n;
        if (!evaluate(o, m, kinds[m], *world, looks, buf, n)) return 1;
        // IoU over the pooled pixels of all frames (TP / (TP + FP + FN)), so frames with much of a
        // class weigh more than frames with a few pixels of it.
        for (int k = 0; k < 3; ++k)
            std::printf("%-10s  %-5s  %.4f  %.4f     %.4f  %5ld/%-5ld                 %ld\n", names[m], cls[k],
                        n.tp[k] + n.fn[k] ? static_cast<double>(n.tp[k]) / (n.tp[k] + n.fn[k]) : 0.0,
                        n.tp[k] + n.fp[k] ? static_cast<double>(n.tp[k]) / (n.tp[k] + n.fp[k]) : 0.0,
                        n.tp[k] + n.fp[k] + n.fn[k]
                            ? static_cast<double>(n.tp[k]) / (n.tp[k] + n.fp[k] + n.fn[k]) : 0.0,
                        n.found[k], n.present[k], n.ghost[k]);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
