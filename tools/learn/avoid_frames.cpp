// Avoid data from recorded frames: the avoid dataset's layout, a directory of labelled images
// (DIR/labels.csv), and the firmware's vision run on each frame.
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "behaviors/line_schema.hpp"
#include "tools/learn/avoid_data.hpp"
#include "tools/learn/text.hpp"
#include "vision/pipeline.hpp"

namespace learn {

Dataset avoid_dataset(const std::string& name) {
    Dataset d;
    d.relation = name;
    const behaviors::AttributeSchema& s = behaviors::line_feature_schema();
    for (int i = 0; i < s.attribute_count(); ++i) d.attributes.push_back(Attribute{s.attribute_name(i), false, {}});
    d.attributes.push_back(Attribute{"collision", true, {"0", "1"}});
    d.class_index = d.attribute_count() - 1;
    return d;
}

void add_avoid_instance(Dataset& d, const vision::LineFeatures& f, int collision) {
    double v[behaviors::kLineAttributeCount];
    behaviors::line_feature_values(f, v);
    for (double x : v) {
        char b[32];
        const auto r = std::to_chars(b, b + sizeof b - 1, static_cast<float>(x));
        *r.ptr = '\0';
        d.values.push_back(std::strtod(b, nullptr));
    }
    d.values.push_back(collision);
}

void add_avoid_frame(Dataset& d, AvoidCounts& n, const vision::Percept& p, int collision) {
    ++n.frames;
    if (p.line_seen) {
        add_avoid_instance(d, p.line_features, collision);
        n.collisions += collision;
    } else {
        ++n.no_line;
        n.no_line_collision += collision;
    }
}

namespace {

class FramesDirectory final : public FrameSource {
public:
    FramesDirectory(std::string dir, std::string text) : dir_(std::move(dir)), text_(std::move(text)) {}

    bool next(vision::CaptureImage& frame, int& collision, std::string& error) override {
        std::string line;
        while (line.empty()) {
            if (pos_ >= text_.size()) return false;
            std::size_t e = text_.find('\n', pos_);
            if (e == std::string::npos) e = text_.size();
            line = text_.substr(pos_, e - pos_);
            pos_ = e + 1;
            ++lineno_;
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
            if (lineno_ == 1) {
                if (line != "frame,collision") return fail(error, "header 'frame,collision' expected, got '" + line + "'");
                line.clear();
            }
        }
        const std::size_t comma = line.rfind(',');
        if (comma == std::string::npos || comma == 0) return fail(error, "'FILE,0' or 'FILE,1' expected");
        const std::string label = line.substr(comma + 1);
        if (label != "0" && label != "1") return fail(error, "label '" + label + "' is not 0 or 1");
        collision = label[0] - '0';
        const std::string path = dir_ + "/" + line.substr(0, comma);
        const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
        if (bgr.empty()) return fail(error, path + ": cannot read as an image");
        if (bgr.cols != vision::kCaptureWidth || bgr.rows != vision::kCaptureHeight)
            return fail(error, path + ": " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + ", the camera's " +
                                   std::to_string(vision::kCaptureWidth) + "x" + std::to_string(vision::kCaptureHeight) +
                                   " expected");
        cv::Mat rgb;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        frame.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
        for (int y = 0; y < rgb.rows; ++y)
            for (int x = 0; x < rgb.cols; ++x) {
                const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x);
                frame.at(x, y) = vision::Rgb8{p[0], p[1], p[2]};
            }
        return true;
    }

private:
    bool fail(std::string& error, const std::string& msg) {
        error = dir_ + "/labels.csv:" + std::to_string(lineno_) + ": " + msg;
        return false;
    }
    std::string dir_, text_;
    std::size_t pos_ = 0;
    int lineno_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_frames_directory(const std::string& dir, std::string& error) {
    std::ifstream in(dir + "/labels.csv", std::ios::binary);
    if (!in) {
        error = dir + "/labels.csv:0: cannot open (a directory of frames needs labels.csv: frame,collision)";
        return nullptr;
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return std::make_unique<FramesDirectory>(dir, std::move(text));
}

bool collect_avoid_frames(FrameSource& src, const vision::VisionConfig& vc, Dataset& out, AvoidCounts& n,
                          std::string& error) {
    auto pipe = std::make_unique<vision::Pipeline>();
    const char* perr = nullptr;
    if (!pipe->init(vc, &perr)) {
        error = std::string("vision: ") + (perr ? perr : "init failed");
        return false;
    }
    auto frame = std::make_unique<vision::CaptureImage>();
    int cls = 0;
    error.clear();
    for (std::int64_t i = 0; src.next(*frame, cls, error); ++i) {
        vision::Percept p;
        pipe->process(vision::view(static_cast<const vision::CaptureImage&>(*frame)), i, p);
        add_avoid_frame(out, n, p, cls);
    }
    return error.empty();
}

}  // namespace learn
