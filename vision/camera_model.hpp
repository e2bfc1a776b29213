// The camera's pinhole model and mount: shared by vision geometry and the simulated camera.
#pragma once

namespace vision {

// Sony EVI-D30 at its widest zoom on the Pioneer. Robot frame: x forward, y left, z up, origin
// on the floor at the robot's centre of rotation. Defaults are documented in docs/vision.md and
// overridable from the [camera] section of the config.
struct CameraModel {
    int width_px = 160;            // capture size the intrinsics refer to
    int height_px = 120;
    float hfov_deg = 48.8f;        // horizontal field of view
    float mount_x_cm = 15.0f;      // lens position in the robot frame
    float mount_y_cm = 0.0f;
    float mount_height_cm = 30.0f;
    float tilt_deg = -25.0f;       // negative = looking down
    float pan_deg = 0.0f;          // + = to the left
};

}  // namespace vision
