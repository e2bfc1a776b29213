// logtool frames: each recorded frame as a PNG with the perception overlay (the recorded
// objects' boxes and centroids on the camera image: ball red, goal blue, line yellow) beside the
// perception image, the class map recomputed from the frame with the log's own configuration.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tools/log/log_data.hpp"

namespace vision {
class Pipeline;
}

namespace logtool {

// The picture of one frame. c: the frame's cycle record (null: none found); pipeline: set up
// with the log's vision configuration (null: no perception image); work_scale: capture pixels
// per work-image pixel (the config's resize_factor).
cv::Mat frame_picture(const hal::log::FrameRecord& f, const std::uint8_t* rgb, const hal::log::CycleRecord* c,
                      vision::Pipeline* pipeline, int work_scale, int scale);

// Writes DIR/frame-CYCLE.png for every `every`-th frame of the log; written: how many.
bool write_frames(const std::vector<std::string>& files, const LogData& log, const std::string& dir, int every,
                  int scale, int& written, std::string& error);

}  // namespace logtool
