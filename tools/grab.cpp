// grab: N frames from any frame source to image files, named frame_NNNNNN_<capture us>us.png,
// which tools/calibrate reads and [camera] source=replay:DIR plays back. Sources: the simulated
// field (--source sim, with the ground truth beside each frame as an 80x60 label PNG, ready for
// calibrate), a V4L2 device (--source v4l2, the config's [camera] settings), or a recording
// (--source replay:PATH: a video or frame directory converted to PNG or PPM files).
#include <getopt.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "tools/cli/args.hpp"
#include "firmware/config.hpp"
#include "hal/replay/frame_reader.hpp"
#include "hal/replay/ppm.hpp"
#include "hal/replay/replay_source.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "hal/v4l2/camera.hpp"
#include "tools/replay/opencv_replay.hpp"

namespace {

void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: grab --out DIR [-n N] [--config FILE] [--source sim|v4l2|replay:PATH] [--device DEV]\n"
                 "            [--every K] [--ppm] [--no-labels]\n"
                 "  -n N        frames to write (default 20)\n"
                 "  --source    frame source (default: the config's [camera] source; sim-odometry as sim)\n"
                 "  --device    V4L2 device (default: the config's [camera] device)\n"
                 "  --every K   keep every K-th frame (default 1)\n"
                 "  --ppm       write binary PPM (the onboard replay reads it) instead of PNG\n"
                 "  --no-labels sim: no ground-truth label PNGs\n");
}

struct Writer {
    std::string dir;
    bool ppm = false;
    int written = 0;
    bool put(const hal::CameraFrame& f, std::string& err) {
        char name[96];
        std::snprintf(name, sizeof name, "/frame_%06d_%012lldus.%s", written, static_cast<long long>(f.t_capture_us),
                      ppm ? "ppm" : "png");
        const std::string path = dir + name;
        const bool ok = ppm ? hal::replay::write_ppm(path.c_str(), f.image, err) : tools::write_png(path, f.image, err);
        if (ok) ++written;
        return ok;
    }
};

// 80x60 label PNG painted as calibrate reads it: black background, red ball, blue goal, yellow
// line (the first class present, in that order).
bool write_labels(const std::string& path, const hal::sim::LabelImage& labels, std::string& err) {
    hal::sim::WorkLabelImage work;
    hal::sim::downsample_labels(labels, work);
    cv::Mat m(work.height, work.width, CV_8UC3);
    for (int y = 0; y < work.height; ++y)
        for (int x = 0; x < work.width; ++x) {
            const std::uint8_t l = work.at(x, y);
            cv::Vec3b c(0, 0, 0);  // B G R
            if (l & vision::kBall) c = cv::Vec3b(0, 0, 255);
            else if (l & vision::kGoal) c = cv::Vec3b(255, 0, 0);
            else if (l & vision::kLine) c = cv::Vec3b(0, 255, 255);
            m.at<cv::Vec3b>(y, x) = c;
        }
    if (cv::imwrite(path, m)) return true;
    err = path + ": cannot write";
    return false;
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    std::string out_dir, source, device, config_path;
    long n = 20, every = 1;
    bool ppm = false, labels = true;
    fw::Config cfg;  // the config file's, or the defaults, with --device applied
};

