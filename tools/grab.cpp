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

}  // namespace

int main(int argc, char** argv) {
    const option opts[] = {{"out", required_argument, nullptr, 'o'},      {"config", required_argument, nullptr, 'c'},
                           {"source", required_argument, nullptr, 's'},   {"device", required_argument, nullptr, 'd'},
                           {"every", required_argument, nullptr, 'e'},    {"ppm", no_argument, nullptr, 'p'},
                           {"no-labels", no_argument, nullptr, 'L'},      {"help", no_argument, nullptr, 'h'},
                           {nullptr, 0, nullptr, 0}};
    std::string out_dir, source, device, config_path;
    long n = 20, every = 1;
    bool ppm = false, labels = true;
    int opt;
    while ((opt = getopt_long(argc, argv, "o:n:c:s:d:e:pLh", opts, nullptr)) != -1) {
        switch (opt) {
            case 'o': out_dir = optarg; break;
            case 'n': if (!cli::int_arg("grab", "-n", optarg, 1, 100000000, n)) return 2; break;
            case 'c': config_path = optarg; break;
            case 's': source = optarg; break;
            case 'd': device = optarg; break;
            case 'e': if (!cli::int_arg("grab", "--every", optarg, 1, 1000000, every)) return 2; break;
            case 'p': ppm = true; break;
            case 'L': labels = false; break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    if (out_dir.empty() || n < 1 || every < 1 || optind < argc) {
        usage(stderr);
        return 2;
    }
    fw::Config cfg;
    std::string err;
    if (!config_path.empty() && !fw::load_config(config_path.c_str(), cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    cfg.apply_camera_model();
    if (source.empty())
        source = cfg.camera.source == fw::CameraSource::v4l2     ? "v4l2"
                 : cfg.camera.source == fw::CameraSource::replay ? "replay:" + cfg.camera.replay_path
                                                                 : "sim";
    if (!device.empty()) cfg.camera.device = device;
    for (std::size_t i = 1; i <= out_dir.size(); ++i)  // mkdir -p
        if (i == out_dir.size() || out_dir[i] == '/') mkdir(out_dir.substr(0, i).c_str(), 0755);
    Writer w{out_dir, ppm};
    tools::register_opencv_replay();

    hal::MonotonicClock clock;
    std::unique_ptr<hal::sim::World> world;
    std::unique_ptr<hal::sim::SimCamera> sim;
    std::unique_ptr<hal::v4l2::V4l2Camera> v4l2;
    std::unique_ptr<hal::replay::ReplaySource> replay;
    hal::FrameSource* cam = nullptr;
    bool real_time = false;
    try {
        if (source == "sim") {
            world = std::make_unique<hal::sim::World>(cfg.sim.world);
            world->reset(cfg.sim.world.seed, 0);
            sim = std::make_unique<hal::sim::SimCamera>(*world, cfg.sim.camera);
            sim->set_labels(labels);
            cam = sim.get();
        } else if (source == "v4l2") {
            hal::v4l2::V4l2Settings vs;
            vs.device = cfg.camera.device;
            vs.input = cfg.camera.input;
            vs.standard = static_cast<hal::v4l2::TvStandard>(cfg.camera.standard);
            vs.poll_timeout_ms = 10;
            vs.buffer_count = cfg.camera.buffer_count;
            vs.timestamp_offset_us = cfg.camera.timestamp_offset_us;
            v4l2 = std::make_unique<hal::v4l2::V4l2Camera>(vs);
            if (!v4l2->open(clock.now_us())) {
                std::fprintf(stderr, "grab: %s\n", v4l2->last_error());
                return 1;
            }
            cam = v4l2.get();
            real_time = true;
        } else if (source.rfind("replay:", 0) == 0) {
            auto reader = hal::replay::open_reader(source.substr(7), err);
            if (!reader) {
                std::fprintf(stderr, "grab: %s\n", err.c_str());
                return 1;
            }
            replay = std::make_unique<hal::replay::ReplaySource>(std::move(reader), cfg.loop.period_us);
            cam = replay.get();
        } else {
            std::fprintf(stderr, "grab: --source \"%s\": not sim, v4l2 or replay:PATH\n", source.c_str());
            return 2;
        }
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "grab: %s\n", ex.what());
        return 1;
    }

    // One capture a loop period (real time for a device; the recording's or the field's own
    // clock otherwise), keeping every K-th good frame.
    hal::CameraFrame frame;
    hal::Micros t = real_time ? clock.now_us() : 0;
    long good = 0, failures = 0;
    std::uint32_t last_seq = ~0u;
    while (w.written < n) {
        if (real_time) clock.sleep_until_us(t);
        const hal::CaptureStatus s = cam->capture(frame, real_time ? clock.now_us() : t);
        t += cfg.loop.period_us;
        if (s != hal::CaptureStatus::ok) {
            if (replay && replay->finished()) break;
            if (++failures > 200) {
                std::fprintf(stderr, "grab: %ld captures failed in a row (last: %s)%s%s\n", failures,
                             hal::capture_status_name(s), v4l2 ? ": " : "", v4l2 ? v4l2->last_error() : "");
                return 1;
            }
            continue;
        }
        failures = 0;
        if (frame.sequence == last_seq) continue;  // the same frame again
        last_seq = frame.sequence;
        if (good++ % every) continue;
        const int index = w.written;
        if (!w.put(frame, err)) {
            std::fprintf(stderr, "grab: %s\n", err.c_str());
            return 1;
        }
        if (sim && labels) {
            char name[96];
            std::snprintf(name, sizeof name, "/frame_%06d_labels.png", index);
            if (!write_labels(out_dir + name, sim->labels(), err)) {
                std::fprintf(stderr, "grab: %s\n", err.c_str());
                return 1;
            }
        }
    }
    std::printf("grab: %d frames from %s to %s%s\n", w.written, source.c_str(), out_dir.c_str(),
                sim && labels ? " (with 80x60 label PNGs for tools/calibrate)" : "");
    if (v4l2) {
        char buf[512];
        std::printf("v4l2: %s\n", v4l2->format_counters(buf, sizeof buf));
    }
    return w.written > 0 ? 0 : 1;
}
