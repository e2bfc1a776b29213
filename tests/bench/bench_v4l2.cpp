// Cost of the V4L2 grabber's per-frame work: converting one mapped buffer into the 160x120 RGB
// capture image (BGR24 and YUYV at 160x120, YUYV 640x480 with the 4x4 box mean), and one whole
// capture() call against the in-process fake driver, each with OpenCV doing the same conversion
// as the peer (cvtColor, plus resize INTER_AREA for the downscale). CPU-time medians of 5 runs.
#include <benchmark/benchmark.h>
#include <linux/videodev2.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "hal/v4l2/camera.hpp"
#include "hal/v4l2/convert.hpp"
// Benchmarks are one file each: the fake driver is compiled in here.
#include "tests/v4l2/fake_v4l2.cpp"

using namespace hal::v4l2;

namespace {

struct Src {
    FrameLayout l;
    std::vector<std::uint8_t> bytes;
};

Src make_src(PixFmt f, int w, int h) {
    Src s;
    s.l = FrameLayout{f, w, h, w * bytes_per_pixel(f)};
    char err[200];
    if (!plan_layout(s.l, err, sizeof err)) std::abort();
    s.bytes.resize(static_cast<std::size_t>(s.l.bytesperline) * h);
    cv::Mat m(1, static_cast<int>(s.bytes.size()), CV_8U, s.bytes.data());
    cv::randu(m, 16, 235);
    return s;
}

void run_ours(benchmark::State& st, PixFmt f, int w, int h) {
    const Src s = make_src(f, w, h);
    auto out = std::make_unique<vision::CaptureImage>();
    for (auto _ : st) {
        convert_frame(s.bytes.data(), s.l, *out);
        benchmark::DoNotOptimize(out->px[0]);
        benchmark::ClobberMemory();
    }
}

void run_peer(benchmark::State& st, PixFmt f, int w, int h) {
    Src s = make_src(f, w, h);
    const cv::Mat in(h, w, f == PixFmt::yuyv ? CV_8UC2 : CV_8UC3, s.bytes.data(),
                     static_cast<std::size_t>(s.l.bytesperline));
    cv::Mat rgb(h, w, CV_8UC3), small(120, 160, CV_8UC3);
    const int code = f == PixFmt::yuyv ? cv::COLOR_YUV2RGB_YUYV : cv::COLOR_BGR2RGB;
    for (auto _ : st) {
        cv::cvtColor(in, rgb, code);
        if (w != 160) cv::resize(rgb, small, small.size(), 0, 0, cv::INTER_AREA);
        benchmark::DoNotOptimize(rgb.data);
        benchmark::DoNotOptimize(small.data);
        benchmark::ClobberMemory();
    }
}

void BM_Bgr24_160(benchmark::State& st) { run_ours(st, PixFmt::bgr24, 160, 120); }
void BM_PeerBgr24_160(benchmark::State& st) { run_peer(st, PixFmt::bgr24, 160, 120); }
void BM_Yuyv_160(benchmark::State& st) { run_ours(st, PixFmt::yuyv, 160, 120); }
void BM_PeerYuyv_160(benchmark::State& st) { run_peer(st, PixFmt::yuyv, 160, 120); }
void BM_Yuyv_640(benchmark::State& st) { run_ours(st, PixFmt::yuyv, 640, 480); }
void BM_PeerYuyv_640(benchmark::State& st) { run_peer(st, PixFmt::yuyv, 640, 480); }

// A whole capture(): poll, DQBUF, convert, timestamp, QBUF (the fake's bookkeeping included,
// its frame painting excluded).
void BM_Capture_Bgr24_160(benchmark::State& st) {
    fake_v4l2::FakeDriver drv;
    V4l2Settings s;
    V4l2Camera cam(s, drv);
    if (!cam.open(0)) std::abort();
    auto frame = std::make_unique<hal::CameraFrame>();
    for (auto _ : st) {
        st.PauseTiming();
        drv.deliver();
        st.ResumeTiming();
        if (cam.capture(*frame, 0) != hal::CaptureStatus::ok) std::abort();
    }
}

BENCHMARK(BM_Bgr24_160);
BENCHMARK(BM_PeerBgr24_160);
BENCHMARK(BM_Yuyv_160);
BENCHMARK(BM_PeerYuyv_160);
BENCHMARK(BM_Yuyv_640);
BENCHMARK(BM_PeerYuyv_640);
BENCHMARK(BM_Capture_Bgr24_160);

class Collect : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs)
            if (r.aggregate_name == "median")
                us[r.run_name.function_name] = r.GetAdjustedCPUTime() / 1000.0;  // ns -> us
    }
    double get(const std::string& k) const {
        auto it = us.find(k);
        return it == us.end() ? NAN : it->second;
    }
    std::map<std::string, double> us;
};

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);  // CPU time counts this thread only: keep the peer on it too
    std::vector<char*> args(argv, argv + argc);
    std::string reps = "--benchmark_repetitions=5";
    args.push_back(reps.data());
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    Collect rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    std::printf("\n");
    const struct { const char* ours; const char* peer; const char* name; } pairs[] = {
        {"BM_Bgr24_160", "BM_PeerBgr24_160", "bgr24_160x120"},
        {"BM_Yuyv_160", "BM_PeerYuyv_160", "yuyv_160x120"},
        {"BM_Yuyv_640", "BM_PeerYuyv_640", "yuyv_640x480_to_160x120"},
    };
    for (const auto& p : pairs) {
        const double a = rep.get(p.ours), b = rep.get(p.peer);
        std::printf("bench: v4l2.convert_%s_us %.1f us\n", p.name, a);
        std::printf("bench: v4l2.peer_opencv_%s_us %.1f us\n", p.name, b);
        std::printf("bench: v4l2.convert_%s_over_opencv %.2f x\n", p.name, a / b);
    }
    std::printf("bench: v4l2.capture_call_bgr24_160x120_us %.1f us\n",
                rep.get("BM_Capture_Bgr24_160"));
    return 0;
}
