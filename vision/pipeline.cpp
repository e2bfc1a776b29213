// Pipeline wiring: which classifier, the work buffers, objects and features into the Percept.
#include "vision/pipeline.hpp"

#include <cmath>

#include "vision/geometry.hpp"
#include "vision/huv.hpp"
#include "vision/resize.hpp"

namespace vision {

bool Pipeline::init(const VisionConfig& cfg, const char** error) {
    const char* err = nullptr;
    if (cfg.resize_factor < 1 || cfg.resize_factor > 8) err = "vision: resize_factor must be 1..8";
    else if (cfg.alife_agents < 1 || cfg.alife_agents > AlifeClassifier::kMaxAgents)
        err = "vision: alife_agents must be 1..2500";
    else if (cfg.alife_steps_per_frame < 1) err = "vision: alife_steps_per_frame must be >= 1";
    for (int k = 0; k < kMaxClasses && !err; ++k)
        if (cfg.min_area_px[k] < 0) err = "vision: min_area_px must be >= 0";
    if (err) {
        if (error) *error = err;
        return false;
    }
    cfg_ = cfg;
    linear_.configure(cfg.thresholds);
    bruce_.configure(cfg.thresholds);
    alife_.configure(cfg.thresholds);
    alife_.set_params(cfg.alife_seed, cfg.alife_agents, cfg.alife_steps_per_frame);
    switch (cfg.classifier) {
        case ClassifierKind::linear: active_ = &linear_; break;
        case ClassifierKind::alife: active_ = &alife_; break;
        default: active_ = &bruce_; break;
    }
    return true;
}

bool Pipeline::resize(View<const Rgb8> capture) {
    const int f = cfg_.resize_factor;
    const int w = capture.width / f, h = capture.height / f;
    frame_ok_ = capture.data != nullptr && w > 0 && h > 0 && capture.width % f == 0 &&
                capture.height % f == 0 && work_rgb_.set_size(w, h);
    if (!frame_ok_) {
        ++bad_frames_;
        work_rgb_.set_size(0, 0);
        work_huv_.set_size(0, 0);
        map_.set_size(0, 0);
        return false;
    }
    work_huv_.set_size(w, h);
    map_.set_size(w, h);
    return resize_box(capture, f, view(work_rgb_));
}

void Pipeline::convert() { rgb_to_huv(work_rgb(), view(work_huv_)); }

void Pipeline::classify_pixels() {
    active_->classify(work_rgb(), work_huv(), view(map_));
}

bool Pipeline::classify(View<const Rgb8> capture) {
    if (!resize(capture)) return false;
    convert();
    classify_pixels();
    return true;
}

void Pipeline::observe(int region, float plane_z_cm, bool use_bottom, ObjectObservation& o) const {
    const Region& g = regions_.regions()[region];
    o.seen = true;
    o.area_px = g.area;
    o.cx = static_cast<float>(g.cx);
    o.cy = static_cast<float>(g.cy);
    o.x0 = g.x0;
    o.y0 = g.y0;
    o.x1 = g.x1;
    o.y1 = g.y1;
    const float f = static_cast<float>(cfg_.resize_factor);
    // A goal stands on the floor: the lower edge of its lowest row is where it meets the floor.
    const float v = use_bottom ? (static_cast<float>(g.y1) + 1.0f) * f - 0.5f
                               : work_to_capture(o.cy, cfg_.resize_factor);
    const FloorFix fix = locate(cfg_.camera, work_to_capture(o.cx, cfg_.resize_factor), v, plane_z_cm);
    o.bearing_deg = fix.bearing_deg;
    o.distance_cm = fix.hit ? fix.distance_cm : 0.0f;
    o.range_ok = fix.hit;
}

void Pipeline::observe_ball(int region, ObjectObservation& o) const {
    observe(region, cfg_.ball_radius_cm, false, o);
    // A ball cut by the top or bottom border has its centroid off its centre: range it from the
    // silhouette edge that is still in view (the tangent ray), keep the centroid's bearing.
    const Region& g = regions_.regions()[region];
    const bool cut_top = g.y0 == 0, cut_bottom = g.y1 == map_.height - 1;
    if (cut_top == cut_bottom) return;
    const float f = static_cast<float>(cfg_.resize_factor);
    const float u = work_to_capture(o.cx, cfg_.resize_factor);
    const float v = cut_top ? (static_cast<float>(g.y1) + 1.0f) * f - 0.5f : static_cast<float>(g.y0) * f - 0.5f;
    const FloorFix fix = locate_sphere_edge(cfg_.camera, u, v, cfg_.ball_radius_cm, cut_top);
    if (fix.hit) {
        o.distance_cm = fix.distance_cm;
        o.range_ok = true;
    }
}

void Pipeline::segment(std::int64_t t_us, Percept& out) {
    out = Percept{};
    out.t_us = t_us;
    if (!frame_ok_) return;
    regions_.find(class_map());
    out.run_overflows = regions_.run_overflows();
    out.region_overflows = regions_.region_overflows();
    const int ball = regions_.largest(kBallIndex, cfg_.min_area_px[kBallIndex]);
    const int goal = regions_.largest(kGoalIndex, cfg_.min_area_px[kGoalIndex]);
    const int line = regions_.largest(kLineIndex, cfg_.min_area_px[kLineIndex]);
    if (ball >= 0) observe_ball(ball, out.ball);
    if (goal >= 0) observe(goal, 0.0f, true, out.goal);
    if (line >= 0) {
        observe(line, cfg_.line_height_cm, false, out.line);
        out.line_seen = region_features(regions_, line, scratch_.scratch(), out.line_features);
        wall_profile(out.wall);
    }
}

void Pipeline::wall_profile(WallProfile& w) const {
    w.n = 0;
    const int width = map_.width, height = map_.height;
    const int step = (width + WallProfile::kCapacity - 1) / WallProfile::kCapacity;
    // Top and bottom line pixel per column, over every line region big enough to count.
    std::int16_t top[kMaxWorkW], bottom[kMaxWorkW];
    for (int x = 0; x < width; ++x) top[x] = bottom[x] = -1;
    const Run* runs = regions_.runs();
    const Region* regs = regions_.regions();
    for (int i = 0; i < regions_.num_runs(); ++i) {
        const Run& r = runs[i];
        if (r.cls != kLineIndex || r.region < 0 || regs[r.region].area < cfg_.min_area_px[kLineIndex]) continue;
        for (int x = r.x0; x <= r.x1; ++x) {
            if (top[x] < 0 || r.y < top[x]) top[x] = r.y;
            if (r.y > bottom[x]) bottom[x] = r.y;
        }
    }
    const CameraModel& cam = cfg_.camera;
    for (int x = 0; x < width && w.n < WallProfile::kCapacity; x += step) {
        if (top[x] <= 0 || bottom[x] >= height - 1) continue;
        const float v = work_to_capture(0.5f * static_cast<float>(top[x] + bottom[x]), cfg_.resize_factor);
        const FloorFix fix = locate(cam, work_to_capture(static_cast<float>(x), cfg_.resize_factor), v, cfg_.line_height_cm);
        if (!fix.hit) continue;
        const float b = fix.bearing_deg * 0.017453293f;
        w.col[w.n] = static_cast<std::int16_t>(x);
        w.x_cm[w.n] = cam.mount_x_cm + fix.distance_cm * std::cos(b);
        w.y_cm[w.n] = cam.mount_y_cm + fix.distance_cm * std::sin(b);
        ++w.n;
    }
}

}  // namespace vision
