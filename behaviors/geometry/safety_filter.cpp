// The safety filter: 41 candidate commands around the wanted one, the nearest that keeps clear.
#include "behaviors/geometry/safety_filter.hpp"

#include <cmath>

namespace behaviors {

bool safety_filter(const Playback& pb, const SafetyConfig& cfg, unsigned mask, std::int64_t now_us,
                   MotionCommand& out, SafetyStats& stats) {
    if (pb.map().known() == 0) return false;
    const float now_clear = pb.map().clearance(pb.track().pose_at(now_us), pb.footprint(), mask);
    // What keeps clear: the margin; inside it, no more than safety_creep_cm closer a cycle, and
    // never below safety_floor_cm (already below it: no closer than now).
    float need = now_clear < cfg.safety_margin_cm ? now_clear - cfg.safety_creep_cm : cfg.safety_margin_cm - 0.01f;
    if (need < cfg.safety_floor_cm) need = now_clear < cfg.safety_floor_cm ? now_clear - 0.01f : cfg.safety_floor_cm;
    const float vd = static_cast<float>(out.trans_mm_s), wd = static_cast<float>(out.rot_deg_s);
    if (pb.braking_clearance(vd, wd, now_us, mask, need) >= need) return false;
    // The candidates, nearest to what was wanted first; standing still (when motion was
    // wanted) late: a robot the filter holds still is stuck.
    const float b = cfg.safety_back_mm_s, t = cfg.safety_turn_deg_s;
    const float vs[7] = {vd, 0.5f * vd, 0.0f, 0.5f * b, b, -0.5f * b, -b};
    const float ws[6] = {wd, 0.5f * wd, 0.0f, -wd, t, -t};
    const bool wants_motion = vd != 0 || wd != 0;
    struct Candidate {
        float v, w, cost;
    };
    Candidate cand[7 * 6];
    int n = 0;
    for (float v : vs) {
        for (float w : ws) {
            if (v == vd && w == wd) continue;
            const float cost = std::fabs(v - vd) / 100.0f + std::fabs(w - wd) / 30.0f +
                               (wants_motion && v == 0 && w == 0 ? 4.0f : 0.0f);
            int i = n++;  // insertion sort, stable: equal costs keep their order
            while (i > 0 && cand[i - 1].cost > cost) {
                cand[i] = cand[i - 1];
                --i;
            }
            cand[i] = {v, w, cost};
        }
    }
    int pick = -1;
    for (int i = 0; i < n && pick < 0; ++i)
        if (pb.braking_clearance(cand[i].v, cand[i].w, now_us, mask, need) >= need) pick = i;
    float bv = 0, bw = 0;
    if (pick >= 0) {
        bv = cand[pick].v;
        bw = cand[pick].w;
    } else {
        // None keeps clear: the clearest (the command itself if nothing is clearer).
        ++stats.no_safe;
        float clearest = pb.braking_clearance(vd, wd, now_us, mask);
        bv = vd;
        bw = wd;
        for (int i = 0; i < n; ++i) {
            const float c = pb.braking_clearance(cand[i].v, cand[i].w, now_us, mask);
            if (c > clearest) {
                clearest = c;
                bv = cand[i].v;
                bw = cand[i].w;
            }
        }
        if (bv == vd && bw == wd) return false;
    }
    out.trans_mm_s = static_cast<std::int32_t>(std::lround(bv));
    out.rot_deg_s = static_cast<std::int32_t>(std::lround(bw));
    ++stats.changes;
    return true;
}

}  // namespace behaviors
