// Trajectory and summary pictures of experiment trials (OpenCV), and the field drawing that
// `experiments plot` shares.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "firmware/trial.hpp"
#include "hal/sim/config.hpp"

namespace expt {

// Behaviour colours (BGR) and short names, indexed by behaviors::Behaviour.
extern const cv::Scalar kColour[];
extern const char* const kShort[];

// The field (walls, goal, the 6 x 4 ball cells) at kScale pixels per cm, with a margin.
cv::Mat draw_field(const hal::sim::FieldConfig& f);
cv::Point to_px(const hal::sim::FieldConfig& f, double x_cm, double y_cm);
// The behaviour colour legend along row y.
void legend(cv::Mat& img, int y);

// mkdir -p: every missing directory of path (errors show when a picture cannot be written).
void make_dirs(const std::string& path);

void trajectory_png(const fw::TrialResult& r, const hal::sim::FieldConfig& f, const std::string& path);
void summary_png(const std::vector<fw::TrialResult>& rs, const std::string& path);

}  // namespace expt