// The command line (and the config file it names) into `o`: kGoOn, or the exit code.
int parse_options(int argc, char** argv, Options& o) {
    const option opts[] = {{"out", required_argument, nullptr, 'o'},      {"config", required_argument, nullptr, 'c'},
                           {"source", required_argument, nullptr, 's'},   {"device", required_argument, nullptr, 'd'},
                           {"every", required_argument, nullptr, 'e'},    {"ppm", no_argument, nullptr, 'p'},
                           {"no-labels", no_argument, nullptr, 'L'},      {"help", no_argument, nullptr, 'h'},
                           {nullptr, 0, nullptr, 0}};
    int opt;
    while ((opt = getopt_long(argc, argv, "o:n:c:s:d:e:pLh", opts, nullptr)) != -1) {
        switch (opt) {
            case 'o': o.out_dir = optarg; break;
            case 'n': if (!cli::int_arg("grab", "-n", optarg, 1, 100000000, o.n)) return 2; break;
            case 'c': o.config_path = optarg; break;
            case 's': o.source = optarg; break;
            case 'd': o.device = optarg; break;
            case 'e': if (!cli::int_arg("grab", "--every", optarg, 1, 1000000, o.every)) return 2; break;
            case 'p': o.ppm = true; break;
            case 'L': o.labels = false; break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    if (o.out_dir.empty() || o.n < 1 || o.every < 1 || optind < argc) {
        usage(stderr);
        return 2;
    }
    std::string err;
    if (!o.config_path.empty() && !fw::load_config(o.config_path.c_str(), o.cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    o.cfg.apply_camera_model();
    if (o.source.empty())
        o.source = o.cfg.camera.source == fw::CameraSource::v4l2     ? "v4l2"
                   : o.cfg.camera.source == fw::CameraSource::replay ? "replay:" + o.cfg.camera.replay_path
                                                                     : "sim";
    if (!o.device.empty()) o.cfg.camera.device = o.device;
    return kGoOn;
}

// The frame source of the run: one of the three is set, and cam points at it.
struct Source {
    std::unique_ptr<hal::sim::World> world;
    std::unique_ptr<hal::sim::SimCamera> sim;
    std::unique_ptr<hal::v4l2::V4l2Camera> v4l2;
    std::unique_ptr<hal::replay::ReplaySource> replay;
    hal::FrameSource* cam = nullptr;
    bool real_time = false;
};

// Opens --source into src: kGoOn, or the exit code (1 when it cannot open, 2 for a bad name).
int open_source(const Options& o, hal::Clock& clock, Source& src) {
    const fw::Config& cfg = o.cfg;
    std::string err;
    if (o.source == "sim") {
        src.world = std::make_unique<hal::sim::World>(cfg.sim.world);
        src.world->reset(cfg.sim.world.seed, 0);
        src.sim = std::make_unique<hal::sim::SimCamera>(*src.world, cfg.sim.camera);
        src.sim->set_labels(o.labels);
        src.cam = src.sim.get();
    } else if (o.source == "v4l2") {
        hal::v4l2::V4l2Settings vs;
        vs.device = cfg.camera.device;
        vs.input = cfg.camera.input;
        vs.standard = static_cast<hal::v4l2::TvStandard>(cfg.camera.standard);
        vs.poll_timeout_ms = 10;
        vs.buffer_count = cfg.camera.buffer_count;
        vs.timestamp_offset_us = cfg.camera.timestamp_offset_us;
        src.v4l2 = std::make_unique<hal::v4l2::V4l2Camera>(vs);
        if (!src.v4l2->open(clock.now_us())) {
            std::fprintf(stderr, "grab: %s\n", src.v4l2->last_error());
            return 1;
        }
        src.cam = src.v4l2.get();
        src.real_time = true;
    } else if (o.source.rfind("replay:", 0) == 0) {
        auto reader = hal::replay::open_reader(o.source.substr(7), err);
        if (!reader) {
            std::fprintf(stderr, "grab: %s\n", err.c_str());
            return 1;
        }
        src.replay = std::make_unique<hal::replay::ReplaySource>(std::move(reader), cfg.loop.period_us);
        src.cam = src.replay.get();
    } else {
        std::fprintf(stderr, "grab: --source \"%s\": not sim, v4l2 or replay:PATH\n", o.source.c_str());
        return 2;
    }
    return kGoOn;
}

// One capture a loop period (real time for a device; the recording's or the field's own
// clock otherwise), keeping every K-th good frame: false after an error (printed).
bool grab_frames(const Options& o, hal::Clock& clock, Source& src, Writer& w) {
    hal::CameraFrame frame;
    std::string err;
    hal::Micros t = src.real_time ? clock.now_us() : 0;
    long good = 0, failures = 0;
    std::uint32_t last_seq = ~0u;
    while (w.written < o.n) {
        if (src.real_time) clock.sleep_until_us(t);
        const hal::CaptureStatus s = src.cam->capture(frame, src.real_time ? clock.now_us() : t);
        t += o.cfg.loop.period_us;
        if (s != hal::CaptureStatus::ok) {
            if (src.replay && src.replay->finished()) break;
            if (++failures > 200) {
                std::fprintf(stderr, "grab: %ld captures failed in a row (last: %s)%s%s\n", failures,
                             hal::capture_status_name(s), src.v4l2 ? ": " : "",
                             src.v4l2 ? src.v4l2->last_error() : "");
                return false;
            }
            continue;
        }
        failures = 0;
        if (frame.sequence == last_seq) continue;  // the same frame again
        last_seq = frame.sequence;
        if (good++ % o.every) continue;
        const int index = w.written;
        if (!w.put(frame, err)) {
            std::fprintf(stderr, "grab: %s\n", err.c_str());
            return false;
        }
        if (src.sim && o.labels) {
            char name[96];
            std::snprintf(name, sizeof name, "/frame_%06d_labels.png", index);
            if (!write_labels(o.out_dir + name, src.sim->labels(), err)) {
                std::fprintf(stderr, "grab: %s\n", err.c_str());
                return false;
            }
        }
    }
    return true;
}

int run(const Options& o) {
    for (std::size_t i = 1; i <= o.out_dir.size(); ++i)  // mkdir -p
        if (i == o.out_dir.size() || o.out_dir[i] == '/') mkdir(o.out_dir.substr(0, i).c_str(), 0755);
    Writer w{o.out_dir, o.ppm};
    tools::register_opencv_replay();

    hal::MonotonicClock clock;
    Source src;
    try {
        const int rc = open_source(o, clock, src);
        if (rc != kGoOn) return rc;
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "grab: %s\n", ex.what());
        return 1;
    }
    if (!grab_frames(o, clock, src, w)) return 1;
    std::printf("grab: %d frames from %s to %s%s\n", w.written, o.source.c_str(), o.out_dir.c_str(),
                src.sim && o.labels ? " (with 80x60 label PNGs for tools/calibrate)" : "");
    if (src.v4l2) {
        char buf[512];
        std::printf("v4l2: %s\n", src.v4l2->format_counters(buf, sizeof buf));
    }
    return w.written > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
