// PNG/JPEG decoder and the video reader (cv::VideoCapture) for hal/replay.
#include "tools/replay/opencv_replay.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <memory>

#include "hal/replay/frame_reader.hpp"

namespace tools {

namespace {

// Any size that is 160x120 times an integer per axis, area-averaged down, as the grabber does.
bool to_capture(const cv::Mat& bgr, vision::CaptureImage& out, std::string& error, const char* what) {
    if (bgr.empty() || bgr.cols % vision::kCaptureWidth || bgr.rows % vision::kCaptureHeight) {
        error = std::string(what) + ": size " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                " is not 160x120 or an integer multiple";
        return false;
    }
    cv::Mat small = bgr;
    if (bgr.cols != vision::kCaptureWidth || bgr.rows != vision::kCaptureHeight)
        cv::resize(bgr, small, cv::Size(vision::kCaptureWidth, vision::kCaptureHeight), 0, 0, cv::INTER_AREA);
    out.set_size(vision::kCaptureWidth, vision::kCaptureHeight);
    for (int y = 0; y < small.rows; ++y) {
        const std::uint8_t* p = small.ptr<std::uint8_t>(y);
        for (int x = 0; x < small.cols; ++x) out.at(x, y) = vision::Rgb8{p[3 * x + 2], p[3 * x + 1], p[3 * x]};
    }
    return true;
}

bool decode_image(const char* path, vision::CaptureImage& out, std::string& error) {
    const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
        error = std::string(path) + ": cannot decode";
        return false;
    }
    return to_capture(bgr, out, error, path);
}

class VideoReader final : public hal::replay::FrameReader {
public:
    VideoReader(std::string path, cv::VideoCapture cap) : path_(std::move(path)), cap_(std::move(cap)) {
        fps_ = cap_.get(cv::CAP_PROP_FPS);
        if (!(fps_ > 0 && fps_ < 1000)) fps_ = 30;
    }
    bool next(hal::replay::ReplayFrame& out) override {
        if (!cap_.read(bgr_)) return false;  // the end (a damaged video ends early)
        if (!to_capture(bgr_, out.image, err_, path_.c_str())) return false;
        out.index = n_++;
        // The frame's time from its index and the stream's rate: the cycle that would have
        // taken it is its start, so the replay paces by it.
        out.t_capture_us = static_cast<hal::Micros>(std::llround(static_cast<double>(out.index) * 1e6 / fps_));
        out.t_cycle_us = out.t_capture_us;
        out.cycle = -1;
        return true;
    }
    const char* error() const override { return err_.c_str(); }
    std::string describe() const override {
        return "video " + path_ + " at " + std::to_string(fps_) + " fps";
    }

private:
    std::string path_;
    cv::VideoCapture cap_;
    cv::Mat bgr_;
    double fps_ = 30;
    std::int64_t n_ = 0;
    std::string err_;
};

std::unique_ptr<hal::replay::FrameReader> open_video(const std::string& path, std::string& error) {
    const std::size_t dot = path.rfind('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != "avi" && ext != "mp4" && ext != "mkv" && ext != "mov" && ext != "mjpg" && ext != "webm") return nullptr;
    cv::VideoCapture cap(path);
    if (!cap.isOpened()) {
        error = path + ": OpenCV cannot open this video (codec missing?)";
        return nullptr;
    }
    return std::make_unique<VideoReader>(path, std::move(cap));
}

}  // namespace

void register_opencv_replay() {
    hal::replay::register_decoder("png", decode_image);
    hal::replay::register_decoder("jpg", decode_image);
    hal::replay::register_decoder("jpeg", decode_image);
    hal::replay::register_reader(open_video);
}

bool write_png(const std::string& path, const vision::CaptureImage& im, std::string& error) {
    cv::Mat bgr(im.height, im.width, CV_8UC3);
    for (int y = 0; y < im.height; ++y) {
        std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
        for (int x = 0; x < im.width; ++x) {
            const vision::Rgb8 c = im.at(x, y);
            p[3 * x] = c.b;
            p[3 * x + 1] = c.g;
            p[3 * x + 2] = c.r;
        }
    }
    if (!cv::imwrite(path, bgr)) {
        error = path + ": cannot write PNG";
        return false;
    }
    return true;
}

}  // namespace tools
