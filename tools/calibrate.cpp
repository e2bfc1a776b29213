// calibrate: labelled sample images (image + per-pixel label PNG) -> the [vision] threshold
// section of the INI file, with per-class recall and precision on the samples.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "tools/cli/args.hpp"
#include "tools/vision_tool_io.hpp"
#include "vision/calibration.hpp"
#include "vision/resize.hpp"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: calibrate OUT.ini IMAGE LABELS [IMAGE LABELS ...] [--tail F] [--margin N]\n"
                 "                 [--config BASE.ini]\n"
                 "  LABELS: an 8-bit grey PNG with 0 = background, 1 = ball, 2 = goal, 3 = line,\n"
                 "  255 = ignore; or a colour PNG painted like the perception image (red ball,\n"
                 "  blue goal, yellow line, black background, white = ignore). LABELS is the\n"
                 "  work size (80x60) and IMAGE the same size or twice it (box-resized), or both\n"
                 "  the same size.\n"
                 "  --tail F    share of each class's samples cut at each end per channel (0.002)\n"
                 "  --margin N  levels added on both sides of every range (6)\n"
                 "  --config    start from this INI's [vision] keys (the classifier, min areas...)\n"
                 "  OUT.ini - writes to stdout.\n");
    return 2;
}

// Label map from a PNG; "" on success, else the message.
std::string read_labels(const char* path, cv::Mat& out) {
    cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (m.empty()) return std::string(path) + ": cannot read as an image";
    if (m.depth() != CV_8U) return std::string(path) + ": labels must be 8-bit";
    out.create(m.rows, m.cols, CV_8U);
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x) {
            std::uint8_t l;
            if (m.channels() == 1) {
                l = m.at<std::uint8_t>(y, x);
                if (l > 3 && l != vision::kLabelIgnore)
                    return std::string(path) + ": pixel (" + std::to_string(x) + "," + std::to_string(y) +
                           ") has label " + std::to_string(l) + " (0..3 or 255 expected)";
            } else if (m.channels() == 3 || m.channels() == 4) {
                const std::uint8_t* p = m.ptr<std::uint8_t>(y) + x * m.channels();  // B G R (A)
                const int b = p[0], g = p[1], r = p[2];
                if (r == 0 && g == 0 && b == 0) l = 0;
                else if (r == 255 && g == 0 && b == 0) l = 1;
                else if (r == 0 && g == 0 && b == 255) l = 2;
                else if (r == 255 && g == 255 && b == 0) l = 3;
                else if (r == 255 && g == 255 && b == 255) l = vision::kLabelIgnore;
                else
                    return std::string(path) + ": pixel (" + std::to_string(x) + "," + std::to_string(y) +
                           ") colour (" + std::to_string(r) + "," + std::to_string(g) + "," + std::to_string(b) +
                           ") is not a label colour";
            } else {
                return std::string(path) + ": labels must have 1, 3 or 4 channels";
            }
            out.at<std::uint8_t>(y, x) = l;
        }
    return "";
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    const char* out_path = nullptr;
    std::vector<std::pair<const char*, const char*>> pairs;  // image, labels
    double tail = 0.002;
    int margin = 6;
    vision::VisionConfig cfg;
};

// The command line into `o`: kGoOn, or the exit code (2 for usage, 1 for a bad config file).
int parse_options(int argc, char** argv, Options& o) {
    if (argc < 4) return usage();
    o.out_path = argv[1];
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--tail" && i + 1 < argc) {
            if (!cli::real_arg("calibrate", "--tail", argv[++i], 0, 0.25, o.tail)) return 2;
        } else if (a == "--margin" && i + 1 < argc) {
            if (!cli::int_arg("calibrate", "--margin", argv[++i], 0, 64, o.margin)) return 2;
        } else if (a == "--config" && i + 1 < argc) {
            std::string err;
            if (!tools::load_vision_ini(argv[++i], o.cfg, err)) {
                std::fprintf(stderr, "calibrate: %s\n", err.c_str());
                return 1;
            }
        } else if (a.rfind("--", 0) == 0 || i + 1 >= argc) {
            return usage();
        } else {
            o.pairs.emplace_back(argv[i], argv[i + 1]);
            ++i;
        }
    }
    if (o.pairs.empty()) return usage();
    return kGoOn;
}

// Every labelled image (at work size, or twice it) into the calibrator: false (printed) on an error.
bool add_images(const Options& o, vision::ThresholdCalibrator& cal) {
    for (const auto& [img_path, lab_path] : o.pairs) {
        std::string err;
        cv::Mat rgb = tools::read_rgb(img_path, err);
        cv::Mat lab;
        if (rgb.empty() || !(err = read_labels(lab_path, lab)).empty()) {
            std::fprintf(stderr, "calibrate: %s\n", err.c_str());
            return false;
        }
        cv::Mat work;
        if (rgb.cols == lab.cols && rgb.rows == lab.rows) {
            work = rgb;
        } else if (rgb.cols == 2 * lab.cols && rgb.rows == 2 * lab.rows) {
            work.create(lab.rows, lab.cols, CV_8UC3);
            vision::View<vision::Rgb8> dst{reinterpret_cast<vision::Rgb8*>(work.data), work.cols, work.rows,
                                           static_cast<int>(work.step / 3)};
            vision::resize_box(tools::as_view(rgb), 2, dst);
        } else {
            std::fprintf(stderr, "calibrate: %s is %dx%d but %s is %dx%d (same size or twice expected)\n", img_path,
                         rgb.cols, rgb.rows, lab_path, lab.cols, lab.rows);
            return false;
        }
        const vision::View<const std::uint8_t> lv{lab.data, lab.cols, lab.rows, static_cast<int>(lab.step)};
        if (!cal.add(tools::as_view(work), lv)) {
            std::fprintf(stderr, "calibrate: %s: could not be added\n", lab_path);
            return false;
        }
    }
    return true;
}

int run(Options& o) {
    vision::VisionConfig& cfg = o.cfg;
    auto cal = std::make_unique<vision::ThresholdCalibrator>();
    if (!add_images(o, *cal)) return 1;
    const vision::Thresholds derived = cal->derive(o.tail, o.margin);
    const char* names[3] = {"ball", "goal", "line"};
    for (int k = 0; k < 3; ++k) {
        if (!derived.cls[k].enabled) {
            std::fprintf(stderr, "calibrate: no %s pixels labelled: %s keeps its current thresholds\n", names[k],
                         names[k]);
            continue;
        }
        cfg.thresholds.cls[k] = derived.cls[k];
    }
    for (int k = 0; k < 3; ++k) {
        const auto s = cal->score(cfg.thresholds, k);
        std::fprintf(stderr, "calibrate: %s: %lld labelled px, recall %.4f, precision %.4f\n", names[k],
                     static_cast<long long>(s.labelled), s.recall, s.precision);
    }
    std::FILE* out = std::string(o.out_path) == "-" ? stdout : std::fopen(o.out_path, "w");
    if (!out) {
        std::fprintf(stderr, "calibrate: cannot write %s\n", o.out_path);
        return 1;
    }
    std::fprintf(out, "; written by tools/calibrate from %zu labelled image(s), tail %g, margin %d\n", o.pairs.size(),
                 o.tail, o.margin);
    vision::write_vision_section(out, cfg);
    if (out != stdout) std::fclose(out);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
