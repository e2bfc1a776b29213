// Cost of the simulated field: render and sensor chain per frame, physics per step and per
// 17 Hz cycle, and how much faster than real time the world + camera + base run
// (sim.realtime_factor: default camera effects, full 160 x 120 rays; issue #4's goal is 1000 x;
// sim.realtime_factor_sse2_rows: the same with the camera held to its SSE2/SSSE3 rows).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "hal/sim/sim_base.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"

using namespace hal;
using namespace hal::sim;

namespace {

constexpr Micros kCycleUs = 58'824;  // 17 Hz executive

CameraSimConfig clean_camera() {
    CameraSimConfig c;
    c.noise = c.gain_drift = c.vignetting = c.yuyv_chroma = c.motion_blur = false;
    return c;
}

// A moving layout with ball, goal and wall line in view.
SceneState scene(int k) {
    SceneState s;
    s.robot = Pose2{-40 + 0.1 * (k % 100), 10, 0.3 * std::sin(k * 0.01)};
    s.ball_x_cm = 30;
    s.ball_y_cm = -5;
    return s;
}

void BM_RenderGeometry(benchmark::State& st) {
    World w(WorldConfig{});
    Renderer r(w.config(), clean_camera());
    Radiance rad;
    LabelImage labels;
    int k = 0;
    for (auto _ : st) {
        r.render(scene(k++), rad, &labels);
        benchmark::DoNotOptimize(rad.r[100]);
    }
}
BENCHMARK(BM_RenderGeometry)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Peer: the classic way to draw a camera's view of a plane, OpenCV's warpPerspective of a top
// view of the floor through the floor-to-image homography. It draws the floor only (no walls,
// goal, ball, labels or shading), so it is a lower bound for any renderer of this scene.
void BM_PeerOpenCvFloorWarp(benchmark::State& st) {
    const WorldConfig w;
    const vision::CameraModel m;
    cv::Mat top(static_cast<int>(w.field.width_cm), static_cast<int>(w.field.length_cm + w.field.goal_depth_cm),
                CV_8UC3, cv::Scalar(58, 118, 62));
    cv::randu(top, cv::Scalar(50, 110, 55), cv::Scalar(66, 126, 70));
    cv::Mat out(120, 160, CV_8UC3);
    const double f = 80.0 / std::tan(m.hfov_deg * M_PI / 360), t = m.tilt_deg * M_PI / 180;
    int k = 0;
    for (auto _ : st) {
        const SceneState s = scene(k++);
        const double c = std::cos(s.robot.theta_rad), sn = std::sin(s.robot.theta_rad);
        // top-view pixel (col, row) -> field (col - 90, row - 60) -> lens-relative robot frame
        // -> camera (forward F, left L, up U) -> OpenCV (x = -L, y = -U, z = F) -> pixels.
        cv::Matx33d T(1, 0, -w.field.length_cm / 2, 0, 1, -w.field.width_cm / 2, 0, 0, 1);
        cv::Matx33d Rw(c, sn, -(c * s.robot.x_cm + sn * s.robot.y_cm) - m.mount_x_cm,
                       -sn, c, -(-sn * s.robot.x_cm + c * s.robot.y_cm) - m.mount_y_cm,
                       0, 0, -m.mount_height_cm);  // rows: rel x, rel y, rel z (z = 0 - h)
        cv::Matx33d Cam(std::cos(t), 0, std::sin(t),   // F
                        0, 1, 0,                       // L
                        -std::sin(t), 0, std::cos(t)); // U
        cv::Matx33d Cv(0, -1, 0, 0, 0, -1, 1, 0, 0);
        cv::Matx33d K(f, 0, 79.5, 0, f, 59.5, 0, 0, 1);
        const cv::Matx33d H = K * Cv * Cam * Rw * T;
        cv::warpPerspective(top, out, cv::Mat(H), out.size(), cv::INTER_NEAREST);
        benchmark::DoNotOptimize(out.data);
    }
    // Sanity of the peer: the floor covers most of the view (a wrong homography would map
    // most pixels off the top view and make the peer look cheaper than it is).
    int floor_px = 0;
    for (int y = 0; y < out.rows; ++y)
        for (int x = 0; x < out.cols; ++x) floor_px += out.at<cv::Vec3b>(y, x)[1] > 100;
    st.counters["floor_fraction"] = floor_px / 19200.0;
}
BENCHMARK(BM_PeerOpenCvFloorWarp)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void frame_bench(benchmark::State& st, const CameraSimConfig& c, bool labels_on = true) {
    World w(WorldConfig{});
    SimCamera cam(w, c);
    CameraFrame f;
    LabelImage labels;
    int k = 0;
    for (auto _ : st) {
        cam.render_scene(scene(k), k, k * 33'367, f, labels_on ? &labels : nullptr);
        ++k;
        benchmark::DoNotOptimize(f.image.px[100]);
    }
}
void BM_FrameClean(benchmark::State& st) { frame_bench(st, clean_camera()); }
void BM_FrameDefault(benchmark::State& st) { frame_bench(st, CameraSimConfig{}); }
// As the firmware asks for frames: no label image (the AVX-512 rows where the CPU has them).
void BM_FrameDefaultNoLabels(benchmark::State& st) { frame_bench(st, CameraSimConfig{}, false); }
BENCHMARK(BM_FrameClean)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FrameDefault)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FrameDefaultNoLabels)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_PhysicsStep(benchmark::State& st) {
    World w(WorldConfig{});
    w.place_robot(Pose2{-60, 0, 0});
    w.place_ball(0, 20, 40, -30);
    Micros t = 0;
    int k = 0;
    for (auto _ : st) {
        if ((k++ & 1023) == 0) {
            // Keep it driving around (and the ball rolling) rather than parked on a wall.
            w.command(30 * std::sin(k * 1e-3), 0.8 * std::cos(k * 7e-4), t);
            if (w.truth().stuck || std::hypot(w.truth().ball_vx_cm_s, w.truth().ball_vy_cm_s) < 1) {
                w.place_robot(Pose2{-60, 0, 0});
                w.place_ball(0, 20, 40, -30);
            }
        }
        t += w.config().step_us;
        w.advance_to(t);
    }
    benchmark::DoNotOptimize(w.truth().robot.x_cm);
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// One simulated second of what the executive does with the sim: 17 cycles of capture, poll,
// command; default camera effects.
// labels: whether the camera also makes the ground-truth label image (tools and tests ask for
// it; the firmware turns it off).
// sse2: the camera on its SSE2/SSSE3 rows even where the CPU has AVX-512 (the 16-lane rows
// are the default there; same bytes either way).
void sim_second(benchmark::State& st, const CameraSimConfig& c, bool labels = false, bool sse2 = false) {
    World w(WorldConfig{});
    SimCamera cam(w, c);
    cam.set_labels(labels);
    if (sse2) cam.use_avx512(false, false);
    SimBase base(w, BaseSimConfig{});
    CameraFrame f;
    BaseState bs;
    Micros t = 0;
    int k = 0;
    for (auto _ : st) {
        for (int i = 0; i < 17; ++i, ++k) {
            t += kCycleUs;
            cam.capture(f, t);
            base.poll(bs, t);
            base.command(BaseCommand{static_cast<std::int32_t>(250 * std::sin(k * 0.05)),
                                     static_cast<std::int32_t>(40 * std::cos(k * 0.03))}, t);
            if (w.truth().stuck) w.place_robot(Pose2{-40, 0, 0});
        }
        benchmark::DoNotOptimize(f.image.px[50]);
    }
}
// The world alone: physics advanced at the executive's 17 Hz cadence, no camera.
void BM_WorldSecond(benchmark::State& st) {
    World w(WorldConfig{});
    Micros t = 0;
    int k = 0;
    for (auto _ : st) {
        for (int i = 0; i < 17; ++i, ++k) {
            t += kCycleUs;
            w.command(25 * std::sin(k * 0.05), 0.7 * std::cos(k * 0.03), t + 20'000);
            w.advance_to(t);
            if (w.truth().stuck) w.place_robot(Pose2{-40, 0, 0});
        }
        benchmark::DoNotOptimize(w.truth().robot.x_cm);
    }
}
BENCHMARK(BM_WorldSecond)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_SimSecondDefault(benchmark::State& st) { sim_second(st, CameraSimConfig{}); }
void BM_SimSecondLabelsDefault(benchmark::State& st) { sim_second(st, CameraSimConfig{}, true); }
void BM_SimSecondSse2Default(benchmark::State& st) { sim_second(st, CameraSimConfig{}, false, true); }
void BM_SimSecondClean(benchmark::State& st) { sim_second(st, clean_camera()); }
void BM_SimSecondHalfRays(benchmark::State& st) {
    CameraSimConfig c;
    c.render_scale = 2;
    sim_second(st, c);
}
BENCHMARK(BM_SimSecondHalfRays)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimSecondDefault)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimSecondLabelsDefault)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimSecondSse2Default)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimSecondClean)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Console output as usual, and the CPU-time medians kept for the summary lines (the machine is
// shared: wall time under load is up to 2x the CPU time, CPU time is what a trial costs).
class Collect : public benchmark::ConsoleReporter {
public:
    Collect() : ConsoleReporter(OO_Tabular) {}  // no colour codes in front of the summary
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs)
            if (r.aggregate_name == "median") median_us[r.benchmark_name()] = r.GetAdjustedCPUTime();
        ConsoleReporter::ReportRuns(runs);
    }
    std::map<std::string, double> median_us;
};

