// viewer: the live viewer. One window with the camera frame, the perception image (ball red, goal
// blue, line yellow), the objects' bearings and distances, the active behaviour and the command,
// and each stage's time, from the simulated field, a replay or a recorder log (the firmware run
// in this process), or a running firmware's live socket. Keys: space pause/run, n (or the right
// arrow) one cycle, s save the window as PNG, q or Esc quit. docs/replay.md.
#include <getopt.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tools/cli/args.hpp"
#include "firmware/config.hpp"
#include "tools/replay/opencv_replay.hpp"
#include "tools/viewer/sources.hpp"
#include "tools/viewer/view.hpp"

namespace {

void usage(std::FILE* f) {
    std::fprintf(f,
                 "usage: viewer [--config FILE] [--only K | --replay PATH | --log FILE | --connect SOCKET]\n"
                 "              [--cycles N] [--hold S] [--save FILE] [--fast] [--paused] [--headless]\n"
                 "  (default)        the config's world, e.g. the simulated field (config/soccer.ini)\n"
                 "  --only K         the simulated field placed as thesis trial K\n"
                 "  --replay PATH    recorded frames (a directory of PNG/PPM, a video, a recorder log),\n"
                 "                   [camera] source=replay:PATH with [robot] port=none\n"
                 "  --log FILE       a recorder log (the same as --replay FILE)\n"
                 "  --connect SOCK   a running firmware's live socket ([viewer] socket=SOCK)\n"
                 "  --cycles N       stop after N cycles (then wait for q, or --hold)\n"
                 "  --hold S         at the end keep the window S seconds, then exit\n"
                 "  --save FILE      write the last picture as PNG on exit\n"
                 "  --fast           do not pace at the loop rate\n"
                 "  --paused         start paused (n steps)\n"
                 "  --headless       no window: run, then --save (for scripts)\n");
}

constexpr int kGoOn = -1;  // parse_options: no exit yet, go on

struct Options {
    std::string config = "config/soccer.ini", replay, connect, save;
    int trial = 0;
    long cycles = 0;
    double hold_s = -1;
    bool fast = false, paused = false, headless = false;
    fw::Config cfg;  // the config file's, with --replay applied and the simulated clock
};

// The command line (and the config file) into `o`: kGoOn, or the exit code.
int parse_options(int argc, char** argv, Options& o) {
    const option opts[] = {{"config", required_argument, nullptr, 'c'}, {"only", required_argument, nullptr, 'k'},
                           {"replay", required_argument, nullptr, 'r'}, {"log", required_argument, nullptr, 'l'},
                           {"connect", required_argument, nullptr, 'C'}, {"cycles", required_argument, nullptr, 'n'},
                           {"hold", required_argument, nullptr, 'H'},   {"save", required_argument, nullptr, 'S'},
                           {"fast", no_argument, nullptr, 'f'},         {"paused", no_argument, nullptr, 'p'},
                           {"headless", no_argument, nullptr, 'x'},     {"help", no_argument, nullptr, 'h'},
                           {nullptr, 0, nullptr, 0}};
    int opt;
    while ((opt = getopt_long(argc, argv, "c:k:r:l:C:n:H:S:fpxh", opts, nullptr)) != -1) {
        switch (opt) {
            case 'c': o.config = optarg; break;
            case 'k': if (!cli::int_arg("viewer", "--only", optarg, 1, 20, o.trial)) return 2; break;
            case 'r':
            case 'l': o.replay = optarg; break;
            case 'C': o.connect = optarg; break;
            case 'n': if (!cli::int_arg("viewer", "--cycles", optarg, 0, 1000000000000LL, o.cycles)) return 2; break;
            case 'H': if (!cli::real_arg("viewer", "--hold", optarg, 0, 1e6, o.hold_s)) return 2; break;
            case 'S': o.save = optarg; break;
            case 'f': o.fast = true; break;
            case 'p': o.paused = true; break;
            case 'x': o.headless = true; break;
            case 'h': usage(stdout); return 0;
            default: usage(stderr); return 2;
        }
    }
    if (optind < argc || o.trial < 0 || o.cycles < 0 ||
        (o.headless && o.cycles == 0 && o.connect.empty() && o.replay.empty())) {
        usage(stderr);
        return 2;
    }
    std::string err;
    if (!o.config.empty() && !fw::load_config(o.config.c_str(), o.cfg, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    return kGoOn;
}

// The live socket (--connect) or the firmware in this process: false with a message.
bool open_source(Options& o, std::unique_ptr<tools::CycleSource>& src) {
    fw::Config& cfg = o.cfg;
    std::string err;
    if (!o.replay.empty()) {
        cfg.camera.source = fw::CameraSource::replay;
        cfg.camera.replay_path = o.replay;
        cfg.robot.port = "none";
    }
    cfg.loop.realtime = false;  // the viewer paces itself; the firmware runs on the simulated clock
    if (!o.connect.empty()) {
        auto live = std::make_unique<tools::LiveSource>();
        if (!live->init(cfg, o.connect, err)) {
            std::fprintf(stderr, "viewer: %s\n", err.c_str());
            return false;
        }
        src = std::move(live);
    } else {
        auto in = std::make_unique<tools::InProcessSource>();
        if (!in->init(cfg, o.trial, err)) {
            std::fprintf(stderr, "viewer: %s\n", err.c_str());
            return false;
        }
        src = std::move(in);
    }
    return true;
}

// One key of the window: false for quit (q, Esc).
bool handle_key(int key, bool& paused, bool& step_once, const tools::ViewState& state, const cv::Mat& canvas) {
    if (key == 'q' || key == 27) return false;
    if (key == ' ') paused = !paused;
    if (key == 'n' || key == 83 || key == 65363) {  // n, or the right arrow (two encodings)
        paused = true;
        step_once = true;
    }
    if (key == 's') {
        char name[64];
        std::snprintf(name, sizeof name, "viewer_%06llu.png", static_cast<unsigned long long>(state.cycle));
        if (cv::imwrite(name, canvas))
            std::printf("viewer: saved %s\n", name);
        else
            std::fprintf(stderr, "viewer: cannot write %s\n", name);
    }
    return true;
}

// Steps the source and draws until the end (headless) or a quit key: the cycles stepped.
long show(const Options& o, tools::CycleSource& src, tools::ViewState& state, cv::Mat& canvas) {
    const char* kWindow = "soccer viewer";
    if (!o.headless) cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);  // no Qt toolbar
    long n = 0;
    bool paused = o.paused, ended = false, step_once = false, announced = false;
    auto end_time = std::chrono::steady_clock::time_point::max();
    const int period_ms = static_cast<int>(src.period_us() / 1000);
    for (;;) {
        const auto t0 = std::chrono::steady_clock::now();
        if (!ended && (!paused || step_once)) {
            if (src.step(state))
                ++n;
            else
                ended = true;
            if (o.cycles > 0 && n >= o.cycles) ended = true;
            step_once = false;
            if (ended && o.hold_s >= 0)
                end_time = t0 + std::chrono::milliseconds(static_cast<long>(o.hold_s * 1000));
        }
        if (paused && !ended) state.status = "paused";
        else if (state.status == "paused") state.status.clear();
        tools::draw_view(state, canvas);
        if (o.headless) {
            if (ended) break;
            continue;
        }
        cv::imshow(kWindow, canvas);
        if (ended && !announced) {  // scripts (the Xvfb test) wait for this before a screenshot
            std::printf("viewer: holding the last cycle\n");
            std::fflush(stdout);
            announced = true;
        }
        const auto spent = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
        const int wait = ended || paused ? 50 : o.fast ? 1 : std::max(1, period_ms - static_cast<int>(spent.count()));
        if (!handle_key(cv::waitKey(wait), paused, step_once, state, canvas)) break;
        if (ended && std::chrono::steady_clock::now() >= end_time) break;
    }
    return n;
}

int run(Options& o) {
    tools::register_opencv_replay();  // PNG directories and videos: this is a development build
    std::unique_ptr<tools::CycleSource> src;
    if (!open_source(o, src)) return 1;
    auto state = std::make_unique<tools::ViewState>();
    cv::Mat canvas;
    const long n = show(o, *src, *state, canvas);
    if (!o.save.empty() && !cv::imwrite(o.save, canvas)) {
        std::fprintf(stderr, "viewer: cannot write %s\n", o.save.c_str());
        return 1;
    }
    // The last cycle in words, for scripts and tests (the same figures the window shows).
    const vision::Percept& p = state->percept;
    std::printf("viewer: %ld cycles, cycle %llu: %s v=%d w=%d ball %s %.1f deg %.1f cm (%.1f,%.1f) goal %s %.1f deg "
                "(%.1f,%.1f) line %s (%.1f,%.1f)\n",
                n, static_cast<unsigned long long>(state->cycle), behaviors::behaviour_name(state->active),
                state->trans_mm_s, state->rot_deg_s, p.ball.seen ? "+" : "-", p.ball.bearing_deg, p.ball.distance_cm,
                p.ball.cx, p.ball.cy, p.goal.seen ? "+" : "-", p.goal.bearing_deg, p.goal.cx, p.goal.cy,
                p.line_seen ? "+" : "-", p.line.cx, p.line.cy);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    const int rc = parse_options(argc, argv, o);
    if (rc != kGoOn) return rc;
    return run(o);
}
