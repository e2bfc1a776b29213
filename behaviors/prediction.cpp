// Ball and goal predicted over the latency from the robot's own motion.
#include "behaviors/prediction.hpp"

#include <cmath>

namespace behaviors {

void move_observation(vision::ObjectObservation& o, const Pose2f& a, const Pose2f& b, float camera_x_cm) {
    if (!o.seen || !o.range_ok) return;
    const float br = o.bearing_deg * 0.017453293f;
    const float rx = camera_x_cm + o.distance_cm * std::cos(br), ry = o.distance_cm * std::sin(br);
    const float ca = std::cos(a.th_rad), sa = std::sin(a.th_rad);
    const float wx = a.x_cm + ca * rx - sa * ry, wy = a.y_cm + sa * rx + ca * ry;
    const float cb = std::cos(b.th_rad), sb = std::sin(b.th_rad), dx = wx - b.x_cm, dy = wy - b.y_cm;
    const float qx = cb * dx + sb * dy - camera_x_cm, qy = -sb * dx + cb * dy;
    o.bearing_deg = std::atan2(qy, qx) * 57.29578f;
    o.distance_cm = std::hypot(qx, qy);
}

vision::Percept Prediction::apply(const vision::Percept& p, std::int64_t now_us, const Odometry* odo,
                                  const MotionCommand& last, const PredictionConfig& cfg, float camera_x_cm) {
    if (odo) track_.update(*odo);
    vision::Percept q = p;
    if (!cfg.predict) return q;
    const std::int64_t to_us = now_us;
    Pose2f a, b;
    if (track_.valid()) {
        a = track_.pose_at(p.t_us);
        b = track_.pose_at(to_us);
    } else {
        // No odometry: the last command held over the interval (the base's ramps left out).
        const float dt = static_cast<float>(to_us - p.t_us) * 1e-6f;
        const float v = 0.1f * static_cast<float>(last.trans_mm_s), w = static_cast<float>(last.rot_deg_s) * 0.017453293f;
        b.th_rad = w * dt;
        b.x_cm = v * dt * std::cos(0.5f * b.th_rad);
        b.y_cm = v * dt * std::sin(0.5f * b.th_rad);
    }
    move_observation(q.ball, a, b, camera_x_cm);
    move_observation(q.goal, a, b, camera_x_cm);
    return q;
}

}  // namespace behaviors
