// Recorded frames to PNG with the perception overlay.
#include "tools/log/log_frames.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/config.hpp"
#include "vision/classifier.hpp"
#include "vision/pipeline.hpp"

namespace logtool {

using namespace hal::log;

namespace {

// The thesis's perception-image colours (BGR): ball red, goal blue, line yellow.
const cv::Scalar kBallColour(0, 0, 230), kGoalColour(230, 60, 0), kLineColour(0, 230, 230);

void draw_object(cv::Mat& img, const LogObject& o, const cv::Scalar& colour, double k) {
    if (!o.seen) return;
    cv::rectangle(img, cv::Point(static_cast<int>(o.x0 * k), static_cast<int>(o.y0 * k)),
                  cv::Point(static_cast<int>((o.x1 + 1) * k) - 1, static_cast<int>((o.y1 + 1) * k) - 1), colour, 2);
    const cv::Point c(static_cast<int>((o.cx + 0.5) * k), static_cast<int>((o.cy + 0.5) * k));
    cv::drawMarker(img, c, colour, cv::MARKER_CROSS, 12, 2);
}

void text(cv::Mat& img, const std::string& s, int x, int y) {
    cv::putText(img, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat frame_picture(const FrameRecord& f, const std::uint8_t* rgb, const CycleRecord* c, vision::Pipeline* pipeline,
                      int work_scale, int scale) {
    cv::Mat cam(f.height, f.width, CV_8UC3);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const std::uint8_t* p = rgb + (static_cast<std::size_t>(y) * f.width + x) * 3;
            cam.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
        }
    cv::Mat big;
    cv::resize(cam, big, cv::Size(f.width * scale, f.height * scale), 0, 0, cv::INTER_NEAREST);
    const double k = static_cast<double>(work_scale * scale);
    if (c) {
        draw_object(big, c->line, kLineColour, k);
        draw_object(big, c->goal, kGoalColour, k);
        draw_object(big, c->ball, kBallColour, k);
    }
    cv::Mat perc(big.rows, big.cols, CV_8UC3, cv::Scalar(40, 40, 40));
    if (pipeline) {
        vision::CaptureImage im;
        im.set_size(f.width, f.height);
        std::memcpy(im.px, rgb, static_cast<std::size_t>(f.width) * f.height * 3);
        if (f.width == vision::CaptureImage::kStride && pipeline->classify(vision::view(static_cast<const vision::CaptureImage&>(im)))) {
            const vision::View<const std::uint8_t> m = pipeline->class_map();
            cv::Mat small(m.height, m.width, CV_8UC3, cv::Scalar(40, 40, 40));
            for (int y = 0; y < m.height; ++y)
                for (int x = 0; x < m.width; ++x) {
                    const std::uint8_t b = m.at(x, y);
                    cv::Vec3b& px = small.at<cv::Vec3b>(y, x);
                    if (b & vision::kLine) px = cv::Vec3b(0, 230, 230);
                    if (b & vision::kGoal) px = cv::Vec3b(230, 60, 0);
                    if (b & vision::kBall) px = cv::Vec3b(0, 0, 230);
                }
            cv::resize(small, perc, perc.size(), 0, 0, cv::INTER_NEAREST);
        }
    }
    cv::Mat out(big.rows + 64, big.cols * 2 + 8, CV_8UC3, cv::Scalar(20, 20, 20));
    big.copyTo(out(cv::Rect(0, 0, big.cols, big.rows)));
    perc.copyTo(out(cv::Rect(big.cols + 8, 0, big.cols, big.rows)));
    char line[256];
    std::snprintf(line, sizeof line, "cycle %llu  t=%.3f s  frame %u", static_cast<unsigned long long>(f.cycle),
                  static_cast<double>(f.capture_us) * 1e-6, f.sequence);
    text(out, line, 6, big.rows + 18);
    if (c) {
        std::snprintf(line, sizeof line, "%s  v=%d mm/s w=%d deg/s", behaviour_label(c->command.active),
                      c->command.trans_mm_s, c->command.rot_deg_s);
        text(out, line, 6, big.rows + 38);
        std::snprintf(line, sizeof line, "ball %s %.1f deg %.0f cm   goal %s %.1f deg %.0f cm   line %s",
                      c->ball.seen ? "+" : "-", c->ball.bearing_deg, c->ball.distance_cm, c->goal.seen ? "+" : "-",
                      c->goal.bearing_deg, c->goal.distance_cm, c->line_features.line_seen ? "+" : "-");
        text(out, line, 6, big.rows + 58);
    }
    text(out, "left: the camera, the recorded objects", big.cols + 14, big.rows + 18);
    text(out, pipeline ? "right: the perception image (recomputed with" : "right: no perception image (the log's",
         big.cols + 14, big.rows + 38);
    text(out, pipeline ? "the log's own configuration)" : "configuration does not load here)", big.cols + 14, big.rows + 58);
    return out;
}

bool write_frames(const std::vector<std::string>& files, const LogData& log, const std::string& dir, int every,
                  int scale, int& written, std::string& error) {
    written = 0;
    if (mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
        error = dir + ": " + std::strerror(errno);
        return false;
    }
    std::map<std::uint64_t, const CycleRecord*> by_cycle;
    for (const CycleRecord& c : log.cycles) by_cycle[c.cycle] = &c;
    static vision::Pipeline pipeline;  // big: static
    vision::Pipeline* pp = nullptr;
    int work_scale = 2;
    if (const LogFile* h = log.first_header()) {
        fw::Config cfg;
        std::string err;
        if (fw::load_config_text(h->path.c_str(), h->config, cfg, err)) {
            cfg.apply_camera_model();
            if (pipeline.init(cfg.vision)) pp = &pipeline;
            work_scale = cfg.vision.resize_factor;
        } else {
            std::fprintf(stderr, "logtool: the log's configuration does not load here (%s): no perception image\n",
                         err.c_str());
        }
    }
    int index = 0;
    bool ok = true;
    const bool read = for_each_frame(files, [&](const FrameRecord& f, const std::uint8_t* rgb) {
        if (!ok || index++ % every != 0) return;
        const auto it = by_cycle.find(f.cycle);
        const cv::Mat pic = frame_picture(f, rgb, it == by_cycle.end() ? nullptr : it->second, pp, work_scale, scale);
        char name[64];
        std::snprintf(name, sizeof name, "/frame-%06llu.png", static_cast<unsigned long long>(f.cycle));
        if (!cv::imwrite(dir + name, pic)) {
            error = dir + name + ": cannot write";
            ok = false;
            return;
        }
        ++written;
    }, error);
    return read && ok;
}

}  // namespace logtool
