// Object choice and floor location (docs/vision.md "Objects" and "Geometry").
#include "vision/objects.hpp"

namespace vision {

namespace {

// A region as an observation, ranged through its centroid on the plane z = plane_z_cm, or (a
// goal, use_bottom) through the lower edge of its lowest row on the floor.
void observe(const Region& g, const VisionConfig& cfg, const CameraRays& rays, float plane_z_cm,
             bool use_bottom, ObjectObservation& o) {
    o.seen = true;
    o.area_px = g.area;
    o.cx = static_cast<float>(g.cx);
    o.cy = static_cast<float>(g.cy);
    o.x0 = g.x0;
    o.y0 = g.y0;
    o.x1 = g.x1;
    o.y1 = g.y1;
    const float f = static_cast<float>(cfg.resize_factor);
    // A goal stands on the floor: the lower edge of its lowest row is where it meets the floor.
    const float v = use_bottom ? (static_cast<float>(g.y1) + 1.0f) * f - 0.5f
                               : work_to_capture(o.cy, cfg.resize_factor);
    const FloorFix fix = locate(rays, work_to_capture(o.cx, cfg.resize_factor), v, plane_z_cm);
    o.bearing_deg = fix.bearing_deg;
    o.distance_cm = fix.hit ? fix.distance_cm : 0.0f;
    o.range_ok = fix.hit;
}

void observe_ball(const Region& g, const VisionConfig& cfg, const CameraRays& rays, int map_height,
                  ObjectObservation& o) {
    observe(g, cfg, rays, cfg.ball_radius_cm, false, o);
    // A ball cut by the top or bottom border has its centroid off its centre: range it from the
    // silhouette edge that is still in view (the tangent ray), keep the centroid's bearing.
    const bool cut_top = g.y0 == 0, cut_bottom = g.y1 == map_height - 1;
    if (cut_top == cut_bottom) return;
    const float f = static_cast<float>(cfg.resize_factor);
    const float u = work_to_capture(o.cx, cfg.resize_factor);
    const float v = cut_top ? (static_cast<float>(g.y1) + 1.0f) * f - 0.5f : static_cast<float>(g.y0) * f - 0.5f;
    const FloorFix fix = locate_sphere_edge(rays, u, v, cfg.ball_radius_cm, cut_top);
    if (fix.hit) {
        o.distance_cm = fix.distance_cm;
        o.range_ok = true;
    }
}

}  // namespace

ObjectRegions observe_objects(const RegionFinder& rf, const VisionConfig& cfg, const CameraRays& rays,
                              int map_height, Percept& out) {
    ObjectRegions r;
    r.ball = rf.largest(kBallIndex, cfg.min_area_px[kBallIndex]);
    r.goal = rf.largest(kGoalIndex, cfg.min_area_px[kGoalIndex]);
    r.line = rf.largest(kLineIndex, cfg.min_area_px[kLineIndex]);
    const Region* regs = rf.regions();
    if (r.ball >= 0) observe_ball(regs[r.ball], cfg, rays, map_height, out.ball);
    if (r.goal >= 0) observe(regs[r.goal], cfg, rays, 0.0f, true, out.goal);
    if (r.line >= 0) observe(regs[r.line], cfg, rays, cfg.line_height_cm, false, out.line);
    return r;
}

}  // namespace vision
