// perceive: any image (PNG/PPM/...) -> the robot's perception image (thesis Figure 3.3: ball red,
// goal blue, line yellow) with the region boxes, and the Percept printed on stdout.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "tools/cli/args.hpp"
#include "tools/vision_tool_io.hpp"
#include "vision/pipeline.hpp"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: perceive IN_IMAGE OUT.png [--config FILE.ini] [--classifier linear|bruce|alife]\n"
                 "                [--scale N] [--frames N]\n"
                 "  The image is taken as the 160x120 capture: other sizes that are multiples of 80x60\n"
                 "  (same aspect) use the matching box factor; anything else is first resized to 160x120.\n"
                 "  --scale N   output pixels per work pixel (default 4)\n"
                 "  --frames N  run the pipeline N times on the image (ALife agents settle; default 1,\n"
                 "              10 for alife)\n");
    return 2;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    const char* in = nullptr;
    const char* out_path = nullptr;
    vision::VisionConfig cfg;
    int scale = 4, frames = -1;
};

// The command line into `o`: kGoOn, or the exit code (2 for usage, 1 for a bad file or classifier).
int parse_options(int argc, char** argv, Options& o) {
    if (argc < 3) return usage();
    o.in = argv[1];
    o.out_path = argv[2];
    const char* classifier = nullptr;
    for (int i = 3; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) return usage();
        if (a == "--config") {
            std::string err;
            if (!tools::load_vision_ini(argv[++i], o.cfg, err)) {
                std::fprintf(stderr, "perceive: %s\n", err.c_str());
                return 1;
            }
        } else if (a == "--classifier") {
            classifier = argv[++i];
        } else if (a == "--scale") {
            if (!cli::int_arg("perceive", "--scale", argv[++i], 1, 32, o.scale)) return 2;
        } else if (a == "--frames") {
            if (!cli::int_arg("perceive", "--frames", argv[++i], 1, 10000000, o.frames)) return 2;
        } else {
            return usage();
        }
    }
    if (classifier) {
        const char* err = nullptr;
        if (!vision::set_vision_key(o.cfg, "classifier", classifier, &err)) {
            std::fprintf(stderr, "perceive: --classifier: %s\n", err);
            return 1;
        }
    }
    if (o.frames < 0) o.frames = o.cfg.classifier == vision::ClassifierKind::alife ? 10 : 1;
    return kGoOn;
}

// The perception image: classes painted, background black (a pixel in several classes shows the
// one the regions use, lowest bit first), scaled up, with every region over its class's minimum
// area boxed in grey and the chosen objects in white.
cv::Mat perception_image(const vision::Pipeline& pipe, const vision::VisionConfig& cfg, const vision::Percept& p,
                         int scale) {
    const vision::View<const std::uint8_t> map = pipe.class_map();
    cv::Mat img(map.height, map.width, CV_8UC3, cv::Scalar(0, 0, 0));
    const cv::Vec3b colours[3] = {{0, 0, 255}, {255, 0, 0}, {0, 255, 255}};  // BGR: red, blue, yellow
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const int c = vision::resolve_class_bit(map.at(x, y));
            if (c >= 0 && c < 3) img.at<cv::Vec3b>(y, x) = colours[c];
        }
    cv::Mat big;
    cv::resize(img, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
    const vision::RegionFinder& rf = pipe.regions();
    for (int k = 0; k < rf.num_regions(); ++k) {
        const vision::Region& g = rf.regions()[k];
        if (g.cls >= 3 || g.area < cfg.min_area_px[g.cls]) continue;
        cv::rectangle(big, cv::Point(g.x0 * scale, g.y0 * scale),
                      cv::Point((g.x1 + 1) * scale - 1, (g.y1 + 1) * scale - 1), cv::Scalar(128, 128, 128), 1);
    }
    const vision::ObjectObservation* objs[3] = {&p.ball, &p.goal, &p.line};
    for (const vision::ObjectObservation* o : objs)
        if (o->seen)
            cv::rectangle(big, cv::Point(o->x0 * scale, o->y0 * scale),
                          cv::Point((o->x1 + 1) * scale - 1, (o->y1 + 1) * scale - 1), cv::Scalar(255, 255, 255), 1);
    return big;
}

// The Percept in words on stdout.
void print_percept(vision::Pipeline& pipe, const vision::Percept& p) {
    const vision::View<const std::uint8_t> map = pipe.class_map();
    const vision::ObjectObservation* objs[3] = {&p.ball, &p.goal, &p.line};
    const char* names[3] = {"ball", "goal", "line"};
    std::printf("classifier %s, work image %dx%d, %d regions, run overflows %u, region overflows %u\n",
                pipe.classifier().name(), map.width, map.height, pipe.regions().num_regions(), p.run_overflows,
                p.region_overflows);
    for (int i = 0; i < 3; ++i) {
        const vision::ObjectObservation& o = *objs[i];
        if (!o.seen) {
            std::printf("%s: not seen\n", names[i]);
            continue;
        }
        std::printf("%s: area %d px, centroid (%.1f, %.1f), box (%d,%d)-(%d,%d), bearing %.1f deg", names[i],
                    o.area_px, o.cx, o.cy, o.x0, o.y0, o.x1, o.y1, o.bearing_deg);
        if (o.range_ok) std::printf(", distance %.1f cm", o.distance_cm);
        std::printf("\n");
    }
    if (p.line_seen) {
        const vision::LineFeatures& l = p.line_features;
        std::printf("line features: roundness %.4f compactness %.4f convexity %.4f phi %.4f contlength %.3f "
                    "meanlength %.3f srRow2 %.0f srCol2 %.0f icRow %.0f icCol %.0f icRadius %.2f\n",
                    l.roundness, l.compactness, l.convexity, l.phi, l.cont_length, l.mean_length, l.sr_row2,
                    l.sr_col2, l.ic_row, l.ic_col, l.ic_radius);
    }
}

int run(Options& o) {
    vision::VisionConfig& cfg = o.cfg;
    std::string err;
    cv::Mat rgb = tools::read_rgb(o.in, err);
    if (rgb.empty()) {
        std::fprintf(stderr, "perceive: %s\n", err.c_str());
        return 1;
    }
    const int f = rgb.cols / vision::kWorkWidth;
    if (rgb.cols % vision::kWorkWidth == 0 && rgb.rows == f * vision::kWorkHeight && f >= 1 && f <= 8) {
        cfg.resize_factor = f;
    } else {
        std::fprintf(stderr, "perceive: %s is %dx%d; resized to 160x120 first\n", o.in, rgb.cols, rgb.rows);
        cv::Mat small;
        cv::resize(rgb, small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
        rgb = small;
        cfg.resize_factor = 2;
    }
    auto pipe = std::make_unique<vision::Pipeline>();
    const char* perr = nullptr;
    if (!pipe->init(cfg, &perr)) {
        std::fprintf(stderr, "perceive: %s\n", perr);
        return 1;
    }
    vision::Percept p;
    for (int i = 0; i < o.frames; ++i) pipe->process(tools::as_view(rgb), i, p);
    if (!cv::imwrite(o.out_path, perception_image(*pipe, cfg, p, o.scale))) {
        std::fprintf(stderr, "perceive: cannot write %s\n", o.out_path);
        return 1;
    }
    print_percept(*pipe, p);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
