// v4l2_probe: bench check of a camera through the firmware's own V4L2 grabber. Opens the device
// with the given settings, prints what the driver agreed to, captures at the firmware's 17 Hz
// for a while, prints each status change, the cost of capture() and every counter, and saves
// the last good frame as a PNG. Exit 0 when frames arrived, 1 when none did, 2 on bad usage or
// a device that cannot do what was asked.
#include <linux/videodev2.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tools/cli/args.hpp"
#include "hal/clock.hpp"
#include "hal/v4l2/camera.hpp"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: v4l2_probe [--device PATH] [--size WxH] [--format BGR3|YUYV|RGB3]\n"
                 "                  [--input N] [--std ntsc|pal] [--interval NUM/DEN]\n"
                 "                  [--timeout-ms T] [--buffers N] [--frames N] [--hz F] [--png FILE]\n"
                 "  Defaults: /dev/video0, 160x120, BGR3 then YUYV then RGB3, input and standard\n"
                 "  as the driver has them, 3 ms poll timeout, 4 buffers, 100 cycles at 17 Hz,\n"
                 "  last frame to v4l2_probe.png.\n");
    return 2;
}

bool parse_fourcc(const char* s, std::uint32_t& out) {
    if (std::strlen(s) != 4) return false;
    out = v4l2_fourcc(s[0], s[1], s[2], s[3]);
    hal::v4l2::PixFmt f;
    return hal::v4l2::pixfmt_from_fourcc(out, f);
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    hal::v4l2::V4l2Settings s;
    int frames = 100;
    double hz = 17.0;
    std::string png = "v4l2_probe.png";
};

// The command line into `o`: kGoOn, or the exit code (2: bad usage or settings).
int parse_options(int argc, char** argv, Options& o) {
    hal::v4l2::V4l2Settings& s = o.s;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        if (!v) return usage();
        ++i;
        if (a == "--device") {
            s.device = v;
        } else if (a == "--size") {
            if (std::sscanf(v, "%dx%d", &s.width, &s.height) != 2) return usage();
        } else if (a == "--format") {
            std::uint32_t f;
            if (!parse_fourcc(v, f)) {
                std::fprintf(stderr, "v4l2_probe: --format %s: BGR3, YUYV or RGB3\n", v);
                return 2;
            }
            s.formats[0] = f;
            s.formats[1] = s.formats[2] = 0;
        } else if (a == "--input") {
            if (!cli::int_arg("v4l2_probe", "--input", v, -1, 1023, s.input)) return 2;
        } else if (a == "--std") {
            if (std::strcmp(v, "ntsc") == 0) s.standard = hal::v4l2::TvStandard::ntsc;
            else if (std::strcmp(v, "pal") == 0) s.standard = hal::v4l2::TvStandard::pal;
            else return usage();
        } else if (a == "--interval") {
            if (std::sscanf(v, "%u/%u", &s.interval_num, &s.interval_den) != 2) return usage();
        } else if (a == "--timeout-ms") {
            if (!cli::int_arg("v4l2_probe", "--timeout-ms", v, 0, 3600000, s.poll_timeout_ms)) return 2;
        } else if (a == "--buffers") {
            if (!cli::int_arg("v4l2_probe", "--buffers", v, 0, 64, s.buffer_count)) return 2;
        } else if (a == "--frames") {
            if (!cli::int_arg("v4l2_probe", "--frames", v, 0, 1000000000, o.frames)) return 2;
        } else if (a == "--hz") {
            if (!cli::real_arg("v4l2_probe", "--hz", v, 0, 1000, o.hz)) return 2;
        } else if (a == "--png") {
            o.png = v;
        } else {
            return usage();
        }
    }
    if (const char* why = hal::v4l2::check_settings(s); *why) {
        std::fprintf(stderr, "v4l2_probe: %s\n", why);
        return 2;
    }
    if (o.frames <= 0 || o.hz <= 0) return usage();
    return kGoOn;
}

