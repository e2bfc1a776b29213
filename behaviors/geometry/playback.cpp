// Pose from odometry and commands played forward with the base's limits.
#include "behaviors/geometry/playback.hpp"

#include <cmath>

namespace behaviors {

void Track::reset() {
    odo_ = Odometry{};
    v_cm_s_ = w_rad_s_ = 0;
}

bool Track::update(const Odometry& odo) {
    if (!odo.valid) return false;
    if (odo_.valid && odo.t_us > odo_.t_us) {
        const float dt = static_cast<float>(odo.t_us - odo_.t_us) * 1e-6f;
        const float dx = odo.x_cm - odo_.x_cm, dy = odo.y_cm - odo_.y_cm;
        float dth = odo.th_rad - odo_.th_rad;
        dth = std::remainder(dth, 6.2831853f);
        v_cm_s_ = (dx * std::cos(odo_.th_rad) + dy * std::sin(odo_.th_rad)) / dt;
        w_rad_s_ = dth / dt;
        odo_ = odo;
    } else if (!odo_.valid || odo.t_us < odo_.t_us) {
        odo_ = odo;
        v_cm_s_ = w_rad_s_ = 0;
        return true;
    }
    return false;
}

Pose2f Track::pose_at(std::int64_t t_us) const {
    float dt = static_cast<float>(t_us - odo_.t_us) * 1e-6f;
    dt = dt > 0.3f ? 0.3f : (dt < -0.3f ? -0.3f : dt);  // a stale report is not played far
    Pose2f q{odo_.x_cm, odo_.y_cm, odo_.th_rad};
    const float mid = q.th_rad + 0.5f * w_rad_s_ * dt;
    q.x_cm += v_cm_s_ * dt * std::cos(mid);
    q.y_cm += v_cm_s_ * dt * std::sin(mid);
    q.th_rad += w_rad_s_ * dt;
    return q;
}

namespace {
float approach(float v, float target, float up, float down, float dt) {
    const bool speeding_up = (target >= 0) == (v >= 0) && std::fabs(target) > std::fabs(v);
    const float step = (speeding_up ? up : down) * dt;
    if (target > v) return v + step < target ? v + step : target;
    return v - step > target ? v - step : target;
}
}  // namespace

void Playback::advance(Pose2f& q, float& v, float& w, float vt, float wt, float dt) const {
    const float rot_acc = cfg_.base_rot_accel_deg_s2 * 0.017453293f;
    v = approach(v, vt, cfg_.base_trans_accel_cm_s2, cfg_.base_trans_decel_cm_s2, dt);
    w = approach(w, wt, rot_acc, rot_acc, dt);
    const float mid = q.th_rad + 0.5f * w * dt;
    q.x_cm += v * dt * std::cos(mid);
    q.y_cm += v * dt * std::sin(mid);
    q.th_rad += w * dt;
}

float Playback::command_clearance(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us,
                                  bool tips) const {
    const unsigned mask = tips ? kAllPoints : kNoTips;
    Pose2f q = track_.pose_at(now_us);
    float v = track_.v_cm_s(), w = track_.w_rad_s();
    const float vt = 0.1f * static_cast<float>(trans_mm_s), wt = static_cast<float>(rot_deg_s) * 0.017453293f;
    constexpr float dt = 0.05f;
    const int steps = static_cast<int>(static_cast<float>(cfg_.guard.guard_horizon_us) * 1e-6f / dt + 0.5f);
    float best = map_.clearance(q, fp_, mask);
    for (int k = 0; k < steps; ++k) {
        advance(q, v, w, vt, wt, dt);
        const float c = map_.clearance(q, fp_, mask);
        if (c < best) best = c;
    }
    return best;
}

float Playback::clearance_now(std::int64_t now_us, bool tips) const {
    return map_.clearance(track_.pose_at(now_us), fp_, tips ? kAllPoints : kNoTips);
}

bool Playback::command_unsafe(std::int32_t trans_mm_s, std::int32_t rot_deg_s, std::int64_t now_us, float clear_now,
                              bool tips) const {
    const float c = command_clearance(trans_mm_s, rot_deg_s, now_us, tips);
    return c < cfg_.guard.guard_margin_cm && c < clear_now - 0.3f;
}

float Playback::braking_clearance(float trans_mm_s, float rot_deg_s, std::int64_t now_us, unsigned mask,
                                  float stop_below) const {
    Pose2f q = track_.pose_at(now_us);
    float v = track_.v_cm_s(), w = track_.w_rad_s();
    float vt = 0.1f * trans_mm_s, wt = rot_deg_s * 0.017453293f;
    constexpr float dt = 0.04f;
    const float hold_s = static_cast<float>(cfg_.safety.safety_hold_us) * 1e-6f;
    float best = map_.clearance(q, fp_, mask);
    // At most the hold and 2 s of braking (from the base's top speeds well under that).
    for (int k = 0; k < 60 && best >= stop_below; ++k) {
        if (static_cast<float>(k) * dt >= hold_s) {
            if (vt != 0 || wt != 0) vt = wt = 0;
            else if (v == 0 && w == 0) break;
        }
        advance(q, v, w, vt, wt, dt);
        const float c = map_.clearance(q, fp_, mask);
        if (c < best) best = c;
    }
    return best;
}

}  // namespace behaviors
