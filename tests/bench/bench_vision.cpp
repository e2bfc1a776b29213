// Vision stage and end-to-end timings for each classifier, with the OpenCV pipeline that
// produces the same outputs timed in the same run; ends with `bench: NAME VALUE UNIT` lines.
// The bench lines are medians of the thread's CPU time per frame: on the shared 2-core machine
// wall time also counts the time other jobs held the core (the console table shows both).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "tests/vision/synth.hpp"
#include "vision/classifiers.hpp"
#include "vision/features.hpp"
#include "vision/geometry.hpp"
#include "vision/huv.hpp"
#include "vision/objects.hpp"
#include "vision/pipeline.hpp"
#include "vision/regions.hpp"
#include "vision/resize.hpp"
#include "vision/wall_profile.hpp"
#include "vision/simd.hpp"

namespace {

using namespace vision;

constexpr int kFrames = 16;  // cycled, so branch predictors cannot learn one frame

template <int W, int H>
struct FrameSet {
    std::vector<std::unique_ptr<Image<Rgb8, W, H>>> f;
    FrameSet(int w, int h, std::uint32_t seed) {
        std::mt19937 rng(seed);
        for (int i = 0; i < kFrames; ++i) {
            synth::Scene s = synth::random_scene(rng);
            s.line = true;  // every frame has a line region for the features
            f.emplace_back(new Image<Rgb8, W, H>());
            synth::render(s, *f.back(), w, h, seed + i);
        }
    }
    View<const Rgb8> operator[](int i) const { return view(static_cast<const Image<Rgb8, W, H>&>(*f[i % kFrames])); }
};

const FrameSet<160, 120>& frames160() {
    static FrameSet<160, 120> s(160, 120, 100);
    return s;
}
const FrameSet<640, 480>& frames640() {
    static FrameSet<640, 480> s(640, 480, 200);
    return s;
}

// ---- our stages -------------------------------------------------------------------------------

void BM_resize_160x120(benchmark::State& st) {
    static Image<Rgb8, 80, 60> dst;
    dst.set_size(80, 60);
    int i = 0;
    for (auto _ : st) {
        resize_box(frames160()[i++], 2, view(dst));
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_resize_160x120);
// The portable code of the same stage (Isa::portable): what a CPU without a vector path runs.
void BM_resize_portable_160x120(benchmark::State& st) {
    static Image<Rgb8, 80, 60> dst;
    dst.set_size(80, 60);
    int i = 0;
    for (auto _ : st) {
        resize_box(frames160()[i++], 2, view(dst), Isa::portable);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_resize_portable_160x120);

// Work images (80x60) of the 16 frames, HUV included, for the per-stage benchmarks.
struct WorkSet {
    Image<Rgb8, 80, 60> rgb[kFrames];
    Image<Huv8, 80, 60> huv[kFrames];
    Image<std::uint8_t, 80, 60> map[kFrames];
    WorkSet() {
        BruceClassifier b;
        b.configure(default_thresholds());
        for (int i = 0; i < kFrames; ++i) {
            rgb[i].set_size(80, 60);
            huv[i].set_size(80, 60);
            map[i].set_size(80, 60);
            resize_box(frames160()[i], 2, view(rgb[i]));
            rgb_to_huv(view(static_cast<const Image<Rgb8, 80, 60>&>(rgb[i])), view(huv[i]));
            b.classify(view(static_cast<const Image<Rgb8, 80, 60>&>(rgb[i])),
                       view(static_cast<const Image<Huv8, 80, 60>&>(huv[i])), view(map[i]));
        }
    }
};
const WorkSet& work() {
    static WorkSet* w = new WorkSet();
    return *w;
}

void BM_huv_80x60(benchmark::State& st) {
    static Image<Huv8, 80, 60> dst;
    dst.set_size(80, 60);
    int i = 0;
    for (auto _ : st) {
        rgb_to_huv(view(work().rgb[i++ % kFrames]), view(dst));
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_huv_80x60);
void BM_huv_portable_80x60(benchmark::State& st) {
    static Image<Huv8, 80, 60> dst;
    dst.set_size(80, 60);
    int i = 0;
    for (auto _ : st) {
        rgb_to_huv(view(work().rgb[i++ % kFrames]), view(dst), Isa::portable);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_huv_portable_80x60);

// Bruce's lookup on the portable code (Isa::portable) when `portable`, else on this CPU's best path.
template <class C>
void classify_bench(benchmark::State& st, bool portable = false) {
    static C c;
    c.configure(default_thresholds());
    if constexpr (std::is_same_v<C, BruceClassifier>) c.set_isa(portable ? Isa::portable : best_isa());
    static Image<std::uint8_t, 80, 60> out;
    out.set_size(80, 60);
    int i = 0;
    for (auto _ : st) {
        const int k = i++ % kFrames;
        c.classify(view(work().rgb[k]), view(work().huv[k]), view(out));
        benchmark::ClobberMemory();
    }
}
void BM_classify_linear_80x60(benchmark::State& st) { classify_bench<LinearClassifier>(st); }
void BM_classify_bruce_80x60(benchmark::State& st) { classify_bench<BruceClassifier>(st); }
void BM_classify_alife_80x60(benchmark::State& st) { classify_bench<AlifeClassifier>(st); }
void BM_classify_bruce_portable_80x60(benchmark::State& st) { classify_bench<BruceClassifier>(st, true); }
BENCHMARK(BM_classify_linear_80x60);
BENCHMARK(BM_classify_bruce_80x60);
BENCHMARK(BM_classify_alife_80x60);
BENCHMARK(BM_classify_bruce_portable_80x60);

void BM_regions_80x60(benchmark::State& st) {
    static StaticRegionFinder<4800, 512, 60> f;
    int i = 0;
    for (auto _ : st) {
        f.find(view(work().map[i++ % kFrames]));
        benchmark::DoNotOptimize(f.num_regions());
    }
}
BENCHMARK(BM_regions_80x60);

void BM_features_80x60(benchmark::State& st) {
    static StaticRegionFinder<4800, 512, 60> f[kFrames];
    static StaticFeatureScratch<80, 60> scratch;
    int line[kFrames];
    for (int k = 0; k < kFrames; ++k) {
        f[k].find(view(work().map[k]));
        line[k] = f[k].largest(kLineIndex, 12);
    }
    int i = 0;
    LineFeatures lf;
    for (auto _ : st) {
        const int k = i++ % kFrames;
        if (line[k] >= 0) region_features(f[k], line[k], scratch.scratch(), lf);
        benchmark::DoNotOptimize(lf);
    }
}
BENCHMARK(BM_features_80x60);

// The work images' regions, once, for the stages after regions (geometry, wall profile).
struct RegionSet {
    StaticRegionFinder<4800, 512, 60> f[kFrames];
    RegionSet() {
        for (int k = 0; k < kFrames; ++k) f[k].find(view(work().map[k]));
    }
};
const RegionSet& region_set() {
    static RegionSet* r = new RegionSet();
    return *r;
}

// Objects chosen and located on the floor (ball, goal, line).
void BM_geometry_80x60(benchmark::State& st) {
    const VisionConfig cfg;
    const CameraRays rays(cfg.camera);
    int i = 0;
    for (auto _ : st) {
        Percept out;
        benchmark::DoNotOptimize(observe_objects(region_set().f[i++ % kFrames], cfg, rays, 60, out));
        benchmark::DoNotOptimize(out);
    }
}
BENCHMARK(BM_geometry_80x60);

void BM_wall_profile_80x60(benchmark::State& st) {
    const VisionConfig cfg;
    static WallProfiler w;
    w.configure(CameraRays(cfg.camera), 2, cfg.line_height_cm, 80, 60);
    WallProfile out;
    int i = 0;
    for (auto _ : st) {
        w.profile(region_set().f[i++ % kFrames], kLineIndex, cfg.min_area_px[kLineIndex], 80, 60, out);
        benchmark::DoNotOptimize(out);
    }
    st.counters["points"] = out.n;
}
BENCHMARK(BM_wall_profile_80x60);

void e2e(benchmark::State& st, ClassifierKind kind, bool portable = false) {
    static Pipeline p;
    VisionConfig cfg;
    cfg.classifier = kind;
    cfg.simd_auto = !portable;
    cfg.simd = Isa::portable;
    p.init(cfg);
    Percept out;
    int i = 0;
    for (auto _ : st) {
        p.process(frames160()[i], i, out);
        ++i;
        benchmark::DoNotOptimize(out);
    }
    st.counters["line_seen"] = out.line_seen;
}
void BM_e2e_linear_160x120(benchmark::State& st) { e2e(st, ClassifierKind::linear); }
void BM_e2e_bruce_160x120(benchmark::State& st) { e2e(st, ClassifierKind::bruce); }
void BM_e2e_alife_160x120(benchmark::State& st) { e2e(st, ClassifierKind::alife); }
// The same on the portable code (that pipeline's choice): what a CPU without vector paths runs.
void BM_e2e_bruce_portable_160x120(benchmark::State& st) { e2e(st, ClassifierKind::bruce, true); }
BENCHMARK(BM_e2e_linear_160x120);
BENCHMARK(BM_e2e_bruce_160x120);
BENCHMARK(BM_e2e_alife_160x120);
BENCHMARK(BM_e2e_bruce_portable_160x120);

// HUV + Bruce + regions without resize, to show the cost per pixel holds at 4x and 64x pixels.
template <int W, int H, class Frames>
void classify_regions(benchmark::State& st, const Frames& fr) {
    static Image<Huv8, W, H> huv;
    static Image<std::uint8_t, W, H> map;
    static StaticRegionFinder<W * H / 4, 4096, H> f;
    static BruceClassifier b;
    b.configure(default_thresholds());
    huv.set_size(W, H);
    map.set_size(W, H);
    int i = 0;
    for (auto _ : st) {
        const View<const Rgb8> rgb = fr[i++];
        rgb_to_huv(rgb, view(huv));
        b.classify(rgb, view(static_cast<const Image<Huv8, W, H>&>(huv)), view(map));
        f.find(view(static_cast<const Image<std::uint8_t, W, H>&>(map)));
        benchmark::DoNotOptimize(f.num_regions());
    }
}
// The stages one by one without resize at 160x120 and 640x480 (HUV, Bruce, linear, regions).
template <int W, int H>
struct BigWork {
    Image<Huv8, W, H> huv[2];
    Image<std::uint8_t, W, H> map[2];
};
template <int W, int H, class Frames>
BigWork<W, H>& big_work(const Frames& fr) {
    static BigWork<W, H>* w = [&] {
        auto* b = new BigWork<W, H>();
        BruceClassifier c;
        c.configure(default_thresholds());
        for (int i = 0; i < 2; ++i) {
            b->huv[i].set_size(W, H);
            b->map[i].set_size(W, H);
            rgb_to_huv(fr[i], view(b->huv[i]));
            c.classify(fr[i], view(static_cast<const Image<Huv8, W, H>&>(b->huv[i])), view(b->map[i]));
        }
        return b;
    }();
    return *w;
}
template <int W, int H, class Frames>
void stage_huv(benchmark::State& st, const Frames& fr) {
    static Image<Huv8, W, H> out;
    out.set_size(W, H);
    int i = 0;
    for (auto _ : st) {
        rgb_to_huv(fr[i++ % 2], view(out));
        benchmark::ClobberMemory();
    }
}
template <int W, int H, class C, class Frames>
void stage_classify(benchmark::State& st, const Frames& fr) {
    BigWork<W, H>& b = big_work<W, H>(fr);
    static C c;
    c.configure(default_thresholds());
    static Image<std::uint8_t, W, H> out;
    out.set_size(W, H);
    int i = 0;
    for (auto _ : st) {
        const int k = i++ % 2;
        c.classify(fr[k], view(static_cast<const Image<Huv8, W, H>&>(b.huv[k])), view(out));
        benchmark::ClobberMemory();
    }
}
template <int W, int H, class Frames>
void stage_regions(benchmark::State& st, const Frames& fr) {
    BigWork<W, H>& b = big_work<W, H>(fr);
    static StaticRegionFinder<W * H / 4, 4096, H> f;
    int i = 0;
    for (auto _ : st) {
        f.find(view(static_cast<const Image<std::uint8_t, W, H>&>(b.map[i++ % 2])));
        benchmark::DoNotOptimize(f.num_regions());
    }
}
void BM_huv_160x120(benchmark::State& st) { stage_huv<160, 120>(st, frames160()); }
void BM_huv_640x480(benchmark::State& st) { stage_huv<640, 480>(st, frames640()); }
void BM_classify_bruce_160x120(benchmark::State& st) { stage_classify<160, 120, BruceClassifier>(st, frames160()); }
void BM_classify_bruce_640x480(benchmark::State& st) { stage_classify<640, 480, BruceClassifier>(st, frames640()); }
void BM_classify_linear_160x120(benchmark::State& st) { stage_classify<160, 120, LinearClassifier>(st, frames160()); }
void BM_classify_linear_640x480(benchmark::State& st) { stage_classify<640, 480, LinearClassifier>(st, frames640()); }
void BM_regions_160x120(benchmark::State& st) { stage_regions<160, 120>(st, frames160()); }
void BM_regions_640x480(benchmark::State& st) { stage_regions<640, 480>(st, frames640()); }
BENCHMARK(BM_huv_160x120);
BENCHMARK(BM_huv_640x480);
BENCHMARK(BM_classify_bruce_160x120);
BENCHMARK(BM_classify_bruce_640x480);
BENCHMARK(BM_classify_linear_160x120);
BENCHMARK(BM_classify_linear_640x480);
BENCHMARK(BM_regions_160x120);
BENCHMARK(BM_regions_640x480);

void BM_classify_regions_bruce_160x120(benchmark::State& st) { classify_regions<160, 120>(st, frames160()); }
void BM_classify_regions_bruce_640x480(benchmark::State& st) { classify_regions<640, 480>(st, frames640()); }
BENCHMARK(BM_classify_regions_bruce_160x120);
BENCHMARK(BM_classify_regions_bruce_640x480);

// ---- the OpenCV peer -------------------------------------------------------------------------

struct CvPipeline {
    cv::Mat small, hsv, ycc, huv, m_rgb, m_huv, mask, labels, stats, cents, dt, padded;
    cv::Scalar lo_rgb[3], hi_rgb[3], lo_huv[3], hi_huv[3];
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Point> hull;
    CvPipeline() {
        const Thresholds t = default_thresholds();
        for (int k = 0; k < 3; ++k) {
            const ClassThresholds& c = t.cls[k];
            lo_rgb[k] = cv::Scalar(c.lo[0], c.lo[1], c.lo[2]);
            hi_rgb[k] = cv::Scalar(c.hi[0], c.hi[1], c.hi[2]);
            lo_huv[k] = cv::Scalar(c.lo[3], c.lo[4], c.lo[5]);
            hi_huv[k] = cv::Scalar(c.hi[3], c.hi[4], c.hi[5]);
        }
    }
    // Same outputs as ours: per class the largest region's area, box, centroid; the line
    // region's ten features.
    double run(const cv::Mat& in, bool resize) {
        if (resize) cv::resize(in, small, cv::Size(in.cols / 2, in.rows / 2), 0, 0, cv::INTER_AREA);
        else small = in;
        cv::cvtColor(small, hsv, cv::COLOR_RGB2HSV_FULL);
        cv::cvtColor(small, ycc, cv::COLOR_RGB2YCrCb);
        huv.create(small.size(), CV_8UC3);
        const int from_to[] = {0, 0, 5, 1, 4, 2};  // H, Cb (= U), Cr (= V)
        const cv::Mat srcs[] = {hsv, ycc};
        cv::mixChannels(srcs, 2, &huv, 1, from_to, 3);
        double acc = 0;
        for (int k = 0; k < 3; ++k) {
            cv::inRange(small, lo_rgb[k], hi_rgb[k], m_rgb);
            cv::inRange(huv, lo_huv[k], hi_huv[k], m_huv);
            cv::bitwise_and(m_rgb, m_huv, mask);
            const int n = cv::connectedComponentsWithStats(mask, labels, stats, cents, 4, CV_32S);
            int best = -1;
            for (int l = 1; l < n; ++l)
                if (best < 0 || stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = l;
            if (best < 0) continue;
            acc += stats.at<int>(best, cv::CC_STAT_AREA) + cents.at<double>(best, 0);
            if (k != kLineIndex) continue;
            cv::compare(labels, best, mask, cv::CMP_EQ);
            contours.clear();
            cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
            if (contours.empty()) continue;
            const std::vector<cv::Point>& c = contours[0];
            const double len = cv::arcLength(c, true);
            const cv::Moments mo = cv::moments(mask, true);
            const double cx = mo.m10 / mo.m00, cy = mo.m01 / mo.m00;
            double sum = 0, sum2 = 0;
            for (const cv::Point& p : c) {
                const double r = std::hypot(p.x - cx, p.y - cy);
                sum += r;
                sum2 += r * r;
            }
            const double roundness = 1 - std::sqrt(std::max(0.0, sum2 / c.size() - std::pow(sum / c.size(), 2))) / (sum / c.size());
            cv::convexHull(c, hull);
            const double convexity = mo.m00 / std::max(1.0, cv::contourArea(hull));
            const double phi = -0.5 * std::atan2(2 * mo.mu11, mo.mu20 - mo.mu02);
            cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
            cv::distanceTransform(padded, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE);
            double mx;
            cv::Point loc;
            cv::minMaxLoc(dt, nullptr, &mx, nullptr, &loc);
            int runs = 0;
            for (int y = 0; y < mask.rows; ++y) {
                const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
                for (int x = 0; x < mask.cols; ++x) runs += r[x] && (x == 0 || !r[x - 1]);
            }
            acc += len + roundness + convexity + phi + mx + loc.x + mo.m00 / runs;
        }
        return acc;
    }
};

template <class Frames>
std::vector<cv::Mat> as_mats(const Frames& fr) {
    std::vector<cv::Mat> v;
    for (int i = 0; i < kFrames; ++i) {
        const View<const Rgb8> f = fr[i];
        v.push_back(cv::Mat(f.height, f.width, CV_8UC3, const_cast<Rgb8*>(f.data), f.stride * sizeof(Rgb8)).clone());
    }
    return v;
}

void opencv_bench(benchmark::State& st, const std::vector<cv::Mat>& mats, bool resize) {
    cv::setNumThreads(1);
    CvPipeline p;
    int i = 0;
    for (auto _ : st) {
        benchmark::DoNotOptimize(p.run(mats[i++ % kFrames], resize));
    }
}
void BM_opencv_e2e_160x120(benchmark::State& st) {
    static const auto m = as_mats(frames160());
    opencv_bench(st, m, true);
}
void BM_opencv_noresize_160x120(benchmark::State& st) {
    static const auto m = as_mats(frames160());
    opencv_bench(st, m, false);
}
void BM_opencv_noresize_640x480(benchmark::State& st) {
    static const auto m = as_mats(frames640());
    opencv_bench(st, m, false);
}
BENCHMARK(BM_opencv_e2e_160x120);
BENCHMARK(BM_opencv_noresize_160x120);
BENCHMARK(BM_opencv_noresize_640x480);

// ---- reporting -----------------------------------------------------------------------------------

class MedianReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> median_us;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs)
            if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
                median_us[r.run_name.function_name] = r.GetAdjustedCPUTime();
        ConsoleReporter::ReportRuns(runs);
    }
};

}  // namespace

int main(int argc, char** argv) {
    // Medians need repetitions; add them unless the caller chose.
    std::vector<char*> args(argv, argv + argc);
    bool reps = false;
    for (int i = 1; i < argc; ++i) reps |= std::strncmp(argv[i], "--benchmark_repetitions", 23) == 0;
    static char rep_arg[] = "--benchmark_repetitions=9";
    static char agg_arg[] = "--benchmark_report_aggregates_only=true";
    if (!reps) {
        args.push_back(rep_arg);
        args.push_back(agg_arg);
    }
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    // Every benchmark in microseconds.
    MedianReporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    auto get = [&](const char* name) {
        const auto it = rep.median_us.find(name);
        return it == rep.median_us.end() ? -1.0 : it->second / 1000.0;  // ns -> us
    };
    struct Line {
        const char* bench;
        const char* name;
    };
    const Line lines[] = {
        {"BM_resize_160x120", "vision.resize.160x120"},
        {"BM_huv_80x60", "vision.huv.80x60"},
        {"BM_classify_linear_80x60", "vision.classify.80x60.linear"},
        {"BM_classify_bruce_80x60", "vision.classify.80x60.bruce"},
        {"BM_classify_alife_80x60", "vision.classify.80x60.alife"},
        {"BM_regions_80x60", "vision.regions.80x60"},
        {"BM_features_80x60", "vision.features.80x60"},
        {"BM_geometry_80x60", "vision.geometry.80x60"},
        {"BM_wall_profile_80x60", "vision.wall_profile.80x60"},
        {"BM_e2e_linear_160x120", "vision.e2e.160x120.linear"},
        {"BM_e2e_bruce_160x120", "vision.e2e.160x120.bruce"},
        {"BM_e2e_alife_160x120", "vision.e2e.160x120.alife"},
        {"BM_e2e_bruce_portable_160x120", "vision.e2e.160x120.bruce_portable"},
        {"BM_huv_160x120", "vision.huv.160x120"},
        {"BM_huv_640x480", "vision.huv.640x480"},
        {"BM_classify_bruce_160x120", "vision.classify.160x120.bruce"},
        {"BM_classify_bruce_640x480", "vision.classify.640x480.bruce"},
        {"BM_classify_linear_160x120", "vision.classify.160x120.linear"},
        {"BM_classify_linear_640x480", "vision.classify.640x480.linear"},
        {"BM_regions_160x120", "vision.regions.160x120"},
        {"BM_regions_640x480", "vision.regions.640x480"},
        {"BM_classify_regions_bruce_160x120", "vision.classify_regions.160x120.bruce"},
        {"BM_classify_regions_bruce_640x480", "vision.classify_regions.640x480.bruce"},
        {"BM_opencv_e2e_160x120", "opencv.e2e.160x120"},
        {"BM_opencv_noresize_160x120", "opencv.noresize.160x120"},
        {"BM_opencv_noresize_640x480", "opencv.noresize.640x480"},
    };
    for (const Line& l : lines) {
        const double v = get(l.bench);
        if (v >= 0) std::printf("bench: %s %.2f us\n", l.name, v);
    }
    const double ours = get("BM_e2e_bruce_160x120"), cv160 = get("BM_opencv_e2e_160x120");
    if (ours > 0 && cv160 > 0) std::printf("bench: vision.opencv_ratio.160x120 %.1f x\n", cv160 / ours);
    // Each stage of the default pipeline (Bruce) and the whole, as a same-run ratio: OpenCV's
    // whole pipeline over the stage (what make bench-check compares with its accepted table).
    const Line stages[] = {
        {"BM_resize_160x120", "resize"},     {"BM_huv_80x60", "huv"},
        {"BM_classify_bruce_80x60", "classify"}, {"BM_regions_80x60", "regions"},
        {"BM_features_80x60", "features"},   {"BM_geometry_80x60", "geometry"},
        {"BM_wall_profile_80x60", "wall_profile"}, {"BM_e2e_bruce_160x120", "whole"},
        {"BM_e2e_bruce_portable_160x120", "whole_portable"},
        {"BM_resize_portable_160x120", "resize_portable"}, {"BM_huv_portable_80x60", "huv_portable"},
        {"BM_classify_bruce_portable_80x60", "classify_portable"},
    };
    for (const Line& l : stages) {
        const double v = get(l.bench);
        if (v <= 0 || cv160 <= 0) continue;
        std::printf("bench: vision.stage.%s %.3f us\n", l.name, v);
        std::printf("bench: vision.stage_ratio.%s %.1f x\n", l.name, cv160 / v);
    }
    const double c160 = get("BM_classify_regions_bruce_160x120"), c640 = get("BM_classify_regions_bruce_640x480");
    const double o160 = get("BM_opencv_noresize_160x120"), o640 = get("BM_opencv_noresize_640x480");
    if (c160 > 0) std::printf("bench: vision.ns_per_px.160x120 %.2f ns\n", c160 * 1000 / (160 * 120));
    if (c640 > 0) std::printf("bench: vision.ns_per_px.640x480 %.2f ns\n", c640 * 1000 / (640 * 480));
    if (c640 > 0 && o640 > 0) std::printf("bench: vision.opencv_ratio.640x480 %.1f x\n", o640 / c640);
    if (c160 > 0 && o160 > 0) std::printf("bench: vision.opencv_ratio.noresize.160x120 %.1f x\n", o160 / c160);
    benchmark::Shutdown();
    return 0;
}
