// Where an image point lies on the floor: pinhole camera + mount (CameraModel) -> bearing and
// floor distance from the camera's foot point. Conventions in docs/vision.md ("Geometry").
#pragma once
#include <Eigen/Core>

#include "vision/camera_model.hpp"

namespace vision {

struct FloorFix {
    float bearing_deg = 0;   // + = left of the robot's heading
    float distance_cm = 0;   // from the camera's foot point (mount_x, mount_y) on the floor
    bool hit = false;        // false: the ray does not reach the plane (bearing still valid)
};

// What locate() derives from the camera model before it looks at a pixel (focal length,
// principal point, the camera's axes in the robot frame): computed once per camera, so a stage
// that locates many pixels pays for the trigonometry of tilt, pan and field of view once.
struct CameraRays {
    CameraModel cam;
    float f = 0, cu = 0, cv = 0;
    Eigen::Matrix3f axes;  // columns: the camera's forward, left and up axes (robot frame)
    CameraRays() = default;
    explicit CameraRays(const CameraModel& c);
};

// (u, v): pixel coordinates in the capture image (width_px x height_px of the model), pixel
// centres at integers, x right, y down. plane_z_cm: height of the plane the point lies on
// (0 = floor, ball radius for the ball's centre).
FloorFix locate(const CameraModel& cam, float u, float v, float plane_z_cm);
// The same with the camera's constants computed beforehand (identical results).
FloorFix locate(const CameraRays& rays, float u, float v, float plane_z_cm);

// A sphere of radius_cm resting on the floor, seen by the ray through (u, v) grazing its
// silhouette: its lowest image edge (bottom = true) or highest (false). distance_cm is the
// floor distance from the camera's foot point to the point below the sphere's centre. Used when
// the ball's region is cut by the image border, where its centroid is no longer its centre.
FloorFix locate_sphere_edge(const CameraModel& cam, float u, float v, float radius_cm, bool bottom);
FloorFix locate_sphere_edge(const CameraRays& rays, float u, float v, float radius_cm, bool bottom);

// Work-image pixel -> capture pixel for a resize factor (centre of the box it averaged).
inline float work_to_capture(float w, int factor) {
    return (w + 0.5f) * static_cast<float>(factor) - 0.5f;
}

// The inverse, for the simulator and tests: pixel where a robot-frame point (cm) projects;
// false when behind the camera.
bool project(const CameraModel& cam, float x_cm, float y_cm, float z_cm, float& u, float& v);

}  // namespace vision
