// Prediction over the latency: the camera's frame is latency_us old when the behaviours see it,
// and the command they send acts later still. Ball and goal are moved from where the frame saw
// them (the robot's pose at the frame's capture time) to where they lie from the robot's pose at
// the cycle time, with the robot's motion from odometry (the pose and velocity the base reports)
// or, without odometry, from the last command. (Predicting 60 ms beyond the cycle time, for the
// command's own latency, measured no better: docs/experiments.md.) The image features
// (rows, columns, areas: the gripper, the stall rules, the tree) stay the frame's.
// INI section [behaviors.prediction].
#pragma once
#include <cstdint>

#include "behaviors/geometry/playback.hpp"
#include "behaviors/motion.hpp"
#include "vision/percept.hpp"

namespace behaviors {

struct PredictionConfig {
    bool predict = true;  // false: the frame's bearings and distances as seen
};

class Prediction {
public:
    void reset() { track_.reset(); }
    // The percept with ball and goal as seen from the predicted pose. camera_x_cm: vision's
    // distances are from this point ahead of the centre of rotation. last: the last command.
    vision::Percept apply(const vision::Percept& p, std::int64_t now_us, const Odometry* odo, const MotionCommand& last,
                          const PredictionConfig& cfg, float camera_x_cm);

private:
    Track track_;
};

// The object seen from pose a at (bearing, distance), moved to the view from pose b (both in one
// frame, cm and rad): bearing (deg, + = left) and distance from the camera's foot point.
void move_observation(vision::ObjectObservation& o, const Pose2f& a, const Pose2f& b, float camera_x_cm);

}  // namespace behaviors
