// sim_v4l2: one experiment trial of the simulated field played through the real V4L2 grabber.
// Each cycle the simulated camera renders (and moves the field), the picture goes into a frame
// feed (tools/v4l2feed/feed.hpp), and the firmware's camera is hal/v4l2's grabber on [camera]
// device, which must be the fake device of the LD_PRELOAD shim reading that feed:
//   LD_PRELOAD=build/x86_64/lib/libfakev4l2.so FAKE_V4L2_FEED=/tmp/feed
//     build/x86_64/bin/sim_v4l2 --feed /tmp/feed --only 14
// Prints the trial's row as `experiments --only K` does, and the grabber's counters.
#include <fcntl.h>
#include <getopt.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "tools/cli/args.hpp"
#include "firmware/config.hpp"
#include "firmware/trial.hpp"
#include "hal/sim/cells.hpp"
#include "hal/v4l2/camera.hpp"
#include "tools/v4l2feed/feed.hpp"

namespace {

class FeedCamera final : public hal::FrameSource {
public:
    FeedCamera(v4l2feed::Frame* feed, hal::v4l2::V4l2Camera& cam) : feed_(feed), cam_(cam) {}
    hal::FrameSource* attach(hal::FrameSource& sim) {
        sim_ = &sim;
        return this;
    }
    hal::CaptureStatus capture(hal::CameraFrame& out, hal::Micros now_us) override {
        const hal::CaptureStatus s = sim_->capture(rendered_, now_us);
        if (s != hal::CaptureStatus::ok) return s;
        for (int y = 0; y < 120; ++y) std::memcpy(feed_->rgb + y * 160 * 3, rendered_.image.row(y), 160 * 3);
        feed_->age_us = now_us - rendered_.t_capture_us;
        ++feed_->sequence;  // after the pixels
        const hal::CaptureStatus c = cam_.capture(out, now_us);
        if (c == hal::CaptureStatus::ok) {
            // How far the grabber's time for the frame is from the render's: the real time that
            // passed between the feed's write and the dequeue (the capture latency's effect).
            const hal::Micros e = out.t_capture_us - rendered_.t_capture_us;
            max_error_us = std::max(max_error_us, e < 0 ? -e : e);
            if (e > 1000 || e < -1000) ++off_by_ms;
            ++frames;
        }
        return c;
    }
    hal::Micros max_error_us = 0;
    long frames = 0, off_by_ms = 0;

private:
    v4l2feed::Frame* feed_;
    hal::v4l2::V4l2Camera& cam_;
    hal::FrameSource* sim_ = nullptr;
    hal::CameraFrame rendered_;
};

hal::FrameSource* hook(hal::FrameSource& sim, void* ctx) { return static_cast<FeedCamera*>(ctx)->attach(sim); }

void usage(std::FILE* f) {
    std::fprintf(f, "usage: sim_v4l2 --feed FILE [--only K] [--seed S] [--config FILE] [--device DEV]\n"
                    "  K: thesis trial 1..20 (default 14); S: the experiments seed (default 1)\n");
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    std::string feed_path, config = "config/soccer.ini", device;
    int k = 14;
    unsigned long long seed = 1;
    fw::Config cfg;  // the config file's, with --device applied
};

// The command line (and the config file) into `o`: kGoOn, or the exit code.
int parse_options(int argc, char** argv, Options& o) {
    const option opts[] = {{"feed", required_argument, nullptr, 'f'},   {"only", required_argument, nullptr, 'k'},
                           {"seed", required_argument, nullptr, 's'},   {"config", required_argument, nullptr, 'c'},
                           {"device", required_argument, nullptr, 'd'}, {"help", no_argument, nullptr, 'h'},
                           {nullptr, 0, nullptr, 0}};
    int opt;
    while ((opt = getopt_long(argc, argv, "f:k:s:c:d:h", opts, nullptr)) != -1) {
        switch (opt) {
            case 'f': o.feed_path = optarg; break;
            case 'k': if (!cli::int_arg("sim_v4l2", "--only", optarg, 1, 20, o.k)) return 2; break;
            case 's': if (!cli::int_arg("sim_v4l2", "--seed", optarg, 0, 9223372036854775807LL, o.seed)) return 2; break;
            case 'c': o.config = optarg; break;
            case 'd': o.device = optarg; break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    if (o.feed_path.empty() || o.k < 1 || o.k > hal::sim::kThesisTrialCount) {
        usage(stderr);
        return 2;
    }
    std::string err;
    if (!fw::load_config(o.config.c_str(), o.cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (!o.device.empty()) o.cfg.camera.device = o.device;
    return kGoOn;
}

// The shared frame the fake device reads, mapped and stamped 160x120: null (printed) on failure.
v4l2feed::Frame* map_feed(const std::string& feed_path) {
    const int fd = open(feed_path.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ftruncate(fd, sizeof(v4l2feed::Frame)) != 0) {
        std::fprintf(stderr, "sim_v4l2: %s: %s\n", feed_path.c_str(), std::strerror(errno));
        return nullptr;
    }
    void* p = mmap(nullptr, sizeof(v4l2feed::Frame), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    close(fd);
    if (p == MAP_FAILED) {
        std::perror("sim_v4l2: mmap");
        return nullptr;
    }
    auto* feed = static_cast<v4l2feed::Frame*>(p);
    std::memcpy(feed->magic, v4l2feed::kMagic, sizeof feed->magic);
    feed->width = 160;
    feed->height = 120;
    return feed;
}

// The trial's row as experiments prints it (times per behaviour, duration, outcome).
void print_row(int k, const fw::TrialSpec& spec, const fw::TrialResult& r) {
    char conf[32];
    std::snprintf(conf, sizeof conf, "(%d,%d,%d)", spec.triplet.ball_cell, spec.triplet.robot_cell, spec.triplet.orientation);
    std::printf("%-5d %-11s", k, conf);
    for (int b = 1; b < static_cast<int>(behaviors::Behaviour::count); ++b) {
        if (r.behaviour_s[b] > 0)
            std::printf(" %9.1f", r.behaviour_s[b]);
        else
            std::printf(" %9s", "-");
    }
    std::printf(" %8.1f  %s\n", r.duration_s, fw::outcome_name(r.outcome));
}

int run(const Options& o) {
    const fw::Config& cfg = o.cfg;
    v4l2feed::Frame* feed = map_feed(o.feed_path);
    if (!feed) return 1;
    hal::v4l2::V4l2Settings vs;
    vs.device = cfg.camera.device;
    vs.input = cfg.camera.input;
    vs.poll_timeout_ms = cfg.camera.poll_timeout_ms;
    vs.buffer_count = cfg.camera.buffer_count;
    vs.timestamp_offset_us = cfg.camera.timestamp_offset_us;
    hal::v4l2::V4l2Camera cam(vs);
    if (!cam.open(0)) {
        std::fprintf(stderr, "sim_v4l2: %s (run it under the fake device's LD_PRELOAD shim)\n", cam.last_error());
        return 1;
    }
    FeedCamera feed_cam(feed, cam);
    fw::TrialSpec spec;
    spec.index = o.k;
    spec.triplet = hal::sim::kThesisTrials[o.k - 1];
    spec.seed = o.seed * 1000003ull + static_cast<unsigned long long>(o.k);  // as experiments numbers them
    spec.camera_hook = hook;
    spec.camera_ctx = &feed_cam;
    auto r = std::make_unique<fw::TrialResult>();
    fw::run_trial(cfg, spec, *r);
    if (r->outcome == fw::Outcome::setup_error) {
        std::fprintf(stderr, "sim_v4l2: %s\n", r->error);
        return 1;
    }
    print_row(o.k, spec, *r);
    char buf[512];
    std::printf("v4l2: %s\n", cam.format_counters(buf, sizeof buf));
    std::printf("capture time: the grabber's off the render's by more than 1 ms in %ld of %ld frames, at most %lld us\n",
                feed_cam.off_by_ms, feed_cam.frames, static_cast<long long>(feed_cam.max_error_us));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