// Opens the device and prints what the driver agreed to: false for a device that cannot do what
// was asked (exit 2); a device not there yet is retried by capture() with backoff.
bool open_camera(const Options& o, hal::Clock& clock, hal::v4l2::V4l2Camera& cam) {
    if (!cam.open(clock.now_us())) {
        std::fprintf(stderr, "v4l2_probe: %s\n", cam.last_error());
        if (cam.incompatible()) return false;
        std::fprintf(stderr, "v4l2_probe: not available yet; retrying with backoff\n");
        return true;
    }
    const hal::v4l2::V4l2Negotiated& n = cam.negotiated();
    char fc[5];
    std::printf("device: %s driver=%s card=\"%s\" bus=%s caps=0x%08x\n", o.s.device.c_str(),
                n.driver, n.card, n.bus_info, n.device_caps);
    std::printf("format: %s %dx%d bytesperline=%d sizeimage=%u field=%u interval=%u/%u "
                "buffers=%d\n",
                hal::v4l2::fourcc_str(n.pixelformat, fc), n.width, n.height, n.bytesperline,
                n.sizeimage, n.field, n.interval_num, n.interval_den, n.buffers);
    return true;
}

// What the capture loop measured: the cost of each capture() and the age of each good frame.
struct Probe {
    std::vector<double> cost_us;
    std::vector<double> age_us;
    std::unique_ptr<hal::CameraFrame> last = std::make_unique<hal::CameraFrame>();  // the last good frame
    bool have = false;
};

// --frames captures at --hz, printing each status change.
void capture_loop(const Options& o, hal::Clock& clock, hal::v4l2::V4l2Camera& cam, Probe& p) {
    auto frame = std::make_unique<hal::CameraFrame>();
    const hal::Micros period_us = static_cast<hal::Micros>(1e6 / o.hz);
    hal::Micros next = clock.now_us();
    int prev = -1;
    for (int i = 0; i < o.frames; ++i) {
        clock.sleep_until_us(next);
        next += period_us;
        const hal::Micros t0 = clock.now_us();
        const hal::CaptureStatus st = cam.capture(*frame, t0);
        const hal::Micros t1 = clock.now_us();
        p.cost_us.push_back(static_cast<double>(t1 - t0));
        if (static_cast<int>(st) != prev) {
            std::printf("cycle %d: %s%s%s\n", i, hal::capture_status_name(st),
                        st == hal::CaptureStatus::ok ? "" : "  ",
                        st == hal::CaptureStatus::ok ? "" : cam.last_error());
            prev = static_cast<int>(st);
        }
        if (st == hal::CaptureStatus::ok) {
            p.age_us.push_back(static_cast<double>(t0 - frame->t_capture_us));
            std::swap(frame, p.last);
            p.have = true;
        }
    }
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

int run(const Options& o) {
    hal::MonotonicClock clock;
    hal::v4l2::V4l2Camera cam(o.s);
    if (!open_camera(o, clock, cam)) return 2;
    Probe p;
    capture_loop(o, clock, cam, p);
    const double worst = p.cost_us.empty() ? 0.0 : *std::max_element(p.cost_us.begin(), p.cost_us.end());
    std::printf("capture(): median %.0f us, max %.0f us over %d calls\n", median(p.cost_us), worst,
                o.frames);
    std::printf("frame age at capture(): median %.0f us\n", median(p.age_us));
    char line[512];
    std::printf("counters: %s\n", cam.format_counters(line, sizeof line));
    if (!p.have) {
        std::fprintf(stderr, "v4l2_probe: no frame in %d cycles\n", o.frames);
        return 1;
    }
    hal::CameraFrame& last = *p.last;
    cv::Mat rgb(last.image.height, last.image.width, CV_8UC3, last.image.px,
                sizeof(vision::Rgb8) * vision::CaptureImage::kStride);
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    if (!cv::imwrite(o.png, bgr)) {
        std::fprintf(stderr, "v4l2_probe: cannot write %s\n", o.png.c_str());
        return 1;
    }
    std::printf("last frame (sequence %u): %s\n", last.sequence, o.png.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
