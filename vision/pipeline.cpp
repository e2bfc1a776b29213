// Pipeline wiring: which classifier, the work buffers, objects and features into the Percept.
#include "vision/pipeline.hpp"

#include "vision/geometry.hpp"
#include "vision/huv.hpp"
#include "vision/objects.hpp"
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
    if (!err && !cfg.simd_auto && !isa_available(cfg.simd))
        err = "vision: the chosen simd path is not available in this build or on this CPU";
    if (err) {
        if (error) *error = err;
        return false;
    }
    cfg_ = cfg;
    isa_ = cfg.simd_auto ? best_isa() : cfg.simd;
    bruce_.set_isa(isa_);
    rays_ = CameraRays(cfg.camera);
    wall_.configure(rays_, cfg.resize_factor, cfg.line_height_cm, cfg.camera.width_px / cfg.resize_factor,
                    cfg.camera.height_px / cfg.resize_factor);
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
    return resize_box(capture, f, view(work_rgb_), isa_, &used_.resize);
}

void Pipeline::convert() { rgb_to_huv(work_rgb(), view(work_huv_), isa_, &used_.huv); }

void Pipeline::classify_pixels() {
    active_->classify(work_rgb(), work_huv(), view(map_));
    used_.classify = active_ == &bruce_ ? bruce_.last_isa() : Isa::portable;
}

bool Pipeline::classify(View<const Rgb8> capture) {
    if (!resize(capture)) return false;
    convert();
    classify_pixels();
    return true;
}

void Pipeline::segment(std::int64_t t_us, Percept& out) {
    out = Percept{};
    out.t_us = t_us;
    if (!frame_ok_) return;
    regions_.find(class_map());
    out.run_overflows = regions_.run_overflows();
    out.region_overflows = regions_.region_overflows();
    const ObjectRegions obj = observe_objects(regions_, cfg_, rays_, map_.height, out);
    if (obj.line >= 0) {
        out.line_seen = region_features(regions_, obj.line, scratch_.scratch(), out.line_features);
        wall_.profile(regions_, kLineIndex, cfg_.min_area_px[kLineIndex], map_.width, map_.height, out.wall);
    }
}

}  // namespace vision
