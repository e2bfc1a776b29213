// Pinhole ray through a pixel, rotated by tilt then pan, intersected with a horizontal plane.
#include "vision/geometry.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace vision {

namespace {

constexpr float kDegToRad = 3.14159265358979f / 180.0f;

float focal_px(const CameraModel& cam) {
    return 0.5f * static_cast<float>(cam.width_px) / std::tan(0.5f * cam.hfov_deg * kDegToRad);
}

// Columns: the camera's forward, left and up axes in the robot frame (x fwd, y left, z up).
Eigen::Matrix3f camera_axes(const CameraModel& cam) {
    const float t = cam.tilt_deg * kDegToRad;
    const float p = cam.pan_deg * kDegToRad;
    Eigen::Matrix3f tilt;
    tilt << std::cos(t), 0, -std::sin(t),
            0,           1, 0,
            std::sin(t), 0, std::cos(t);
    Eigen::Matrix3f pan;
    pan << std::cos(p), -std::sin(p), 0,
           std::sin(p), std::cos(p),  0,
           0,           0,            1;
    return pan * tilt;
}

}  // namespace

CameraRays::CameraRays(const CameraModel& c)
    : cam(c), f(focal_px(c)), cu(0.5f * static_cast<float>(c.width_px - 1)),
      cv(0.5f * static_cast<float>(c.height_px - 1)), axes(camera_axes(c)) {}

FloorFix locate(const CameraModel& cam, float u, float v, float plane_z_cm) {
    return locate(CameraRays(cam), u, v, plane_z_cm);
}

FloorFix locate(const CameraRays& rays, float u, float v, float plane_z_cm) {
    const CameraModel& cam = rays.cam;
    const Eigen::Vector3f ray_cam(1.0f, -(u - rays.cu) / rays.f, -(v - rays.cv) / rays.f);
    const Eigen::Vector3f d = rays.axes * ray_cam;
    const Eigen::Vector3f lens(cam.mount_x_cm, cam.mount_y_cm, cam.mount_height_cm);
    FloorFix fix;
    const float dz = plane_z_cm - lens.z();
    if ((dz < 0 && d.z() < 0) || (dz > 0 && d.z() > 0)) {
        const Eigen::Vector3f pt = lens + (dz / d.z()) * d;
        const Eigen::Vector2f rel(pt.x() - cam.mount_x_cm, pt.y() - cam.mount_y_cm);
        fix.distance_cm = rel.norm();
        fix.bearing_deg = std::atan2(rel.y(), rel.x()) / kDegToRad;
        fix.hit = true;
    } else {
        fix.bearing_deg = std::atan2(d.y(), d.x()) / kDegToRad;  // the ray's own direction
    }
    return fix;
}

FloorFix locate_sphere_edge(const CameraModel& cam, float u, float v, float radius_cm, bool bottom) {
    return locate_sphere_edge(CameraRays(cam), u, v, radius_cm, bottom);
}

FloorFix locate_sphere_edge(const CameraRays& rays, float u, float v, float radius_cm, bool bottom) {
    const CameraModel& cam = rays.cam;
    const Eigen::Vector3f d = rays.axes * Eigen::Vector3f(1.0f, -(u - rays.cu) / rays.f, -(v - rays.cv) / rays.f);
    FloorFix fix;
    fix.bearing_deg = std::atan2(d.y(), d.x()) / kDegToRad;
    // In the vertical plane of the ray: lens at height h, ray depression a, sphere centre at
    // horizontal distance X and height r. The ray is tangent when the centre lies r from it:
    // -X sin a + (h - r) cos a = -r (ray below the centre, lower edge) or +r (upper edge).
    const float horiz = std::hypot(d.x(), d.y());
    const float a = std::atan2(-d.z(), horiz);
    const float h = cam.mount_height_cm, r = radius_cm;
    if (a <= 1e-4f) return fix;  // at or above the horizon: no finite solution
    const float x = ((h - r) * std::cos(a) + (bottom ? r : -r)) / std::sin(a);
    if (x <= 0) return fix;
    fix.distance_cm = x;
    fix.hit = true;
    return fix;
}

bool project(const CameraModel& cam, float x_cm, float y_cm, float z_cm, float& u, float& v) {
    const Eigen::Vector3f rel = Eigen::Vector3f(x_cm, y_cm, z_cm) -
                                Eigen::Vector3f(cam.mount_x_cm, cam.mount_y_cm, cam.mount_height_cm);
    const Eigen::Vector3f c = camera_axes(cam).transpose() * rel;  // (forward, left, up)
    if (c.x() <= 1e-6f) return false;
    const float f = focal_px(cam);
    u = 0.5f * static_cast<float>(cam.width_px - 1) - f * c.y() / c.x();
    v = 0.5f * static_cast<float>(cam.height_px - 1) - f * c.z() / c.x();
    return true;
}

}  // namespace vision