double get(const Collect& c, const char* name) {
    for (const auto& [k, v] : c.median_us)
        if (k.rfind(name, 0) == 0) return v;
    return NAN;
}

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);  // CPU time counts this thread only: keep the peer on it too
    benchmark::Initialize(&argc, argv);
    Collect rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    const double render = get(rep, "BM_RenderGeometry"), clean = get(rep, "BM_FrameClean");
    const double def = get(rep, "BM_FrameDefault"), step = get(rep, "BM_PhysicsStep");
    const double sec_def = get(rep, "BM_SimSecondDefault"), sec_clean = get(rep, "BM_SimSecondClean");
    const double world_sec = get(rep, "BM_WorldSecond");
    const double steps_per_frame = 1e6 / 17.0 / 1000.0;
    const double peer = get(rep, "BM_PeerOpenCvFloorWarp");
    std::printf("bench: sim.render_geometry_us %.1f us\n", render);
    std::printf("bench: sim.peer_opencv_floor_warp_us %.1f us\n", peer);
    std::printf("bench: sim.render_over_opencv_floor_warp %.2f x\n", render / peer);
    std::printf("bench: sim.frame_clean_us %.1f us\n", clean);
    std::printf("bench: sim.frame_default_us %.1f us\n", def);
    std::printf("bench: sim.frame_default_no_labels_us %.1f us\n", get(rep, "BM_FrameDefaultNoLabels"));
    std::printf("bench: sim.physics_step_us %.3f us\n", step);
    std::printf("bench: sim.physics_per_frame_us %.1f us\n", step * steps_per_frame);
    std::printf("bench: sim.realtime_factor_world_only %.0f x\n", 1e6 / world_sec);
    std::printf("bench: sim.realtime_factor_with_camera_clean %.0f x\n", 1e6 / sec_clean);
    std::printf("bench: sim.realtime_factor_with_camera_half_rays %.0f x\n", 1e6 / get(rep, "BM_SimSecondHalfRays"));
    std::printf("bench: sim.realtime_factor_with_labels %.0f x\n", 1e6 / get(rep, "BM_SimSecondLabelsDefault"));
    // The same with the camera held to its SSE2/SSSE3 rows, and whether this CPU runs the
    // 16-lane AVX-512 rows by default (1) or not (0, and then both figures measure the same).
    const double sec_sse2 = get(rep, "BM_SimSecondSse2Default");
    std::printf("bench: sim.realtime_factor_sse2_rows %.0f x\n", 1e6 / sec_sse2);
    std::printf("bench: sim.avx512_rows %d flag\n", SimCamera::cpu_has_avx512() ? 1 : 0);
    std::printf("bench: sim.realtime_factor_over_sse2_rows %.2f x\n", sec_sse2 / sec_def);
    // The figure the goal is about: world + default camera at 17 Hz + base, full resolution,
    // as the firmware runs it (no label image).
    std::printf("bench: sim.realtime_factor %.0f x\n", 1e6 / sec_def);
    return 0;
}
