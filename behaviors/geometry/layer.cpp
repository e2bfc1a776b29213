// The geometric layer: odometry, wall map, mouth and field before the behaviours; the wall
// guard and the safety filter after the arbiter.
#include "behaviors/geometry/layer.hpp"

#include <cmath>

#include "vision/image.hpp"

namespace behaviors {

void GeometricLayer::init(const GeometryConfig& cfg) {
    cfg_ = cfg;
    const float fx[Footprint::kPoints] = {cfg.body_front_cm, cfg.body_front_cm, cfg.fork_tip_cm,
                                          cfg.fork_tip_cm, -cfg.body_rear_cm, -cfg.body_rear_cm};
    const float fy[Footprint::kPoints] = {cfg.body_half_width_cm, -cfg.body_half_width_cm, cfg.fork_tip_half_cm,
                                          -cfg.fork_tip_half_cm, cfg.body_half_width_cm, -cfg.body_half_width_cm};
    for (int k = 0; k < Footprint::kPoints; ++k) {
        footprint_.x_cm[k] = fx[k];
        footprint_.y_cm[k] = fy[k];
        footprint_.through_mouth[k] = k < 4 || !cfg.goal_mouth_rear_solid;
    }
    reset();
}

void GeometricLayer::reset() {
    map_.reset();
    track_.reset();
    guard_.reset();
    way_round_.reset();
    safety_ = SafetyStats{};
}

void GeometricLayer::observe(const vision::Percept& p, std::int64_t now_us, const Odometry* odo, const Memory& m,
                             bool avoid_running) {
    // The velocity from the last two reports; a restarted base starts the map over.
    if (odo && track_.update(*odo)) map_.reset();
    if (on()) {
        const Pose2f frame_pose = track_.pose_at(p.t_us);
        map_.update(p.wall, frame_pose, now_us, cfg_.wall_map);
        if (p.goal.seen && cfg_.goal_mouth_half_cm > 0) update_mouth(p, frame_pose);
        if (cfg_.field_length_cm > 0 && cfg_.field_width_cm > 0)
            map_.infer_field(cfg_.field_length_cm, cfg_.field_width_cm, cfg_.field_slack_cm, track_.pose_at(now_us));
    }
    way_round_.update(playback(), cfg_, on(), p, m.ball_held, avoid_running, now_us);
}

void GeometricLayer::update_mouth(const vision::Percept& p, const Pose2f& f) {
    // The goal's bearing from the camera, where it meets a seen wall: the mouth.
    const float a = f.th_rad + p.goal.bearing_deg * 0.017453293f;
    const float dx = std::cos(a), dy = std::sin(a);
    const float ox = f.x_cm + cfg_.camera_x_cm * std::cos(f.th_rad), oy = f.y_cm + cfg_.camera_x_cm * std::sin(f.th_rad);
    if (!p.goal.range_ok) return;
    // Not from a goal cut by the image's edge: its range and bearing are off (10-20 cm long).
    const bool whole = p.goal.x0 > 0 && p.goal.x1 < vision::kWorkWidth - 1 && p.goal.y1 < vision::kWorkHeight - 1;
    if (cfg_.field_from_goal && whole) {
        const float r = p.goal.distance_cm - cfg_.goal_range_beyond_cm;
        map_.set_goal_point(ox + r * dx, oy + r * dy, cfg_.goal_mouth_half_cm, p.t_us);
    }
    float t = 0;
    const int i = map_.ray_hit(ox, oy, dx, dy, t);
    if (i < 0) return;
    const WallLine& L = map_.line(i);
    // Only where the ray meets a wall about as far as vision puts the goal (a ray that grazes a
    // side wall seen, the goal's own wall not yet seen, meets it far away). Vision's goal distance
    // is to the bottom of what it sees of the goal, inside the goal box: 0-25 cm beyond the mouth
    // and more the more obliquely it is seen.
    const float beyond = p.goal.distance_cm - t;
    // And not where it grazes the wall (60 deg or more off its normal): small errors of the
    // wall's angle move that point far along it.
    const bool steep = -(L.nx * dx + L.ny * dy) > 0.5f;
    if (steep && beyond > -15.0f && beyond < 0.25f * p.goal.distance_cm + 30.0f)
        map_.set_mouth(ox + t * dx, oy + t * dy, L.nx, L.ny, cfg_.goal_mouth_half_cm);
}

GeometryReport GeometricLayer::apply(const vision::Percept& p, std::int64_t now_us, const Memory& m,
                                     bool search_forced, Behaviour& winner, MotionCommand& out) {
    GeometryReport r;
    const bool run = on() && winner != Behaviour::shooting;  // a shot goes out as it is
    const float slow = cfg_.safety.safety_unplaced_rot_deg_s;
    if (run && slow > 0 && std::fabs(static_cast<float>(out.rot_deg_s)) > slow && !map_.corner_known())
        out.rot_deg_s = static_cast<std::int32_t>(std::lround(out.rot_deg_s > 0 ? slow : -slow));
    if (run) {
        const GuardVerdict g = guard_.check(playback(), cfg_.guard, p, m, search_forced, now_us, winner, out);
        r.guarded = g.guarded;
        r.flipped = g.flipped;
        r.clearance_cm = g.clearance_cm;
    }
    r.wanted = out;
    if (run && cfg_.safety.safety_filter) {
        const unsigned mask = tips_count(p, m, cfg_.guard) ? kAllPoints : kNoTips;
        r.filtered = safety_filter(playback(), cfg_.safety, mask, now_us, out, safety_);
    }
    return r;
}

}  // namespace behaviors
